#include "mscale/fit/local_points.h"

namespace mscale::fit {

std::vector<double> unitNormals(const float* normals, size_t n) {
  std::vector<double> u(3 * n);
  for (size_t i = 0; i < n; ++i) unitNormal(normals + 3 * i, &u[3 * i]);
  return u;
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
    out.set(j, xyz + 3 * i, normals + 3 * i, q, nb[j].index);
  }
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
