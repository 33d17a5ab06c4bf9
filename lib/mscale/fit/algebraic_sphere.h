// AlgebraicSphere: s(x) = uc + ul.x + uq |x|^2 in a local frame (Guennebaud & Gross 2007;
// seed 002 Eq. 1; REFERENCE.md §a), with its Pratt normalisation and projection.
#pragma once
#include <array>
#include <cmath>

namespace mscale::fit {

using Vec3 = std::array<double, 3>;

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

struct AlgebraicSphere {
  double uc = 0;
  Vec3 ul{0, 0, 0};
  double uq = 0;

  /// ||u||_P^2 = |ul|^2 - 4 uc uq; after dividing u by ||u||_P, |grad s| = 1 on the zero set.
  double prattNorm2() const { return dot(ul, ul) - 4 * uc * uq; }
  double value(const Vec3& x) const { return uc + dot(ul, x) + uq * dot(x, x); }
  Vec3 gradient(const Vec3& x) const { return {ul[0] + 2 * uq * x[0], ul[1] + 2 * uq * x[1], ul[2] + 2 * uq * x[2]}; }

  /// One-step projection of x onto the zero set, exact for a sphere (REFERENCE §a):
  /// x' = x + lambda g with lambda = -2 s / (|g| (|g| + sqrt(|g|^2 - 4 uq s))), g = grad s(x).
  /// The cancellation-free form; at uq = 0 it is the plane projection x - s g / |g|^2.
  /// Returns false (x unchanged) when the gradient vanishes or the root is imaginary.
  bool project(Vec3& x) const {
    const Vec3 g = gradient(x);
    const double s = value(x);
    const double gg = dot(g, g);
    const double disc = gg - 4 * uq * s;
    if (!(gg > 0) || !(disc >= 0)) return false;
    const double ng = std::sqrt(gg);
    const double lambda = -2 * s / (ng * (ng + std::sqrt(disc)));
    for (int k = 0; k < 3; ++k) x[size_t(k)] += lambda * g[size_t(k)];
    return true;
  }
};

}  // namespace mscale::fit
