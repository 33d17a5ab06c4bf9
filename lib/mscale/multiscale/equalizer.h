// Equalizer: interactive-speed reconstruction of an edited surface from its multi-scale
// decomposition (seed 002 §5, Eq. 3).
#pragma once
#include <cstddef>
#include <vector>

#include "mscale/multiscale/scale_clusters.h"

namespace mscale::multiscale {

/// Eq. 3, P(a) = P^0 + sum_l a_l D^l, rewritten around the input P^L = P^0 + sum_l D^l:
///   P(a) = P^L + sum_l (a_l - 1) D^l,
/// so that gains of 1 give the input back bit for bit. The slider of band b sets a_l = g_b for
/// every level l of the band; the constructor sums each band's displacements once,
/// S_b = sum_{l in b} D^l (double sums stored as float), and apply() then costs one pass over
/// N x bands vectors:
///   P_i = P^L_i + w_i sum_b (g_b - 1) S_b,i,
/// with w_i the per-point strength of a local edit (1 everywhere for a global one): the
/// coefficients a_l(p_i) = 1 + w_i (g_b - 1) blend back to 1 where w_i falls to 0.
class Equalizer {
 public:
  /// input: N x 3 (P^L, /points/position); displacement: N x L x 3 (/multiscale/displacement).
  /// Bands must cover each level at most once; levels in no band keep a_l = 1.
  Equalizer(std::vector<double> input, const std::vector<float>& displacement, size_t levels,
            std::vector<LevelRange> bands);
  size_t points() const { return input_.size() / 3; }
  size_t bands() const { return bands_.size(); }

  /// out (N x 3) = the edited points for gains g_0..g_{bands-1}; weights (N, in [0, 1]) or
  /// null for a global edit. Runs in parallel; each point's arithmetic is fixed, so the result
  /// does not depend on the thread count.
  void apply(const std::vector<double>& gains, const float* weights, std::vector<double>& out) const;

 private:
  std::vector<double> input_;
  std::vector<float> sums_;  // N x bands x 3
  std::vector<LevelRange> bands_;
};

/// The strength of a local edit at distance d outside its region: 1 inside (d = 0), falling
/// smoothly (C1, 1 - 3u^2 + 2u^3 with u = d / falloff) to 0 at d >= falloff.
float editWeight(double d, double falloff);

}  // namespace mscale::multiscale
