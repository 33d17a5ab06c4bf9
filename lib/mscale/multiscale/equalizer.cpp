#include "mscale/multiscale/equalizer.h"
#include "mscale/core/error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace mscale::multiscale {

Equalizer::Equalizer(std::vector<double> input, const std::vector<float>& displacement, size_t levels,
                     std::vector<LevelRange> bands)
    : input_(std::move(input)), bands_(std::move(bands)) {
  const size_t n = input_.size() / 3, B = bands_.size();
  if (displacement.size() != n * levels * 3) throw UsageError("Equalizer: displacement is not N x L x 3");
  // Levels outside every band keep their displacement (gain 1); a level in two bands, or one
  // the decomposition does not have, is a layout no gain can mean.
  std::vector<int> owner(levels, -1);
  for (size_t b = 0; b < B; ++b) {
    const auto& band = bands_[b];
    if (band.empty()) continue;
    if (band.first < 0 || size_t(band.last) >= levels)
      throw UsageError("band " + std::to_string(b) + " (levels " + std::to_string(band.first) + ".." +
                       std::to_string(band.last) + ") is not within the " + std::to_string(levels) + " levels 0.." +
                       std::to_string(levels - 1));
    for (int l = band.first; l <= band.last; ++l) {
      if (owner[size_t(l)] >= 0)
        throw UsageError("bands " + std::to_string(owner[size_t(l)]) + " and " + std::to_string(b) + " both hold level " +
                         std::to_string(l) + ": each level is in one band at most");
      owner[size_t(l)] = int(b);
    }
  }
  sums_.assign(n * B * 3, 0.0f);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i)
      for (size_t b = 0; b < B; ++b) {
        double s[3] = {0, 0, 0};
        for (int l = bands_[b].first; l <= bands_[b].last; ++l)
          for (int k = 0; k < 3; ++k) s[k] += double(displacement[(i * levels + size_t(l)) * 3 + size_t(k)]);
        for (int k = 0; k < 3; ++k) sums_[(i * B + b) * 3 + size_t(k)] = float(s[k]);
      }
  });
}

void Equalizer::apply(const std::vector<double>& gains, const float* weights, std::vector<double>& out) const {
  const size_t n = points(), B = bands_.size();
  if (gains.size() != B) throw UsageError("Equalizer: one gain per band");
  out.resize(3 * n);
  std::vector<double> g1(B);
  for (size_t b = 0; b < B; ++b) g1[b] = gains[b] - 1;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 16384), [&](const tbb::blocked_range<size_t>& r) {
    const double* gm = g1.data();
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const float* s = &sums_[i * B * 3];
      double d0 = 0, d1 = 0, d2 = 0;
      for (size_t b = 0; b < B; ++b) d0 += gm[b] * s[3 * b], d1 += gm[b] * s[3 * b + 1], d2 += gm[b] * s[3 * b + 2];
      const double w = weights ? double(weights[i]) : 1.0;
      out[3 * i] = input_[3 * i] + w * d0;
      out[3 * i + 1] = input_[3 * i + 1] + w * d1;
      out[3 * i + 2] = input_[3 * i + 2] + w * d2;
    }
  });
}

float editWeight(double d, double falloff) {
  if (!(d > 0)) return 1.0f;
  if (!(falloff > 0) || d >= falloff) return 0.0f;
  const double u = d / falloff;
  return float(1 - u * u * (3 - 2 * u));
}

}  // namespace mscale::multiscale
