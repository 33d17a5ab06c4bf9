// Spin images (Johnson and Hebert 1999; REFERENCE §g) as the shape signature of a salient
// feature (seed 001 §4.1).
#pragma once
#include <cstddef>
#include <array>
#include <cstdint>
#include <vector>

namespace mscale::salient {

struct SpinImageOptions {
  /// Width W in bins. PCL's layout (REFERENCE §g): rows alpha in [0, W b], columns beta in
  /// [-W b, W b], (W + 1) x (2W + 1) bins, bilinear splats, normalised to sum 1.
  size_t width = 16;
};

/// The image of the points `vertices` (weights `weight`, e.g. vertex areas, so that the image
/// does not depend on the tessellation) about the oriented basis point (p, n), with bin size
/// b = support / W: alpha = sqrt(|x - p|^2 - beta^2), beta = n . (x - p). Points beyond the
/// support are dropped. The support is the caller's: this project uses the feature's own
/// extent (largest |x - p| over its vertices), which compares shapes regardless of their size.
/// No support-angle test: the points are the feature's own, not a cluttered scene.
std::vector<double> spinImage(const std::vector<double>& positions, const std::vector<uint32_t>& vertices,
                              const std::vector<double>& weight, const std::array<double, 3>& p,
                              const std::array<double, 3>& n, double support, const SpinImageOptions& options = {});

/// Pearson correlation R of two images over all bins (REFERENCE §g with N = every bin; the
/// images are dense and of one layout); 1 - R is the distance used for MDS.
double spinCorrelation(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace mscale::salient
