// GLS descriptors of oriented algebraic-sphere fits at many scales in one pass: tau, eta,
// kappa, their analytic scale derivatives and the geometric variation nu (Mellado et al.
// 2012; seed 002 §3 and Eq. 4; REFERENCE.md §a, §b; DESIGN §7 "scale sweep").
#pragma once
#include <cstdint>
#include <vector>

#include "mscale/fit/algebraic_sphere.h"
#include "mscale/fit/local_points.h"
#include "mscale/fit/pca_normal.h"
#include "mscale/spatial/kd_tree.h"

namespace mscale::fit {

/// One fit at (q, t). Units: tau in length, kappa in 1/length, nu dimensionless.
struct GlsSample {
  double tau = 0, kappa = 0;
  Vec3 eta{0, 0, 0};
  double dtau = 0, dkappa = 0;  // d/dt
  Vec3 deta{0, 0, 0};
  double nu = 0;                // (dtau/dt)^2 + (t |deta/dt|)^2 + (t^2 dkappa/dt)^2
  AlgebraicSphere sphere;       // Pratt-normalised, in the frame centred at q
  uint32_t neighbours = 0;      // points with non-zero weight
  FitStatus status = FitStatus::Undefined;
};

/// Weighted sums of the oriented sphere fit: W, P = sum w p, N = sum w n, Spn = sum w p.n,
/// Spp = sum w |p|^2, with p local to the evaluation point.
struct FitSums {
  double w = 0;
  Vec3 p{0, 0, 0}, n{0, 0, 0};
  double pn = 0, pp = 0;
};

/// Fits from sums (REFERENCE §a, closed form of Ponca's OrientedSphereFit and MeshLab's APSS):
///   num = Spn - P.N/W, den = Spp - P.P/W, uq = num / (2 den), ul = (N - 2 uq P)/W,
///   uc = -(ul.P + uq Spp)/W,
/// then Pratt-normalised descriptors tau = uc/rho, eta = ul/|ul|, kappa = 2 uq/rho and, from
/// the derivative sums dS (the same sums with dw/dt in place of w), their t-derivatives
/// (REFERENCE §b).
/// Status: Undefined with fewer than 3 weighted neighbours, a vanishing gradient, or no spread
/// (den <= 1e-12 max(Spp, P.P/W): every neighbour at one position, as Ponca reports it);
/// Unstable with fewer than 6 (Ponca's thresholds), else Stable.
GlsSample glsFromSums(const FitSums& s, const FitSums& ds, double t, uint32_t neighbours);
/// The same without the derivatives when `ds` is null: dtau, deta, dkappa and nu stay 0 (the
/// projections' fits, which read the sphere only).
GlsSample glsFromSums(const FitSums& s, const FitSums* ds, double t, uint32_t neighbours);

/// The plain per-scale fit: sums over neighbours with w = phi(d/t), phi(x) = (x^2 - 1)^2 for
/// x < 1 (seed 002 Eq. 2), dw/dt = 4 d^2 (t^2 - d^2) / t^5. The reference the sweep is tested
/// against; also used where only one scale is needed.
GlsSample glsFit(const double* xyz, const float* normals, const double q[3], const std::vector<spatial::Neighbor>& nb,
                 double t);

/// The fit of glsFit without derivatives (dtau, deta, dkappa, nu stay 0) at the point c and
/// scale t, over the entries [0, end) of pts that lie strictly within t of c (c and pts in
/// the same frame; the sphere comes out in the frame centred at c). The sums are in fixed
/// point as in ScaleSweep, so the result depends on the set of points only, never on their
/// order or on which extra entries lie in [0, end): the fit the decomposition's projections
/// iterate on.
GlsSample sphereFitLocal(const LocalPoints& pts, size_t end, const double c[3], double t);

/// All scales at once (DESIGN §7). Inside the support, phi(d/t) = 1 - 2 d^2/t^2 + d^4/t^4 is a
/// polynomial in 1/t^2, so every sum is A0 - 2 A2/t^2 + A4/t^4 and its t-derivative
/// 4 A2/t^3 - 4 A4/t^5, with Ak(t) = sum over d < t of d^k m for each moment m. Neighbours are
/// put in rings by the finest scale that still contains them and the rings summed from fine
/// to coarse: one pass over the neighbours of the largest scale serves all L scales.
/// Determinism: inside a ring every term is scaled by powers of 1/t_b to at most 1, rounded to
/// F = min(50, 62 - bits(n)) fractional bits for n neighbours (50 for up to 4095) and summed
/// in 64-bit integers, which cannot overflow; so sums do not depend on neighbour order (hence
/// not on tiles or threads). Rings are then combined in a fixed order in double.
class ScaleSweep {
 public:
  /// `scales` strictly decreasing (index 0 = coarsest, as /scales/t). The sort's rings are
  /// finer than the scales: each ring between two scales is cut into `subdivisions` at
  /// radii spaced by the same ratio, and more such radii continue beyond scales[0] up to
  /// `outer` (the radius the caller gathers neighbours within, if larger), so that a fit of
  /// radius r near q reads a prefix reaching little beyond r (multiscale::FitSource).
  explicit ScaleSweep(std::vector<double> scales, double outer = 0, int subdivisions = 1);
  const std::vector<double>& scales() const { return t_; }
  /// The radii of the sort, strictly decreasing: every scale, the subdivisions, and the radii
  /// beyond scales[0]. ringSort's ringEnd has one entry per radius.
  const std::vector<double>& prefixRadii() const { return radii_; }

