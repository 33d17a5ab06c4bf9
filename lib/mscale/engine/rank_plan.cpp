#include "mscale/engine/rank_plan.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace mscale::engine {

namespace {

/// The number of contiguous runs greedy filling needs when no run may cost more than `cap`.
int runsNeeded(const std::vector<double>& cost, double cap) {
  int runs = 1;
  double sum = 0;
  for (double c : cost) {
    if (sum + c > cap && sum > 0) ++runs, sum = 0;
    sum += c;
  }
  return runs;
}

}  // namespace

std::vector<int> assignTiles(const std::vector<double>& cost, int ranks) {
  std::vector<int> owner(cost.size(), 0);
  if (ranks <= 1 || cost.empty()) return owner;
  double lo = *std::max_element(cost.begin(), cost.end());
  double hi = std::accumulate(cost.begin(), cost.end(), 0.0);
  // The smallest cap with at most `ranks` runs, to a relative 1e-12 (the bisection is the same
  // sequence of doubles everywhere).
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = lo + (hi - lo) / 2;
    (runsNeeded(cost, mid) <= ranks ? hi : lo) = mid;
  }
  int rank = 0;
  double sum = 0;
  for (size_t t = 0; t < cost.size(); ++t) {
    if (sum + cost[t] > hi && sum > 0 && rank + 1 < ranks) ++rank, sum = 0;
    sum += cost[t];
    owner[t] = rank;
  }
  return owner;
}

PlanFigures planFigures(const std::vector<TileEstimate>& tiles, const std::vector<int>& owner, int ranks) {
  PlanFigures f;
  f.ranks = ranks;
  f.cost.assign(size_t(ranks), 0);
  f.owned.assign(size_t(ranks), 0);
  f.halo.assign(size_t(ranks), 0);
  f.tilesOf.assign(size_t(ranks), 0);
  for (size_t t = 0; t < tiles.size(); ++t) {
    if (tiles[t].owned == 0) continue;
    const size_t r = size_t(owner[t]);
    ++f.tiles, ++f.tilesOf[r];
    f.points += tiles[t].owned;
    f.cost[r] += tiles[t].cost;
    f.owned[r] += tiles[t].owned;
    f.halo[r] += tiles[t].halo;
  }
  const double total = std::accumulate(f.cost.begin(), f.cost.end(), 0.0);
  f.balance = total > 0 ? *std::max_element(f.cost.begin(), f.cost.end()) / (total / ranks) : 1.0;
  for (int r = 0; r < ranks; ++r)
    if (f.owned[size_t(r)]) f.haloOverhead = std::max(f.haloOverhead, double(f.halo[size_t(r)]) / double(f.owned[size_t(r)]));
  return f;
}

std::string PlanFigures::json() const {
  uint64_t maxOwned = 0, minOwned = owned.empty() ? 0 : owned[0];
  for (uint64_t o : owned) maxOwned = std::max(maxOwned, o), minOwned = std::min(minOwned, o);
  char text[512];
  std::snprintf(text, sizeof text,
                "{\"ranks\": %d, \"tiles\": %llu, \"points\": %llu, \"load_balance\": %.4f, \"halo_overhead\": %.4f, "
                "\"owned_min\": %llu, \"owned_max\": %llu}",
                ranks, (unsigned long long)tiles, (unsigned long long)points, balance, haloOverhead,
                (unsigned long long)minOwned, (unsigned long long)maxOwned);
  return text;
}

}  // namespace mscale::engine
