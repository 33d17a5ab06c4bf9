// The outputs of `mscale edit` (seed 002 §5): the edited points as a PLY and as an HDF5 store,
// with the input's attributes and faces, and a record of the edit (gains, bands, region).
#pragma once
#include <string>
#include <vector>

#include "mscale/multiscale/edit.h"

namespace mscale::app {

/// The header comments that say how the points were made: the command, the analysis and its
/// input, the gains with each band's levels and t, the region and falloff.
std::vector<std::string> editComments(const multiscale::Analysis& a, const multiscale::EditRequest& q, const std::string& command);

/// Binary PLY: x y z, nx ny nz (unless normals were not recomputed), edit_weight, edit_offset,
/// then every /points/attributes column of the analysis under its own name and type, and the
/// faces of /mesh/faces when the analysed input was a mesh. Written under a temporary name.
void writeEditPly(const std::string& path, const multiscale::Analysis& a, const multiscale::EditRequest& q, const multiscale::EditResult& e,
                  const std::string& command);

/// HDF5: /points/{position, normal}, /edit/{weight, offset}, /points/attributes/*, /mesh/faces;
/// the root `config` holds the gains, bands, region and falloff as TOML.
void writeEditStore(const std::string& path, const multiscale::Analysis& a, const multiscale::EditRequest& q, const multiscale::EditResult& e,
                    const std::string& command);

}  // namespace mscale::app
