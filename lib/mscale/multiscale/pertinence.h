// Point-wise pertinence of scales from a geometric-variation profile (seed 002 §4.2, Eq. 5,
// with the typo fixed as in REFERENCE.md: the first factor is min(H_V, v(T_j)) - v(t_i)).
#pragma once
#include <cstddef>

namespace mscale::multiscale {

struct PertinenceParams {
  double hV = 0.2;  // seed 002 §4.2
  double HV = 2.0;
};

/// beta(p, t_i) for one point. `nu` and `beta` hold L values in the store's order: index 0 is
/// the coarsest (largest) scale. With scales taken in increasing order t_1 < ... < t_L:
///   H(t_i, T_j) = (min(H_V, v(T_j)) - v(t_i)) * phi(v(t_i)/h_V) * prod_{minima t_i < t_k < T_j} (1 - phi(v(t_k)/h_V))
///   beta(p, t_i) = sum over maxima T_j > t_i of H(t_i, T_j) if t_i is a minimum of v, else 0,
/// phi(x) = (min(1, x^2) - 1)^2 (Eq. 2). The product runs over the minima {t_k} strictly inside
/// the interval, not over every level: the seed's third factor "penalizes pairs containing strong
/// minima in the interval they define" (Fig. 5), and t_k is the symbol of its set of minima.
/// Over every level, any pair spanning a stable interval (where v is small, so 1 - phi ~ 0) would
/// vanish and only short ripple pairs would survive. Extrema of the discrete profile: t_i is a minimum
/// when v_i < v at the next smaller scale and v_i <= v at the next larger one (the largest
/// scale may be one; the smallest never is, since whether v falls further below the range is
/// not observed); t_j is a maximum when v_j > v at the next smaller scale and v_j >= v at the
/// next larger one (a missing larger neighbour counts as satisfied, so the largest scale can
/// close the last stable interval). Non-finite values of v make no extremum.
void pertinence(const double* nu, size_t L, const PertinenceParams& p, double* beta);

}  // namespace mscale::multiscale
