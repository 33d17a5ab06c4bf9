#include "mscale/engine/tile_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mscale::engine {

namespace {
constexpr int kFine = 1 << OccupancyCounter::kFineLevels;
}

OccupancyCounter::OccupancyCounter(const Bounds3& b) {
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, b.max[k] - b.min[k]);
  if (!(extent > 0)) extent = 1;
  cell_ = extent * (1 + 1e-9) / kFine;
  origin_ = b.min;
}

void OccupancyCounter::add(const double* p) {
  uint32_t key = 0;
  for (int k = 2; k >= 0; --k) {
    int64_t c = int64_t(std::floor((p[k] - origin_[size_t(k)]) / cell_));
    c = std::clamp<int64_t>(c, 0, kFine - 1);
    key = key * kFine + uint32_t(c);
  }
  ++counts_[key];
}

void OccupancyCounter::addToCell(uint32_t x, uint32_t y, uint32_t z, uint64_t n) {
  const uint32_t f = uint32_t(kFine) - 1;
  counts_[(std::min(z, f) * kFine + std::min(y, f)) * kFine + std::min(x, f)] += n;
}

void OccupancyCounter::visitCellsNearTiles(
    const TileGrid& grid, int cells, double halo,
    const std::function<void(uint64_t n, size_t ownTile, size_t tile, double share)>& visit) const {
  // A fine cell is near a tile when its box lies within `halo` of the tile's box: in cells, up
  // to h = ceil(halo / cell) cells beyond each face.
  const int64_t h = halo > 0 ? int64_t(std::ceil(halo / cell_ - 1e-9)) : 0;
  for (const auto& [key, n] : counts_) {
    const int64_t c[3] = {int64_t(key % kFine), int64_t((key / kFine) % kFine), int64_t(key / (kFine * kFine))};
    std::array<int64_t, 3> own, lo, hi;
    for (int k = 0; k < 3; ++k) {
      own[size_t(k)] = std::min<int64_t>(c[k] / cells, grid.dims[size_t(k)] - 1);
      lo[size_t(k)] = std::max<int64_t>(0, (c[k] - h) / cells);
      hi[size_t(k)] = std::min<int64_t>(grid.dims[size_t(k)] - 1, (c[k] + h) / cells);
    }
    const size_t ownTile = grid.indexOf(own);
    visit(n, ownTile, ownTile, 1.0);
    for (int64_t z = lo[2]; z <= hi[2]; ++z)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t x = lo[0]; x <= hi[0]; ++x) {
          const std::array<int64_t, 3> t{x, y, z};
          if (t == own) continue;
          // The share of the cell within `halo` of the tile's box, its points taken as
          // uniform in the cell: per axis where the cell lies outside the tile's range, the
          // part of its extent nearer than `halo` (the box distance, not the Euclidean one).
          double share = 1;
          for (int k = 0; k < 3; ++k) {
            const int64_t b0 = t[size_t(k)] * cells, b1 = b0 + cells - 1;
            const int64_t gap = c[k] < b0 ? b0 - c[k] - 1 : c[k] > b1 ? c[k] - b1 - 1 : -1;
            if (gap >= 0) share *= std::clamp((halo - double(gap) * cell_) / cell_, 0.0, 1.0);
          }
          if (share > 0) visit(n, ownTile, grid.indexOf(t), share);
        }
  }
}

std::vector<TileEstimate> OccupancyCounter::estimateTiles(const TileGrid& grid, int cells, double halo) const {
  std::vector<TileEstimate> tiles(grid.count());
  visitCellsNearTiles(grid, cells, halo, [&](uint64_t n, size_t own, size_t tile, double share) {
    if (tile == own) {
      tiles[own].owned += n;
      tiles[own].cost += double(n) * double(n);
    } else {
      tiles[tile].halo += uint64_t(std::llround(share * double(n)));
    }
  });
  return tiles;
}

