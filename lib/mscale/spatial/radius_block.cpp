#include "mscale/spatial/radius_block.h"

#include <algorithm>
#include <cmath>

namespace mscale::spatial {

size_t RadiusBlock::gather(const KdTree& tree, const double* treeXyz, const double* queries, size_t begin, size_t end,
                           double r, double extent) {
  const double* c = queries + 3 * begin;
  size_t stop = begin + 1;
  double reach = 0;
  while (stop < end && stop - begin < kMaxRun) {
    const double* p = queries + 3 * stop;
    const double d = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]));
    if (d > extent) break;
    reach = std::max(reach, d);
    ++stop;
  }
  r_ = r;
  // Every point within r of a run point is within r + reach of c; the factor covers rounding.
  tree.radiusUnsorted(c, (r + reach) * (1 + 1e-12), scratch_);
  const size_t n = scratch_.size();
  x_.resize(n), y_.resize(n), z_.resize(n), xyz_.resize(3 * n), index_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double* p = treeXyz + 3 * size_t(scratch_[i].index);
    x_[i] = p[0], y_[i] = p[1], z_[i] = p[2];
    std::copy_n(p, 3, &xyz_[3 * i]);
    index_[i] = scratch_[i].index;
  }
  return stop;
}

namespace {
/// Squared distances of the candidates to q, in a loop that vectorises (the compaction after
/// it does not: with the arithmetic inside it, the filter waited on each distance).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void squaredDistances(const double* __restrict x, const double* __restrict y, const double* __restrict z, size_t n,
                      double qx, double qy, double qz, double* __restrict d2) {
  for (size_t i = 0; i < n; ++i) {
    const double dx = x[i] - qx, dy = y[i] - qy, dz = z[i] - qz;
    d2[i] = dx * dx + dy * dy + dz * dz;  // as KdTree computes it
  }
}
}  // namespace

void RadiusBlock::query(const double q[3], std::vector<Neighbor>& out) const {
  const size_t n = index_.size();
  thread_local std::vector<double> d2;
  d2.resize(n);
  squaredDistances(x_.data(), y_.data(), z_.data(), n, q[0], q[1], q[2], d2.data());
  out.resize(n);
  const double bound = r_ * r_;
  size_t m = 0;
  // Branch-free compaction: every candidate is written, the count advances only for hits.
  Neighbor* o = out.data();
  for (size_t i = 0; i < n; ++i) {
    o[m].d2 = d2[i];
    o[m].index = uint32_t(i);
    m += d2[i] <= bound ? 1 : 0;
  }
  out.resize(m);
}

}  // namespace mscale::spatial
