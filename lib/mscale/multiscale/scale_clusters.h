// Pertinent scales of a region: weighted k-means++ on the scale axis and the choice of k
// (seed 002 §4.3, Eq. 6 to 8; REFERENCE.md §e).
#pragma once
#include <cstdint>
#include <vector>

#include "mscale/multiscale/scale_cluster_params.h"

namespace mscale::multiscale {

/// A range of decomposition levels [first, last] (level 0 = coarsest); empty when first > last.
struct LevelRange {
  int first = 0, last = -1;
  bool empty() const { return first > last; }
  bool contains(int l) const { return l >= first && l <= last; }
};

struct ScaleClusters {
  int k = 0;                        // number of pertinent scales (0: the region has no pertinence mass)
  std::vector<double> centres;      // c_1 > ... > c_k, absolute units
  std::vector<LevelRange> bands;    // b_0 .. b_k (Eq. 8)
  std::vector<double> s;            // s[k - 1] = s_k (Eq. 7) of the best clustering into k, k = 1..k_max
  std::vector<double> alpha;        // alpha[k - 1] = s_k / s_{k-1}, alpha_1 = 1 (k = 1 has no predecessor)
  std::vector<double> pham;         // pham[k - 1] = f(k) = alpha_k / ((k-1)/k)^2, f(1) = 1 (REFERENCE §e)
  std::vector<int> cluster;         // per level: its cluster (0 = the coarsest centre c_1) for the chosen k
};

/// Eq. 6 to 8 over the scales t (on the axis of params.logAxis) (decreasing, /scales/t) and the accumulated pertinence beta_l.
/// For each k in [1, k_max]: weighted k-means++ seeding (the first centre drawn among the t_l
/// with probability ~ beta_l, each next with probability ~ beta_l d(t_l)^2), then Lloyd
/// iterations with weighted means; `restarts` runs plus one run started from the best
/// (k-1)-clustering and one more drawn centre, the lowest s_k kept, so s_k never increases
/// with k. The choice of k follows the seed: the k in [2, k_max] with the smallest
/// alpha_k = s_k / s_{k-1}. The seed's rule never answers k = 1, so Pham et al.'s test
/// decides it: for structureless 1-D data alpha_k is ((k-1)/k)^2 (uniform weights; Pham's
/// recursion with N_d = 1 gives the same 1/4 at k = 2), and when the chosen alpha_k is not
/// below 0.85 times that, splitting the scale axis gains no more than on a featureless
/// distribution: k = 1. k = 0 when beta is zero everywhere or its mass is negligible.
/// The search stops before a degenerate distortion (s_k <= degenerate x s_1), which comes
/// at the latest when k reaches the number of weighted levels: so a region with two tight
/// groups of levels and five weighted levels in all gets k = 2 rather than the trivial k = 5
/// (alpha = 0), and two weighted levels alone give k = 1 (no distortion to compare with).
ScaleClusters findPertinentScales(const std::vector<double>& t, const std::vector<double>& beta,
                                  const ScaleClusterParams& params = {});

/// The bands of Eq. 8 for centres c_1 > ... > c_k over scales t (decreasing): b_0 = levels with
/// t_l >= c_1, b_j = levels with c_{j+1} <= t_l < c_j, b_k = levels with t_l < c_k.
std::vector<LevelRange> bandsOf(const std::vector<double>& t, const std::vector<double>& centres);

}  // namespace mscale::multiscale
