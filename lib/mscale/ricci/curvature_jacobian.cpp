#include "mscale/ricci/curvature_jacobian.h"

#include <cmath>

#include <tbb/parallel_for.h>

namespace mscale::ricci {

std::array<double, 3> powerCentreWeights(const std::array<double, 3>& a, const std::array<double, 3>& g) {
  // Corner 0 at the origin, corner 1 on the x axis, corner 2 above it: |v0 v1| = a[2],
  // |v0 v2| = a[1], |v1 v2| = a[0].
  const double c = a[2], b = a[1];
  const double x2 = (b * b + c * c - a[0] * a[0]) / (2 * c);
  const double y2 = std::sqrt(std::max(0.0, b * b - x2 * x2));
  // A face that passes the triangle inequality but is flat to rounding (y2 = 0) has no power
  // centre: like a face on the degenerate-angle extension it contributes nothing (the division
  // below made NaNs that stopped a noisy armadillo's flow at t = 0.58).
  if (!(y2 > 0)) return {0, 0, 0};
  // Equal power: 2 o.(v1 - v0) = |v1|^2 - g1^2 + g0^2, and the same for v2.
  const double ox = (c * c + g[0] * g[0] - g[1] * g[1]) / (2 * c);
  const double oy = (b * b + g[0] * g[0] - g[2] * g[2] - 2 * ox * x2) / (2 * y2);
  const double v[3][2] = {{0, 0}, {c, 0}, {x2, y2}};
  std::array<double, 3> w{};
  for (int k = 0; k < 3; ++k) {
    const double* p = v[(k + 1) % 3];
    const double* q = v[(k + 2) % 3];
    const double dx = q[0] - p[0], dy = q[1] - p[1];
    // The face is counter-clockwise in this layout when (p, q) runs 1->2, 2->0, 0->1, so its
    // interior is on the left of p->q: h = cross(q - p, o - p) / |q - p|.
    const double h = (dx * (oy - p[1]) - dy * (ox - p[0])) / a[k];
    w[size_t(k)] = h / a[k];
  }
  for (double x : w)
    if (!std::isfinite(x)) return {0, 0, 0};
  return w;
}

EdgeMatrix curvatureJacobian(const mesh::SurfaceMesh& mesh, const std::vector<double>& l,
                             const std::vector<double>& gamma) {
  EdgeMatrix L(mesh);
  curvatureJacobian(mesh, l, gamma, L);
  return L;
}

void curvatureJacobian(const mesh::SurfaceMesh& mesh, const std::vector<double>& l, const std::vector<double>& gamma,
                       EdgeMatrix& L) {
  // Per face, then gathered per edge and per row: every entry is written by one task, its
  // terms added in a fixed order, so the matrix does not depend on the thread count.
  std::vector<std::array<double, 3>> w(mesh.faceCount());
  tbb::parallel_for(size_t(0), mesh.faceCount(), [&](size_t f) {
    const auto& t = mesh.face(f);
    const std::array<double, 3> a = {l[mesh.faceEdge(f, 0)], l[mesh.faceEdge(f, 1)], l[mesh.faceEdge(f, 2)]};
    w[f] = {0, 0, 0};
    if (!(a[0] < a[1] + a[2] && a[1] < a[0] + a[2] && a[2] < a[0] + a[1])) return;  // extended angles are constant
    w[f] = powerCentreWeights(a, {gamma[t[0]], gamma[t[1]], gamma[t[2]]});
  });
  tbb::parallel_for(size_t(0), mesh.edgeCount(), [&](size_t e) {
    double s = 0;
    for (uint32_t f : mesh.edgeFaces(e)) {
      if (f == mesh::SurfaceMesh::kNone) continue;
      for (int c = 0; c < 3; ++c)
        if (mesh.faceEdge(f, c) == e) s -= w[f][size_t(c)];
    }
    L.offDiagonal[e] = s;
  });
  L.setZeroRowSums();
}

}  // namespace mscale::ricci
