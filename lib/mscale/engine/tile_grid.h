// TileGrid: a regular grid of cubic tiles over the scan's bounds, sized from point counts.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "mscale/core/bounds.h"

namespace mscale::engine {

struct TileGrid;

/// What the plan of a distributed run expects of one tile, from the fine occupancy alone,
/// before any point is binned.
struct TileEstimate {
  uint64_t owned = 0;  // points the tile owns (exact up to the rounding at fine-cell borders)
  uint64_t halo = 0;   // points outside the tile within the halo distance of its box, from
                       // the fine cells near it (points taken as uniform in each cell)
  double cost = 0;     // the compute estimate: points times the points around them, at the
                       // scale of a fine cell (sum of count^2 over the tile's cells)
};

/// Counts points on a fine grid of 2^kFineLevels cells per axis over the bounding cube, so
/// that a tile size can be chosen before any point is binned.
class OccupancyCounter {
 public:
  static constexpr int kFineLevels = 8;
  explicit OccupancyCounter(const Bounds3& bounds);
  void add(const double* p);
  /// The largest power-of-two tile edge (in fine cells, >= minCells) whose fullest tile owns
  /// at most maxPoints points; the smallest edge >= minCells when none does.
  int chooseTileCells(uint64_t maxPoints, int minCells) const;
  double cellSize() const { return cell_; }
  /// Owned and halo points and the cost of each tile of `grid`, whose edge is `cells` fine
  /// cells from this counter's origin (TileGrid::cover of chooseTileCells).
  std::vector<TileEstimate> estimateTiles(const TileGrid& grid, int cells, double halo) const;
  /// Per rank of a plan (`owner` by tile), the points of other ranks within `halo` of its
  /// tiles: what it reads beyond what it owns, each point once.
  std::vector<uint64_t> estimateRankHalo(const TileGrid& grid, int cells, double halo, const std::vector<int>& owner,
                                         int ranks) const;
  /// Adds `n` points to the fine cell (x, y, z), for plans of synthetic surveys (bench/).
  void addToCell(uint32_t x, uint32_t y, uint32_t z, uint64_t n);
  const std::array<double, 3>& origin() const { return origin_; }

 private:
  /// Calls `visit` for each occupied cell with its own tile (share 1), then for each other
  /// tile within `halo` with the share of the cell's points within reach of that tile.
  void visitCellsNearTiles(const TileGrid& grid, int cells, double halo,
                           const std::function<void(uint64_t n, size_t ownTile, size_t tile, double share)>& visit) const;
  std::array<double, 3> origin_;
  double cell_;
  std::unordered_map<uint32_t, uint64_t> counts_;
};

struct TileGrid {
  std::array<double, 3> origin{0, 0, 0};
  double edge = 1;
  std::array<int64_t, 3> dims{1, 1, 1};

  /// A grid of tiles of edge `edge` covering `bounds`.
  static TileGrid cover(const Bounds3& bounds, const std::array<double, 3>& origin, double edge);
  size_t count() const { return size_t(dims[0] * dims[1] * dims[2]); }
  std::array<int64_t, 3> cellOf(const double* p) const;
  size_t indexOf(const std::array<int64_t, 3>& c) const { return size_t((c[2] * dims[1] + c[1]) * dims[0] + c[0]); }
  size_t tileOf(const double* p) const { return indexOf(cellOf(p)); }
  /// Tiles other than p's own whose box lies within distance r of p (their halo needs p).
  void haloTiles(const double* p, double r, std::vector<size_t>& out) const;
};

}  // namespace mscale::engine