  /// The neighbours nb of q (any order, any radius; d2 as the tree computed it) in q's frame,
  /// sorted into rings: finest first, points beyond prefixRadii()[0] last, so that the points
  /// strictly within prefixRadii()[m] are the first ringEnd[m]. A prefix of `out` then serves
  /// any fit near q (multiscale::FitSource). The order inside a ring is unspecified.
  void ringSort(const double* xyz, const float* normals, const double q[3], const std::vector<spatial::Neighbor>& nb,
                LocalPoints& out, std::vector<uint32_t>& ringEnd) const;
  /// The same with unit normals (fit::unitNormals).
  void ringSort(const double* xyz, const double* unitNormals, const double q[3],
                const std::vector<spatial::Neighbor>& nb, LocalPoints& out, std::vector<uint32_t>& ringEnd) const;
  /// One sample per scale from ring-sorted points (ringEnd as ringSort gives it).
  void compute(const LocalPoints& rings, const std::vector<uint32_t>& ringEnd, std::vector<GlsSample>& out) const;
  /// Neighbours of q within scales[0], in any order (indices into xyz / normals).
  void compute(const double* xyz, const float* normals, const double q[3], const std::vector<spatial::Neighbor>& nb,
               std::vector<GlsSample>& out) const;

 private:
  std::vector<double> t_, t2_;
  std::vector<double> radii_;     // the sort's radii, decreasing
  std::vector<size_t> atScale_;   // radii_[atScale_[l]] == t_[l]
  std::vector<std::vector<double>> tpow_;  // tpow_[l][e] = t_l^e, e = 0..6
  // Ring of d^2 by table lookup (see the constructor).
  uint32_t ringKey(double d2) const;
  template <class Normal>
  void ringSortImpl(const double* xyz, const Normal* normals, const double q[3],
                    const std::vector<spatial::Neighbor>& nb, LocalPoints& out, std::vector<uint32_t>& ringEnd) const;
  std::vector<double> keyBound_;
  uint64_t lowBits_ = 0;
  int shift_ = 0;
  std::vector<uint32_t> keyOfCell_;
  bool oneStep_ = false;  // no cell holds two ring boundaries: the keys need no loop
};

/// L scales spread logarithmically from tmax down to tmin (seed 002 §6: 2x to 30x spacing).
std::vector<double> logScales(double tmin, double tmax, size_t count);

}  // namespace mscale::fit
