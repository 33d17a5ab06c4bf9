#include "mscale/multiscale/pertinence.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mscale::multiscale {

namespace {
double phi(double x) {
  const double m = std::min(1.0, x * x) - 1.0;
  return m * m;
}
}  // namespace

void pertinence(const double* nuStore, size_t L, const PertinenceParams& p, double* betaStore) {
  // Work in increasing scale: v[i] = nu at the i-th smallest scale.
  std::vector<double> v(L), beta(L, 0.0);
  for (size_t i = 0; i < L; ++i) v[i] = nuStore[L - 1 - i];
  auto finite = [&](size_t i) { return std::isfinite(v[i]); };
  auto isMin = [&](size_t i) {
    if (!finite(i)) return false;
    // The finest scale is never a minimum: whether nu falls further below the range is not
    // observed, and counting it put a spurious pertinent scale at t_min on every cloud.
    if (i == 0 || !(v[i] < v[i - 1])) return false;
    if (i + 1 < L && !(v[i] <= v[i + 1])) return false;
    return true;
  };
  auto isMax = [&](size_t j) {
    if (!finite(j)) return false;
    if (j > 0 && !(v[j] > v[j - 1])) return false;
    if (j + 1 < L && !(v[j] >= v[j + 1])) return false;
    return true;
  };
  for (size_t i = 0; i < L; ++i) {
    if (!isMin(i)) continue;
    const double strength = phi(v[i] / p.hV);
    double between = 1.0;  // prod over the minima t_k, i < k < j, of (1 - phi(v_k / h_V))
    double sum = 0;
    for (size_t j = i + 1; j < L; ++j) {
      if (isMax(j)) sum += (std::min(p.HV, v[j]) - v[i]) * strength * between;
      if (isMin(j)) between *= 1.0 - phi(v[j] / p.hV);
    }
    beta[i] = sum;
  }
  for (size_t i = 0; i < L; ++i) betaStore[L - 1 - i] = beta[i];
}

}  // namespace mscale::multiscale
