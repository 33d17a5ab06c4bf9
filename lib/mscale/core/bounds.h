// Bounds3: an axis-aligned box in double precision.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace mscale {

struct Bounds3 {
  std::array<double, 3> min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity()};
  std::array<double, 3> max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity()};

  bool empty() const { return min[0] > max[0]; }
  void extend(const double* p) {
    for (int k = 0; k < 3; ++k) {
      min[k] = std::min(min[k], p[k]);
      max[k] = std::max(max[k], p[k]);
    }
  }
  void extend(const Bounds3& b) {
    if (b.empty()) return;
    extend(b.min.data());
    extend(b.max.data());
  }
  double diagonal() const;
  std::array<double, 3> center() const {
    return {0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), 0.5 * (min[2] + max[2])};
  }
};

inline double Bounds3::diagonal() const {
  if (empty()) return 0;
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (max[k] - min[k]) * (max[k] - min[k]);
  return std::sqrt(s);
}

}  // namespace mscale
