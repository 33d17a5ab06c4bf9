// The solid bounded by a triangle mesh (closed, or open and oriented) or by an oriented point
// cloud, sampled as columns: on a lattice of rows parallel to x (spacing h in y and z), each
// row holds the exact intervals of x where the row is inside the solid, from its crossings
// with the surface (scanline voxelisation).
//
// Why columns instead of voxels: the ball integrals of integral invariants (REFERENCE §c) then
// need one closed-form integral per row and interval instead of one term per voxel, the solid
// is exact along x, and memory grows with the surface (crossings), not with the volume.
// The quadrature is the midpoint rule in (y, z) with cells of area h^2.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mscale/core/huge_pages.h"

namespace mscale::volume {

/// A row of the lattice had an odd number of crossings: the mesh does not bound a solid there.
struct NotWatertight : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// How the crossings of a row become inside intervals.
enum class Fill {
  /// Closed mesh: inside between the 1st and 2nd crossing, the 3rd and 4th, ... (any orientation).
  Parity,
  /// Oriented open mesh: the solid lies on the side the face normals point away from; a row
  /// enters it where it crosses a face whose normal has n_x < 0 and leaves where n_x > 0, and
  /// is inside before its first crossing when that one leaves; a row without a crossing is in
  /// the state its nearest crossed row has far from the sheet. Rows with two entries (or exits)
  /// in a row (a second sheet, a fold) are undefined: TileRow::undefined says so.
  Oriented,
};

class SolidColumns {
 public:
  /// positions: 3V coordinates (already in the frame the caller works in: centred, scaled);
  /// triangles: the faces of a closed manifold mesh (Fill::Parity, any orientation) or of an
  /// oriented one (Fill::Oriented). Rows cover the mesh's bounding box grown by `margin` in y
  /// and z. Crossings exactly on a shared edge or
  /// vertex are claimed by exactly one triangle (top-left rule on edges in a canonical order),
  /// so a closed mesh gives an even count on every row. Throws NotWatertight naming the row.
  ///
  /// `only` (optional): the vertices whose balls of radius `margin` will be evaluated; rows
  /// farther from all of them (by tiles of kTile x kTile rows) get no crossings, which saves
  /// their memory and time. ballMoments is then valid only for balls around those vertices.
  SolidColumns(const std::vector<double>& positions, const std::vector<std::array<uint32_t, 3>>& triangles, double h,
               double margin, const std::vector<uint32_t>* only = nullptr, Fill fill = Fill::Parity);
  /// An oriented point cloud (normals pointing out of the solid): each point a disk of radius
  /// `surfel` in its tangent plane, crossings of one sheet merged, then Fill::Oriented.
  SolidColumns(const std::vector<double>& positions, const std::vector<float>& normals, double surfel, double h,
               double margin, const std::vector<uint32_t>* only = nullptr);
  static constexpr size_t kTile = 8;
  /// The most rows a lattice may have (its per-tile index costs 8 bytes per 64 rows).
  static constexpr double kMaxRows = 4e8;
  /// The rows (ny, nz) of a lattice of spacing h over a box of extents (y, z) grown by margin.
  static std::array<size_t, 2> latticeSize(double extentY, double extentZ, double h, double margin) {
    return {size_t(std::ceil((extentY + 2 * margin + 2 * h) / h)) + 1, size_t(std::ceil((extentZ + 2 * margin + 2 * h) / h)) + 1};
  }

