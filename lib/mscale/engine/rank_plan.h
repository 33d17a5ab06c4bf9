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

/// Tiles of `grid` to ranks by their estimated cost: contiguous runs along the Morton curve of
/// the tiles' coordinates, so that each rank's tiles form a compact region and few of the
/// points it needs belong to other ranks.
std::vector<int> assignTilesOfGrid(const TileGrid& grid, const std::vector<TileEstimate>& tiles, int ranks);

/// What a plan asks of each rank, from the tiles' estimates (`--plan-only`, bench/).
struct PlanFigures {
  int ranks = 0;
  uint64_t tiles = 0, points = 0;
  double balance = 0;       // max over mean of the ranks' estimated cost (1 is perfect)
  double haloOverhead = 0;      // the largest over ranks of (points of other ranks it needs) / (points it owns)
  double tileHaloOverhead = 0;  // the largest over ranks of (halo points its tiles load) / (points it owns):
                                // what pass 3 reads, halos between a rank's own tiles included
  std::vector<double> cost;  // per rank
  std::vector<uint64_t> owned, halo, tileHalo, tilesOf;  // per rank
  /// The figures as a JSON object (one line).
  std::string json() const;
};
/// `rankHalo`: OccupancyCounter::estimateRankHalo of the same plan.
PlanFigures planFigures(const std::vector<TileEstimate>& tiles, const std::vector<int>& owner, int ranks,
                        const std::vector<uint64_t>& rankHalo);

}  // namespace mscale::engine
