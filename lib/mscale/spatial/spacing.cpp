#include "mscale/spatial/spacing.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "mscale/spatial/kd_tree.h"

namespace mscale::spatial {

double spacingOfPoints(const double* xyz, size_t n, double fraction) {
  constexpr size_t k = 6;
  if (n < k + 1) return std::nan("");
  KdTree tree(xyz, nullptr, n);
  // Queries on at most 20k points spread evenly: the median is stable long before that.
  const size_t step = std::max<size_t>(1, n / 20000);
  const size_t queries = (n + step - 1) / step;
  std::vector<double> all(queries);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, queries, 256), [&](const tbb::blocked_range<size_t>& q) {
    std::vector<Neighbor> nb;
    for (size_t i = q.begin(); i < q.end(); ++i) {
      tree.knn(xyz + 3 * i * step, k + 1, INFINITY, nb);  // the point itself comes first
      all[i] = nb.size() == k + 1 ? nb[k].d2 : -1;
    }
  });
  // The median below is a value, whatever the order of r.
  std::vector<double> r;
  for (double d2 : all)
    if (d2 >= 0) r.push_back(d2);
  if (r.empty()) return std::nan("");
  std::nth_element(r.begin(), r.begin() + long(r.size() / 2), r.end());
  const double areaPerPoint = M_PI * r[r.size() / 2] / double(k);
  return std::sqrt(areaPerPoint * fraction);
}

uint64_t samplerStride(uint64_t n, size_t budget) {
  // The sampler doubles its stride whenever its sample exceeds the budget: it ends with the
  // smallest power of two s with ceil(n / s) <= budget.
  uint64_t s = 1;
  while ((n + s - 1) / s > budget) s *= 2;
  return s;
}

void SpacingSampler::add(const double* xyz, size_t n) {
  for (size_t i = 0; i < n; ++i, ++seen_) {
    if (seen_ % stride_ != 0) continue;
    sample_.insert(sample_.end(), xyz + 3 * i, xyz + 3 * i + 3);
    if (sample_.size() / 3 > budget_) {  // keep every other sampled point: stride doubles
      size_t w = 0;
      for (size_t j = 0; j < sample_.size() / 3; j += 2, ++w) std::copy_n(&sample_[3 * j], 3, &sample_[3 * w]);
      sample_.resize(3 * w);
      stride_ *= 2;
    }
  }
}

double SpacingSampler::spacing() const {
  const size_t m = sample_.size() / 3;
  if (m == 0 || seen_ == 0) return std::nan("");
  return spacingOfPoints(sample_.data(), m, double(m) / double(seen_));
}

}  // namespace mscale::spatial