  double spacing() const { return h_; }
  /// Row (j, k) runs along x at y = y0 + (j + 1/2) h, z = z0 + (k + 1/2) h.
  double y0() const { return y0_; }
  double z0() const { return z0_; }
  size_t ny() const { return ny_; }
  size_t nz() const { return nz_; }
  /// Eight rows of one j that share a tile, (j, 8 kt + i) for i < 8: their first inside
  /// intervals [lo[i], hi[i]] (lo == hi: the row is outside), bit i of `more` when the row has
  /// further intervals (moreIntervals), bit i of `undefined` when the solid is undefined on it
  /// (Fill::Oriented). The eight are contiguous so that the ball integrals read them as vectors.
  struct TileRow {
    const double* lo;
    const double* hi;
    uint8_t more, undefined;
  };
  /// false (and all rows outside) when no ball reaches the tile of rows (j, 8 kt .. 8 kt + 7).
  bool tileRow(size_t j, size_t kt, TileRow& out) const {
    const int64_t t = tileOf_[(j / kTile) * tz_ + kt];
    if (t < 0) return false;
    const uint64_t id = uint64_t(t) * kTile * kTile + (j % kTile) * kTile;
    const unsigned shift = unsigned(j % kTile) * kTile;
    out = {lo_.data() + id, hi_.data() + id, uint8_t(more_[size_t(t)] >> shift), uint8_t(undefined_[size_t(t)] >> shift)};
    return true;
  }
  /// Row (j, k)'s inside intervals after the first, as [x_0, x_1, x_2, x_3, ...]: inside on
  /// [x_0, x_1], ...; empty unless its `more` bit is set.
  std::pair<const double*, const double*> moreIntervals(size_t j, size_t k) const;
  size_t crossingCount() const { return crossingCount_; }

 private:
  struct Crossing {
    double x;
    bool enters;   // the surface's normal has n_x < 0
    float centre;  // point clouds: squared distance from the disk's centre (the merge keeps the nearest)
    bool operator<(const Crossing& o) const {
      return x != o.x ? x < o.x : (enters != o.enters ? enters < o.enters : centre < o.centre);
    }
  };
  void setUp(const std::vector<double>& positions, double h, double margin, const std::vector<uint32_t>* only);
  // Two ways to build. Fill::Parity: gatherPairs() writes the crossings straight into (lo, hi)
  // in one pass over the faces. Fill::Oriented needs each row's crossings with their
  // directions: gather() buckets them by row (crossings_, start_), assemble() turns them into
  // intervals and store() into the per-row layout.
  template <class Scan>
  void gatherPairs(size_t sources, Scan scan);
  template <class Scan>
  void gather(size_t sources, Scan scan);
  void assemble(double mergeWithin);
  void store(const std::vector<double>& x, const std::vector<uint8_t>& undefinedRows);
  void indexMore();
  std::string rowName(uint64_t id) const;
  // Not a vector: every slot is written by gather(), and value-initialising 15M of them was 5%
  // of the time.
  std::unique_ptr<Crossing[]> crossings_;
  double h_ = 0, y0_ = 0, z0_ = 0;
  size_t ny_ = 0, nz_ = 0, tz_ = 0;
  // Rows are stored by tile (only the tiles some ball reaches): row (j, k) of tile t has the
  // id t * kTile^2 + (j % kTile) kTile + k % kTile; memory follows the surface, not the box.
  std::vector<int64_t> tileOf_;              // per tile of the lattice: its index, or -1
  std::vector<std::array<uint32_t, 2>> tiles_;  // per stored tile: (j, k) / kTile
  std::vector<uint64_t> start_;  // gather() to store(): CSR of the crossings over row ids
  size_t crossingCount_ = 0;
  // The solid, per row id: the first inside interval, and per stored tile the rows (bit
  // (j % kTile) kTile + k % kTile) that have more intervals or are undefined. Most rows of a
  // closed mesh cross it twice: one interval, read without indirection. Huge pages: the first
  // touch of these arrays was a sixth of a radius's time on igea (page faults on a VM).
  HugeVector<double> lo_, hi_;
  std::vector<uint64_t> more_, undefined_;
  std::vector<uint64_t> moreRow_, moreStart_;  // the rows with more intervals (ascending ids), CSR
  std::vector<uint32_t> moreTileStart_;        // per stored tile: its first entry in moreRow_
  std::vector<double> moreX_;
};

}  // namespace mscale::volume