std::vector<uint64_t> OccupancyCounter::estimateRankHalo(const TileGrid& grid, int cells, double halo,
                                                         const std::vector<int>& owner, int ranks) const {
  // A cell near several tiles of one rank is read by that rank once: its largest share counts.
  std::vector<uint64_t> haloOf(size_t(ranks), 0);
  std::vector<double> share(size_t(ranks), 0);
  std::vector<int> touched;
  uint64_t cellPoints = 0;
  size_t cellTile = SIZE_MAX;
  auto flush = [&] {
    for (int r : touched) haloOf[size_t(r)] += uint64_t(std::llround(share[size_t(r)] * double(cellPoints))), share[size_t(r)] = 0;
    touched.clear();
  };
  visitCellsNearTiles(grid, cells, halo, [&](uint64_t n, size_t own, size_t tile, double s) {
    if (tile == own) {  // the visit of each cell starts with its own tile
      flush();
      cellPoints = n, cellTile = own;
      return;
    }
    const int r = owner[tile];
    if (r == owner[cellTile]) return;
    if (share[size_t(r)] == 0) touched.push_back(r);
    share[size_t(r)] = std::max(share[size_t(r)], s);
  });
  flush();
  return haloOf;
}

int OccupancyCounter::chooseTileCells(uint64_t maxPoints, int minCells) const {
  minCells = std::clamp(minCells, 1, kFine);
  int best = 0;
  for (int cells = kFine; cells >= 1; cells /= 2) {
    if (cells < minCells) break;
    std::unordered_map<uint32_t, uint64_t> tiles;
    uint64_t fullest = 0;
    for (const auto& [key, n] : counts_) {
      const uint32_t x = key % kFine, y = (key / kFine) % kFine, z = key / (kFine * kFine);
      const uint32_t t = ((z / uint32_t(cells)) * kFine + y / uint32_t(cells)) * kFine + x / uint32_t(cells);
      fullest = std::max(fullest, tiles[t] += n);
    }
    best = cells;
    if (fullest <= maxPoints) break;
  }
  return best ? best : minCells;
}

TileGrid TileGrid::cover(const Bounds3& b, const std::array<double, 3>& origin, double edge) {
  TileGrid g;
  g.origin = origin;
  g.edge = edge;
  for (int k = 0; k < 3; ++k)
    g.dims[size_t(k)] = std::max<int64_t>(1, int64_t(std::floor((b.max[k] - origin[size_t(k)]) / edge)) + 1);
  return g;
}

std::array<int64_t, 3> TileGrid::cellOf(const double* p) const {
  std::array<int64_t, 3> c;
  for (int k = 0; k < 3; ++k)
    c[size_t(k)] = std::clamp<int64_t>(int64_t(std::floor((p[k] - origin[size_t(k)]) / edge)), 0, dims[size_t(k)] - 1);
  return c;
}

void TileGrid::haloTiles(const double* p, double r, std::vector<size_t>& out) const {
  out.clear();
  const auto own = cellOf(p);
  // Slack for the rounding of floor() at tile borders: extra halo points are harmless, the
  // kernels filter neighbours by their exact distance.
  const double rr = r * (1 + 1e-9) + edge * 1e-9;
  std::array<int64_t, 3> lo, hi;
  for (int k = 0; k < 3; ++k) {
    lo[size_t(k)] = std::clamp<int64_t>(int64_t(std::floor((p[k] - rr - origin[size_t(k)]) / edge)), 0, dims[size_t(k)] - 1);
    hi[size_t(k)] = std::clamp<int64_t>(int64_t(std::floor((p[k] + rr - origin[size_t(k)]) / edge)), 0, dims[size_t(k)] - 1);
  }
  for (int64_t z = lo[2]; z <= hi[2]; ++z)
    for (int64_t y = lo[1]; y <= hi[1]; ++y)
      for (int64_t x = lo[0]; x <= hi[0]; ++x) {
        const std::array<int64_t, 3> c{x, y, z};
        if (c == own) continue;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
          const double b0 = origin[size_t(k)] + double(c[size_t(k)]) * edge, b1 = b0 + edge;
          const double d = p[k] < b0 ? b0 - p[k] : p[k] > b1 ? p[k] - b1 : 0.0;
          d2 += d * d;
        }
        if (d2 <= rr * rr) out.push_back(indexOf(c));
      }
}

}  // namespace mscale::engine
