// The one place where a mesh meets its vertex positions: edge lengths of the embedding, the
// input of IntrinsicGeometry.
#pragma once
#include <vector>

#include "mscale/mesh/surface_mesh.h"

namespace mscale::mesh {

/// |p_j - p_i| per edge, positions N x 3.
std::vector<double> edgeLengths(const SurfaceMesh& mesh, const std::vector<double>& positions);

}  // namespace mscale::mesh
