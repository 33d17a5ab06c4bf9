// Pertinence (seed 002 Eq. 5, typo fixed): against a literal transcription of the formula, whose
// third factor runs over the minima strictly inside the pair's interval, and a hand-computed case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mscale/multiscale/pertinence.h"
#include "mscale/multiscale/pertinent_scales.h"

using namespace mscale::multiscale;

namespace {
double phi(double x) { return std::pow(std::min(1.0, x * x) - 1.0, 2); }

/// Eq. 5 and the beta sum written out for increasing scales, extrema as documented.
std::vector<double> literal(const std::vector<double>& v, double hV, double HV) {
  const size_t L = v.size();
  auto isMin = [&](size_t i) { return i > 0 && v[i] < v[i - 1] && (i + 1 == L || v[i] <= v[i + 1]); };
  auto isMax = [&](size_t j) { return (j == 0 || v[j] > v[j - 1]) && (j + 1 == L || v[j] >= v[j + 1]); };
  std::vector<double> beta(L, 0);
  for (size_t i = 0; i < L; ++i) {
    if (!isMin(i)) continue;
    for (size_t j = i + 1; j < L; ++j) {
      if (!isMax(j)) continue;
      double prod = 1;
      for (size_t k = i + 1; k < j; ++k)
        if (isMin(k)) prod *= 1 - phi(v[k] / hV);
      beta[i] += (std::min(HV, v[j]) - v[i]) * phi(v[i] / hV) * prod;
    }
  }
  return beta;
}
}  // namespace

TEST(Pertinence, MatchesTheFormulaOnProfiles) {
  const std::vector<std::vector<double>> profiles = {
      {0.01, 0.5, 3.0, 0.05, 0.02, 0.9, 0.1, 0.4},        // two minima, clamped maximum
      {0.3, 0.2, 0.1, 0.05, 0.01},                         // decreasing: minimum at the largest scale only
      {0.001, 0.002, 0.01, 0.3, 1.5, 0.02, 0.8, 0.01, 2.5},
      {0.05, 0.05, 0.05, 0.05}};                           // flat: plateau
  for (const auto& inc : profiles) {
    const size_t L = inc.size();
    std::vector<double> store(L), beta(L);
    for (size_t i = 0; i < L; ++i) store[L - 1 - i] = inc[i];  // the store's order: coarsest first
    pertinence(store.data(), L, PertinenceParams{}, beta.data());
    const auto expect = literal(inc, 0.2, 2.0);
    for (size_t i = 0; i < L; ++i) EXPECT_NEAR(beta[L - 1 - i], expect[i], 1e-15) << "scale " << i;
  }
}

TEST(Pertinence, HandComputedCase) {
  // Increasing scales: v = (0.1, 1.0, 0.05, 3.0). Minimum at 2 (the smallest scale is never
  // one), maxima at 1 and 3. beta_2 = (2 - 0.05) phi(0.25).
  const double p025 = std::pow(0.0625 - 1, 2);
  const double store[4] = {3.0, 0.05, 1.0, 0.1};
  double beta[4];
  pertinence(store, 4, PertinenceParams{}, beta);
  EXPECT_EQ(beta[3], 0.0);
  EXPECT_NEAR(beta[1], 1.95 * p025, 1e-15);
  EXPECT_EQ(beta[2], 0.0);
  EXPECT_EQ(beta[0], 0.0);
}

TEST(Pertinence, ThirdFactorCountsOnlyTheMinimaInsideTheInterval) {
  // Increasing scales: v = (0.4, 0.1, 0.06, 0.12, 0.04, 0.15, 1.5).
  // Minima: level 2 (0.06) and level 4 (0.04); level 1 falls on to level 2, so it is no minimum.
  // Maxima: level 3 (0.12) and level 6 (1.5, the largest scale). Level 5 (0.15) is neither, and
  // 1 - phi(0.15 / 0.2) = 0.81 would change both pairs that span it if it were counted.
  //   beta_2 = (0.12 - 0.06) phi(0.3) + (1.5 - 0.06) phi(0.3) (1 - phi(0.2))   [minimum 4 inside]
  //   beta_4 = (1.5 - 0.04) phi(0.2)                                            [nothing inside]
  const double phi03 = (0.09 - 1) * (0.09 - 1), phi02 = (0.04 - 1) * (0.04 - 1);
  const double inc[7] = {0.4, 0.1, 0.06, 0.12, 0.04, 0.15, 1.5};
  double store[7], beta[7];
  for (int i = 0; i < 7; ++i) store[6 - i] = inc[i];
  pertinence(store, 7, PertinenceParams{}, beta);
  EXPECT_NEAR(beta[6 - 2], 0.06 * phi03 + 1.44 * phi03 * (1 - phi02), 1e-15);
  EXPECT_NEAR(beta[6 - 4], 1.46 * phi02, 1e-15);
  for (int i : {0, 1, 3, 5, 6}) EXPECT_EQ(beta[6 - i], 0.0) << "level " << i << " is no minimum";
}

// levelMedians against a sort of every level's finite values, for an odd and an even count,
// values spread over many bins and values that share their top 16 bits, NaN left out.
TEST(LevelMedians, EqualTheMediansOfASort) {
  std::mt19937 rng(7);
  std::normal_distribution<float> spread(0.0f, 100.0f);
  for (size_t rows : {size_t(1), size_t(1000), size_t(1001)}) {
    const size_t L = 4;
    std::vector<float> v(rows * L);
    for (size_t i = 0; i < rows; ++i) {
      v[i * L + 0] = spread(rng);                                   // many bins
      v[i * L + 1] = 1.0f + 1e-6f * float(i % 37);                  // one bin: the top 16 bits agree
      v[i * L + 2] = i % 3 == 0 ? NAN : -spread(rng);               // a third missing
      v[i * L + 3] = NAN;                                           // none: NaN
    }
    const auto got = levelMedians(L, [&](const RowVisitor& visit) {
      for (size_t i = 0; i < rows; ++i) visit(&v[i * L]);
    });
    for (size_t l = 0; l < L; ++l) {
      std::vector<float> finite;
      for (size_t i = 0; i < rows; ++i)
        if (std::isfinite(v[i * L + l])) finite.push_back(v[i * L + l]);
      std::sort(finite.begin(), finite.end());
      if (finite.empty()) {
        EXPECT_TRUE(std::isnan(got[l])) << "level " << l;
        continue;
      }
      const size_t n = finite.size();
      const double expected = 0.5 * (double(finite[(n - 1) / 2]) + double(finite[n / 2]));
      EXPECT_EQ(got[l], expected) << rows << " rows, level " << l;
    }
  }
}
