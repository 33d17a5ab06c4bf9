// The plan of a distributed run: which rank computes which tile, and what that costs each rank.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/engine/tile_grid.h"

namespace mscale::engine {

/// Tiles to ranks, for costs indexed by tile: contiguous runs of tile indices (neighbouring
/// tiles share halo points, and a rank's tiles stay together in the spill), cut so that the
/// dearest run is as cheap as contiguous runs allow (a bisection on that bottleneck, greedy
/// fill). Deterministic: the same costs give the same plan on any machine.
std::vector<int> assignTiles(const std::vector<double>& cost, int ranks);

/// What a plan asks of each rank, from the tiles' estimates (`--plan-only`, bench/).
struct PlanFigures {
  int ranks = 0;
  uint64_t tiles = 0, points = 0;
  double balance = 0;       // max over mean of the ranks' estimated cost (1 is perfect)
  double haloOverhead = 0;  // the largest over ranks of (halo points loaded) / (points owned)
  std::vector<double> cost;  // per rank
  std::vector<uint64_t> owned, halo, tilesOf;  // per rank
  /// The figures as a JSON object (one line).
  std::string json() const;
};
PlanFigures planFigures(const std::vector<TileEstimate>& tiles, const std::vector<int>& owner, int ranks);

}  // namespace mscale::engine
