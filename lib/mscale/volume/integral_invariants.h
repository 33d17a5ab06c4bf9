// Multi-scale integral invariants (seed 001 §3.1; REFERENCE.md §c; Pottmann et al. 2007,
// Yang et al. 2006): the volume and covariance of B_r(p) ∩ D for a solid D and a point p on
// its boundary give the mean and principal curvatures at the scale r.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mscale/volume/solid_columns.h"

namespace mscale::volume {

/// The zeroth, first and second moments of B_r(p) ∩ D about p (local frame: p at the origin,
/// so far-away coordinates cost no digits), accumulated in double.
struct BallMoments {
  double volume = 0;
  std::array<double, 3> first{};   // integral of (x - p)
  std::array<double, 6> second{};  // integral of (x - p)(x - p)^T: xx, yy, zz, xy, xz, yz
  size_t undefinedRows = 0;        // rows of the ball where the solid is undefined (Fill::Oriented)
};

/// Per row of the lattice inside the ball: the chord [p_x - w, p_x + w], w^2 = r^2 - dy^2 - dz^2,
/// clipped against the row's inside intervals and integrated in closed form (1, x, x^2); the
/// row stands for a cell of h x h in (y, z), whose own spread adds h^2/12 to the yy and zz terms.
/// Rows are read eight at a time (SolidColumns::TileRow); those outside the disk get w = 0 and
/// add exact zeros, so the sums are those of the rows inside.
BallMoments ballMoments(const SolidColumns& solid, const std::array<double, 3>& p, double r);

enum class CurvatureStatus : uint8_t {
  Ok = 0,
  EmptyBall = 1,     // the ball misses the solid: p is not on its boundary
  FullBall = 2,      // the ball lies inside the solid: p is not on its boundary
  Unreliable = 3,    // the ball reaches rows where an open mesh leaves the solid undefined
};

struct CurvatureEstimate {
  double k1 = 0, k2 = 0;  // principal curvatures, k1 >= k2, positive where D is convex
  double mean = 0;        // from the volume: H = 8/(3r) - 4 V/(pi r^4)
  double gaussian = 0;    // k1 * k2
  std::array<double, 3> dir1{}, dir2{}, normal{};  // normal: outward
  CurvatureStatus status = CurvatureStatus::Ok;
};

/// REFERENCE §c. The covariance J = integral of (x - s)(x - s)^T about the barycentre s has
/// eigenvalues e0 <= e1 <= e2; eigvec(e0) is the normal (pointing from s to p: outward),
///   k1 = 6/(pi r^6) (e2 - 3 e1) + 8/(5r)  along eigvec(e1),
///   k2 = 6/(pi r^6) (e1 - 3 e2) + 8/(5r)  along eigvec(e2),
/// from lambda_a = 2 pi r^5/15 - pi/48 (3 k1 + k2) r^6 (the eigenvalue of e1's direction) and its twin.
/// The mean curvature comes from the volume, V = 2 pi r^3/3 - pi H r^4/4 (an estimate independent
/// of the covariance's).
CurvatureEstimate curvatureFromMoments(const BallMoments& m, double r);

}  // namespace mscale::volume
