// An `mscale analyze` store read for `scales` and `edit` (seed 002 §4.3, §5): opened and
// checked once, then read in row blocks for a region's members, never whole when a region is
// small.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/multiscale/edit.h"
#include "mscale/multiscale/pertinent_scales.h"

namespace mscale::app {

/// Reads what `scales` and `edit` need (/scales/t, its spacing and units, /points/position)
/// and checks, before any work, every dataset they read: shapes and types from the metadata,
/// the scales and positions for NaN. InputError naming the file and the dataset otherwise.
multiscale::Analysis openAnalysis(const std::string& path);

/// Eq. 6 over the region's members (sorted), reading /pertinence/beta in row blocks.
std::vector<double> accumulatePertinence(const std::string& path, const std::vector<uint32_t>& members, size_t levels);

/// The median of the geometric variation nu (/gls/variation) over the members (sorted) at each
/// level (multiscale::levelMedians over the members' rows). InputError when the file has no
/// N x L /gls/variation.
std::vector<double> medianVariation(const std::string& path, const std::vector<uint32_t>& members, size_t levels);

/// The whole /pertinence/beta of `a` (N x L float32, row-major), for a caller that picks many
/// regions (`mscale view`): a region then reads no file.
std::vector<float> readPertinence(const multiscale::Analysis& a);

/// The pertinent scales (Eq. 6-8) of the points of `a` inside `roi`: UsageError when it holds
/// none. Beta comes from `rows` when given (readPertinence's), else from the store: the same
/// sums in the same order, so the same bits.
multiscale::RegionScales regionScales(const multiscale::Analysis& a, const multiscale::Region& roi,
                                      const multiscale::ScaleClusterParams& params,
                                      const std::vector<float>* rows = nullptr);

/// multiscale::writeScalesFigure with the region's median nu read from the store; a bad
/// extension is refused before anything is read.
void writeScalesFigure(const std::string& path, const multiscale::Analysis& a, const multiscale::RegionScales& r);

/// Reads the decomposition (and, for new normals, the input normals) of `a` and edits it
/// (multiscale::editPoints) in `context`'s arena.
multiscale::EditResult editSurface(const RunContext& context, const multiscale::Analysis& a,
                                   const multiscale::EditRequest& request);

/// Several edits of the same input, one after another (`mscale view`): each edit's change
/// P_e - P^L is computed on the input, as if alone, and the changes are summed,
/// P = P^L + sum_e (P_e - P^L), so that the order of the edits does not matter and each one's
/// region and falloff are measured on the input. One edit gives editSurface's result bit for
/// bit. weight is the largest of the edits' weights, offset |P - P^L|; normals are recomputed
/// (multiscale::editNormals) when the first edit asks for them.
multiscale::EditResult editSurfaces(const RunContext& context, const multiscale::Analysis& a,
                                    const std::vector<multiscale::EditRequest>& edits);

}  // namespace mscale::app
