// Closed triangle meshes of surfaces of revolution about z, for analytic integral-invariant
// checks: a profile (rho_i, z_i) swept over n angles; ends with rho = 0 become poles, a
// closed profile (the torus) wraps.
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "mscale/core/point_set.h"

namespace lathe {

inline mscale::PointSet sweep(const std::vector<std::array<double, 2>>& profile, size_t n, bool closedProfile) {
  mscale::PointSet p;
  const size_t m = profile.size();
  const bool poleA = !closedProfile && profile.front()[0] == 0, poleB = !closedProfile && profile.back()[0] == 0;
  std::vector<int64_t> first(m);  // first vertex of ring i (or the pole's only vertex)
  for (size_t i = 0; i < m; ++i) {
    first[i] = int64_t(p.size());
    const bool pole = (i == 0 && poleA) || (i + 1 == m && poleB);
    for (size_t a = 0; a < (pole ? 1 : n); ++a) {
      const double phi = 2 * M_PI * double(a) / double(n);
      p.positions.insert(p.positions.end(), {profile[i][0] * std::cos(phi), profile[i][0] * std::sin(phi), profile[i][1]});
    }
  }
  auto at = [&](size_t i, size_t a) {
    const bool pole = (i == 0 && poleA) || (i + 1 == m && poleB);
    return uint32_t(first[i] + (pole ? 0 : int64_t(a % n)));
  };
  const size_t bands = closedProfile ? m : m - 1;
  for (size_t i = 0; i < bands; ++i) {
    const size_t j = (i + 1) % m;
    for (size_t a = 0; a < n; ++a) {
      const uint32_t p00 = at(i, a), p01 = at(i, a + 1), p10 = at(j, a), p11 = at(j, a + 1);
      if (p00 != p01) p.faces.push_back({p00, p01, p11});
      if (p10 != p11) p.faces.push_back({p00, p11, p10});
    }
  }
  return p;
}

inline mscale::PointSet sphere(double R, size_t n) {
  std::vector<std::array<double, 2>> prof;
  for (size_t i = 0; i <= n / 2; ++i) {
    const double th = M_PI * double(i) / double(n / 2);
    prof.push_back({i == 0 || i == n / 2 ? 0.0 : R * std::sin(th), -R * std::cos(th)});
  }
  return sweep(prof, n, false);
}

inline mscale::PointSet torus(double R, double a, size_t n, size_t m) {
  std::vector<std::array<double, 2>> prof;
  for (size_t i = 0; i < m; ++i) {
    const double th = 2 * M_PI * double(i) / double(m);
    prof.push_back({R + a * std::cos(th), a * std::sin(th)});
  }
  return sweep(prof, n, true);
}

/// A capped cylinder of radius R from z = -H to H: rings every `dz`, caps with concentric rings.
inline mscale::PointSet cylinder(double R, double H, size_t n, double dz) {
  std::vector<std::array<double, 2>> prof;
  const size_t caps = size_t(std::ceil(R / dz)), side = size_t(std::ceil(2 * H / dz));
  for (size_t i = 0; i <= caps; ++i) prof.push_back({R * double(i) / double(caps), -H});
  for (size_t i = 1; i < side; ++i) prof.push_back({R, -H + 2 * H * double(i) / double(side)});
  for (size_t i = caps + 1; i-- > 0;) prof.push_back({R * double(i) / double(caps), H});
  return sweep(prof, n, false);
}

}  // namespace lathe
