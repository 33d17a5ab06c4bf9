// Average point spacing of a scan, estimated from a bounded deterministic sample.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mscale::spatial {

/// spacing = sqrt(area per point), with area per point = pi r6^2 / 6 where r6 is the distance
/// to the 6th nearest neighbour: the median over the sample. On a square grid of step h this
/// gives 1.02 h; on a Poisson sample of surface density rho about 1/sqrt(rho). When the points
/// are subsampled with fraction f (every s-th point), the sample's area per point is 1/f
/// times larger, so the estimate is multiplied by sqrt(f). NaN when fewer than 7 points.
double spacingOfPoints(const double* xyz, size_t n, double sampleFraction = 1.0);

/// The stride a SpacingSampler with `budget` ends with after `n` points: it keeps the points
/// whose index is a multiple of it, so that ranks reading slices of one scan can gather the
/// same sample (then spacingOfPoints(sample, m, m / n) is the sampler's spacing, bit for bit).
uint64_t samplerStride(uint64_t n, size_t budget = 200000);

/// Streams points in and keeps every s-th one, doubling s whenever the sample exceeds its
/// budget, so that memory stays bounded and the sample is the same for any chunking.
class SpacingSampler {
 public:
  explicit SpacingSampler(size_t budget = 200000) : budget_(budget) {}
  void add(const double* xyz, size_t n);
  double spacing() const;

 private:
  size_t budget_;
  uint64_t stride_ = 1, seen_ = 0;
  std::vector<double> sample_;
};

}  // namespace mscale::spatial
