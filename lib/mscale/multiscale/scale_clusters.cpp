#include "mscale/multiscale/scale_clusters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace mscale::multiscale {

namespace {

/// A uniform double in [0, 1) from the 53 high bits: the same numbers on every platform,
/// unlike std::uniform_real_distribution.
double uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

/// Index drawn with probability proportional to w (w >= 0, sum > 0).
size_t draw(const std::vector<double>& w, std::mt19937_64& rng) {
  double total = 0;
  for (double v : w) total += v;
  const double u = uniform(rng) * total;
  double acc = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    acc += w[i];
    if (u < acc && w[i] > 0) return i;
  }
  for (size_t i = w.size(); i-- > 0;)
    if (w[i] > 0) return i;
  return 0;
}

struct Clustering {
  std::vector<double> centres;
  std::vector<int> cluster;
  double s = std::numeric_limits<double>::infinity();
};

/// Lloyd iterations from the given centres: assign each level to its nearest centre (ties to
/// the lower index), move each centre to the beta-weighted mean of its levels (a centre with
/// no weight stays). Every step lowers s or leaves it, so the loop stops.
Clustering lloyd(const std::vector<double>& t, const std::vector<double>& beta, std::vector<double> c) {
  Clustering out;
  const size_t L = t.size();
  std::vector<int> cl(L, -1);
  for (int iter = 0; iter < 200; ++iter) {
    bool changed = false;
    for (size_t l = 0; l < L; ++l) {
      int best = 0;
      for (size_t j = 1; j < c.size(); ++j)
        if (std::fabs(t[l] - c[j]) < std::fabs(t[l] - c[size_t(best)])) best = int(j);
      if (cl[l] != best) cl[l] = best, changed = true;
    }
    if (!changed) break;
    std::vector<double> sw(c.size(), 0), swt(c.size(), 0);
    for (size_t l = 0; l < L; ++l) sw[size_t(cl[l])] += beta[l], swt[size_t(cl[l])] += beta[l] * t[l];
    for (size_t j = 0; j < c.size(); ++j)
      if (sw[j] > 0) c[j] = swt[j] / sw[j];
  }
  out.s = 0;
  for (size_t l = 0; l < L; ++l) out.s += beta[l] * (t[l] - c[size_t(cl[l])]) * (t[l] - c[size_t(cl[l])]);
  out.centres = std::move(c);
  out.cluster = std::move(cl);
  return out;
}

/// k-means++ seeding (Arthur & Vassilvitskii 2007, weighted: seed 002 §4.3) continuing from
/// `start` centres until there are k.
std::vector<double> seedCentres(const std::vector<double>& t, const std::vector<double>& beta, std::vector<double> start,
                                size_t k, std::mt19937_64& rng) {
  std::vector<double> w(t.size());
  while (start.size() < k) {
    for (size_t l = 0; l < t.size(); ++l) {
      double d = std::numeric_limits<double>::infinity();
      for (double c : start) d = std::min(d, std::fabs(t[l] - c));
      w[l] = start.empty() ? beta[l] : beta[l] * d * d;
    }
    double total = 0;
    for (double v : w) total += v;
    if (!(total > 0)) break;  // every weighted level is a centre already
    start.push_back(t[draw(w, rng)]);
  }
  return start;
}

}  // namespace

std::vector<LevelRange> bandsOf(const std::vector<double>& t, const std::vector<double>& centres) {
  const int L = int(t.size()), k = int(centres.size());
  std::vector<LevelRange> bands(size_t(k) + 1);
  // The band of a level is the number of centres above its scale; levels go by decreasing t,
  // so each band is a run of consecutive levels.
  for (int l = 0; l < L; ++l) {
    int j = 0;
    while (j < k && t[size_t(l)] < centres[size_t(j)]) ++j;
    LevelRange& b = bands[size_t(j)];
    if (b.empty()) b = {l, l};
    else b.last = l;
  }
  return bands;
}

ScaleClusters findPertinentScales(const std::vector<double>& scales, const std::vector<double>& beta,
                                  const ScaleClusterParams& p) {
  ScaleClusters r;
  std::vector<double> t = scales;  // the clustering axis
  if (p.logAxis)
    for (double& v : t) v = std::log(v);
  const size_t L = t.size();
  std::vector<double> w(L);  // negative weights (none from Eq. 5) count as 0
  double mass = 0;
  int positive = 0;
  for (size_t l = 0; l < L; ++l) w[l] = std::max(0.0, beta[l]), mass += w[l], positive += w[l] > 0;
  r.cluster.assign(L, 0);
  if (!(mass > p.negligibleMass)) {
    r.k = 0;
    r.bands = bandsOf(scales, {});
    return r;
  }
  const int kMax = std::max(1, std::min(p.kMax, positive));
  std::mt19937_64 rng(p.seed);
  std::vector<Clustering> best(size_t(kMax) + 1);
  for (int k = 1; k <= kMax; ++k) {
    Clustering& b = best[size_t(k)];
    for (int run = 0; run < std::max(1, p.restarts); ++run) {
      Clustering c = lloyd(t, w, seedCentres(t, w, {}, size_t(k), rng));
      if (c.centres.size() == size_t(k) && c.s < b.s) b = std::move(c);
    }
    if (k > 1) {  // from the best (k-1)-clustering plus one drawn centre: s_k <= s_{k-1}
      Clustering c = lloyd(t, w, seedCentres(t, w, best[size_t(k - 1)].centres, size_t(k), rng));
      if (c.centres.size() == size_t(k) && c.s <= b.s) b = std::move(c);
    }
    r.s.push_back(b.s);
  }
  r.alpha.push_back(1.0);
  r.pham.push_back(1.0);
  for (int k = 2; k <= kMax; ++k) {
    const double prev = r.s[size_t(k - 2)];
    const double a = prev > 0 ? r.s[size_t(k - 1)] / prev : 1.0;
    r.alpha.push_back(a);
    const double uniformRatio = double(k - 1) * double(k - 1) / (double(k) * double(k));
    r.pham.push_back(a / uniformRatio);
  }
  int kSearch = 1;
  while (kSearch < kMax && r.s[size_t(kSearch)] > p.degenerate * r.s[0]) ++kSearch;
  int k = 1;
  for (int j = 2; j <= kSearch; ++j)
    if (r.alpha[size_t(j - 1)] < (k == 1 ? std::numeric_limits<double>::infinity() : r.alpha[size_t(k - 1)])) k = j;
  if (k > 1 && !(r.pham[size_t(k - 1)] < p.noStructure)) k = 1;
  r.k = k;
  // Centres in decreasing order, clusters renumbered to match.
  const Clustering& c = best[size_t(k)];
  std::vector<size_t> order(c.centres.size());
  for (size_t j = 0; j < order.size(); ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return c.centres[a] > c.centres[b]; });
  std::vector<int> rank(order.size());
  for (size_t j = 0; j < order.size(); ++j)
    r.centres.push_back(p.logAxis ? std::exp(c.centres[order[j]]) : c.centres[order[j]]), rank[order[j]] = int(j);
  for (size_t l = 0; l < L; ++l) r.cluster[l] = rank[size_t(c.cluster[l])];
  r.bands = bandsOf(scales, r.centres);
  return r;
}

}  // namespace mscale::multiscale
