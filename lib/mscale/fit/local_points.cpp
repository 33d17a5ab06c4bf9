#include "mscale/fit/local_points.h"

#include <limits>
#include <type_traits>

namespace mscale::fit {

std::vector<double> unitNormals(const float* normals, size_t n) {
  std::vector<double> u(3 * n);
  for (size_t i = 0; i < n; ++i) unitNormal(normals + 3 * i, &u[3 * i]);
  return u;
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void LocalPoints::unitNormals(size_t begin, size_t end) {
  double* __restrict X = nx.data();
  double* __restrict Y = ny.data();
  double* __restrict Z = nz.data();
  for (size_t j = begin; j < end; ++j) {
    // unitNormal's expressions: the float components widen exactly, so these are its bits.
    const double n2 = X[j] * X[j] + Y[j] * Y[j] + Z[j] * Z[j];
    const bool valid = n2 > 0 && n2 <= std::numeric_limits<double>::max();  // finite and positive
    const double s = valid ? 1.0 / std::sqrt(n2) : 0.0;
    X[j] = valid ? X[j] * s : 0.0, Y[j] = valid ? Y[j] * s : 0.0, Z[j] = valid ? Z[j] * s : 0.0;
  }
}

void LocalPoints::resize(size_t n) {
  for (auto* v : {&x, &y, &z, &nx, &ny, &nz}) v->resize(n);
  index.resize(n);
}

namespace {
template <class Normal>
void gather(const double* xyz, const Normal* normals, const double q[3], const std::vector<spatial::Neighbor>& nb,
            LocalPoints& out) {
  out.resize(nb.size());
  for (size_t j = 0; j < nb.size(); ++j) {
    const size_t i = nb[j].index;
    if constexpr (std::is_same_v<Normal, float>) out.setRaw(j, xyz + 3 * i, normals + 3 * i, q, nb[j].index);
    else out.set(j, xyz + 3 * i, normals + 3 * i, q, nb[j].index);
  }
  if constexpr (std::is_same_v<Normal, float>) out.unitNormals(0, nb.size());
}
}  // namespace

void gatherLocal(const double* xyz, const float* normals, const double q[3], const std::vector<spatial::Neighbor>& nb,
                 LocalPoints& out) {
  gather(xyz, normals, q, nb, out);
}

void gatherLocal(const double* xyz, const double* unitNormals, const double q[3],
                 const std::vector<spatial::Neighbor>& nb, LocalPoints& out) {
  gather(xyz, unitNormals, q, nb, out);
}

void gatherLocal(const spatial::KdTree& tree, const double* xyz, const double* unitNormals, const double q[3],
                 const double at[3], double r, LocalPoints& out) {
  thread_local std::vector<spatial::Neighbor> nb;
  tree.radiusUnsorted(at, r, nb);
  gatherLocal(xyz, unitNormals, q, nb, out);
}

}  // namespace mscale::fit
