#include "mscale/mesh/embedding.h"

#include <cmath>

namespace mscale::mesh {

std::vector<double> edgeLengths(const SurfaceMesh& mesh, const std::vector<double>& p) {
  std::vector<double> l(mesh.edgeCount());
  for (size_t e = 0; e < l.size(); ++e) {
    const auto& ij = mesh.edge(e);
    const double* a = &p[3 * size_t(ij[0])];
    const double* b = &p[3 * size_t(ij[1])];
    l[e] = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
  }
  return l;
}

}  // namespace mscale::mesh
