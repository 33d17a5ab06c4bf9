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

std::vector<int> assignTilesOfGrid(const TileGrid& grid, const std::vector<TileEstimate>& tiles, int ranks) {
  // Morton codes of the tile coordinates (21 bits per axis), ties broken by index.
  std::vector<std::pair<uint64_t, size_t>> curve(tiles.size());
  for (size_t t = 0; t < tiles.size(); ++t) {
    const uint64_t c[3] = {t % uint64_t(grid.dims[0]), (t / uint64_t(grid.dims[0])) % uint64_t(grid.dims[1]),
                           t / uint64_t(grid.dims[0] * grid.dims[1])};
    uint64_t code = 0;
    for (int b = 20; b >= 0; --b)
      for (int k = 2; k >= 0; --k) code = (code << 1) | ((c[k] >> b) & 1u);
    curve[t] = {code, t};
  }
  std::sort(curve.begin(), curve.end());
  std::vector<double> cost(tiles.size());
  for (size_t i = 0; i < curve.size(); ++i) cost[i] = tiles[curve[i].second].cost;
  const std::vector<int> along = assignTiles(cost, ranks);
  std::vector<int> owner(tiles.size());
  for (size_t i = 0; i < curve.size(); ++i) owner[curve[i].second] = along[i];
  return owner;
}

PlanFigures planFigures(const std::vector<TileEstimate>& tiles, const std::vector<int>& owner, int ranks,
                        const std::vector<uint64_t>& rankHalo) {
  PlanFigures f;
  f.ranks = ranks;
  f.cost.assign(size_t(ranks), 0);
  f.owned.assign(size_t(ranks), 0);
  f.halo = rankHalo;
  f.tileHalo.assign(size_t(ranks), 0);
  f.tilesOf.assign(size_t(ranks), 0);
  for (size_t t = 0; t < tiles.size(); ++t) {
    if (tiles[t].owned == 0) continue;
    const size_t r = size_t(owner[t]);
    ++f.tiles, ++f.tilesOf[r];
    f.points += tiles[t].owned;
    f.cost[r] += tiles[t].cost;
    f.owned[r] += tiles[t].owned;
    f.tileHalo[r] += tiles[t].halo;
  }
  const double total = std::accumulate(f.cost.begin(), f.cost.end(), 0.0);
  f.balance = total > 0 ? *std::max_element(f.cost.begin(), f.cost.end()) / (total / ranks) : 1.0;
  for (size_t r = 0; r < size_t(ranks); ++r) {
    if (!f.owned[r]) continue;
    f.haloOverhead = std::max(f.haloOverhead, double(f.halo[r]) / double(f.owned[r]));
    f.tileHaloOverhead = std::max(f.tileHaloOverhead, double(f.tileHalo[r]) / double(f.owned[r]));
  }
  return f;
}

std::string PlanFigures::json() const {
  uint64_t maxOwned = 0, minOwned = owned.empty() ? 0 : owned[0];
  for (uint64_t o : owned) maxOwned = std::max(maxOwned, o), minOwned = std::min(minOwned, o);
  char text[512];
  std::snprintf(text, sizeof text,
                "{\"ranks\": %d, \"tiles\": %llu, \"points\": %llu, \"load_balance\": %.4f, \"halo_overhead\": %.4f, "
                "\"tile_halo_overhead\": %.4f, \"owned_min\": %llu, \"owned_max\": %llu}",
                ranks, (unsigned long long)tiles, (unsigned long long)points, balance, haloOverhead, tileHaloOverhead,
                (unsigned long long)minOwned, (unsigned long long)maxOwned);
  return text;
}

}  // namespace mscale::engine
