#include "mscale/salient/embedding.h"
#include "mscale/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

namespace mscale::salient {

std::vector<std::array<double, 2>> classicalMds(const std::vector<double>& D, size_t n) {
  if (D.size() != n * n) throw UsageError("classicalMds: the matrix is not n x n");
  std::vector<std::array<double, 2>> X(n, {0.0, 0.0});
  if (n < 2) return X;
  Eigen::MatrixXd B(n, n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) B(long(i), long(j)) = -0.5 * D[i * n + j] * D[i * n + j];
  const Eigen::VectorXd rowMean = B.rowwise().mean();
  const double mean = rowMean.mean();
  for (long i = 0; i < long(n); ++i)
    for (long j = 0; j < long(n); ++j) B(i, j) += mean - rowMean(i) - rowMean(j);  // J B J, B symmetric
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B);  // ascending
  for (int axis = 0; axis < 2 && axis < int(n); ++axis) {
    const long c = long(n) - 1 - axis;
    const double lambda = std::max(0.0, eig.eigenvalues()(c));
    Eigen::VectorXd v = eig.eigenvectors().col(c);
    long big = 0;
    for (long i = 1; i < long(n); ++i)
      if (std::fabs(v(i)) > std::fabs(v(big))) big = i;
    if (v(big) < 0) v = -v;
    for (size_t i = 0; i < n; ++i) X[i][size_t(axis)] = std::sqrt(lambda) * v(long(i));
  }
  return X;
}

namespace {
double d2(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
}

/// One k-means run: k-means++ seeds from `rng`, Lloyd until the labels stop changing.
double lloyd(const std::vector<std::array<double, 2>>& X, size_t k, std::mt19937_64& rng, std::vector<uint32_t>& label) {
  const size_t n = X.size();
  std::vector<std::array<double, 2>> c;
  std::uniform_real_distribution<double> U(0, 1);
  c.push_back(X[size_t(U(rng) * double(n)) % n]);
  std::vector<double> near(n);
  while (c.size() < k) {
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
      near[i] = std::numeric_limits<double>::infinity();
      for (const auto& q : c) near[i] = std::min(near[i], d2(X[i], q));
      sum += near[i];
    }
    if (!(sum > 0)) break;  // fewer distinct points than k
    double pick = U(rng) * sum;
    size_t i = 0;
    for (; i + 1 < n && pick >= near[i]; ++i) pick -= near[i];
    c.push_back(X[i]);
  }
  label.assign(n, 0);
  for (int it = 0; it < 300; ++it) {
    bool changed = it == 0;
    for (size_t i = 0; i < n; ++i) {
      uint32_t best = 0;
      for (size_t j = 1; j < c.size(); ++j)
        if (d2(X[i], c[j]) < d2(X[i], c[best])) best = uint32_t(j);
      changed = changed || best != label[i];
      label[i] = best;
    }
    if (!changed) break;
    std::vector<std::array<double, 3>> acc(c.size(), {0, 0, 0});
    for (size_t i = 0; i < n; ++i) acc[label[i]][0] += X[i][0], acc[label[i]][1] += X[i][1], acc[label[i]][2] += 1;
    for (size_t j = 0; j < c.size(); ++j)
      if (acc[j][2] > 0) c[j] = {acc[j][0] / acc[j][2], acc[j][1] / acc[j][2]};
  }
  double S = 0;
  for (size_t i = 0; i < n; ++i) S += d2(X[i], c[label[i]]);
  return S;
}
}  // namespace

Clustering kMeansPham(const std::vector<std::array<double, 2>>& X, size_t kMax, size_t restarts) {
  Clustering out;
  const size_t n = X.size();
  out.label.assign(n, 0);
  if (n < 2) {
    out.pham = {1.0};
    return out;
  }
  kMax = std::max<size_t>(1, std::min(kMax, n - 1));
  std::vector<std::vector<uint32_t>> labels(kMax + 1);
  std::vector<double> S(kMax + 1, 0.0);
  std::mt19937_64 rng(20120901);
  for (size_t k = 1; k <= kMax; ++k) {
    S[k] = std::numeric_limits<double>::infinity();
    for (size_t r = 0; r < (k == 1 ? 1 : restarts); ++r) {
      std::vector<uint32_t> l;
      const double s = lloyd(X, k, rng, l);
      if (s < S[k]) S[k] = s, labels[k] = l;
    }
  }
  const double Nd = 2;
  double alpha = 0;
  out.pham.assign(kMax, 1.0);
  for (size_t k = 2; k <= kMax; ++k) {
    alpha = k == 2 ? 1 - 3 / (4 * Nd) : alpha + (1 - alpha) / 6;
    out.pham[k - 1] = S[k - 1] != 0 ? S[k] / (alpha * S[k - 1]) : 1.0;
  }
  size_t best = 1;
  double bestF = 0.85;
  for (size_t k = 2; k <= kMax; ++k)
    if (out.pham[k - 1] < bestF) bestF = out.pham[k - 1], best = k;
  out.k = best;
  out.label = labels[best];
  return out;
}

}  // namespace mscale::salient
