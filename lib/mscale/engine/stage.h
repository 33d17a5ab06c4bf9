// TileStage: what a neighbourhood algorithm hands to the streaming engine (DESIGN §3).
#pragma once
#include <cassert>
#include <cstddef>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "mscale/core/point_set.h"
#include "mscale/io/scan_reader.h"
#include "mscale/spatial/kd_tree.h"

namespace mscale::engine {

/// What a stage needs of the engine. Pointwise stages stream; neighbourhood stages get every
/// point within `supportRadius` of the points they compute; whole-object stages cannot be
/// streamed and are refused.
struct StageNeeds {
  enum class Kind { Pointwise, Neighbourhood, WholeObject };
  Kind kind = Kind::Neighbourhood;
  double supportRadius = 0;
};

/// Facts of the input the engine learned in its scan pass, handed to stages before tiling.
struct ScanSummary {
  std::string input;
  io::ScanHeader header;
  uint64_t points = 0;
  uint64_t nanDropped = 0;
  uint64_t normalsNone = 0;  // input normals that are (0, 0, 0) as read: none (io::ScanReader::normalsNone)
  uint64_t faces = 0;  // triangles after the points (meshes); validated, kept by the Job
  Bounds3 bounds;
  double spacing = 0;  // spatial::SpacingSampler estimate
  /// Too few points for the estimate (spatial::spacingOfPoints needs 7): the spacing is the
  /// bounds' diagonal over sqrt(points). Points that all coincide are refused (InputError).
  bool spacingFromBounds = false;
};

/// What a stage's prepareTile builds for one tile (e.g. extra indices), shared by all ranges
/// of the tile. Each stage derives its own.
struct TileContext {
  virtual ~TileContext() = default;
};

/// The points of one tile: the owned points [0, owned) first, then the halo. `tree` indexes
/// all of them. Ids are input indices.
struct TileView {
  const PointSet& points;
  size_t owned;
  const spatial::KdTree& tree;
  const TileContext* context = nullptr;  // what the stage's prepareTile built for this tile
  /// The context as the stage's type; std::logic_error when prepareTile built none or another.
  template <class Context>
  const Context& contextAs() const {
    const auto* c = dynamic_cast<const Context*>(context);
    if (!c) throw std::logic_error("a tile stage read a context its prepareTile did not build");
    return *c;
  }
};

/// The records computeRange fills: those of owned points [begin, end) of one tile, each the
/// stage's recordBytes() long.
class TileRecords {
 public:
  TileRecords(unsigned char* first, size_t begin, size_t end, size_t recordBytes)
      : first_(first), begin_(begin), end_(end), bytes_(recordBytes) {}
  size_t begin() const { return begin_; }
  size_t end() const { return end_; }
  /// The record of owned point i, begin() <= i < end().
  unsigned char* operator[](size_t i) const {
    assert(i >= begin_ && i < end_);
    return first_ + (i - begin_) * bytes_;
  }
  /// For a stage whose record is one type: its bytes, padding included, so the type must zero
  /// its padding for files to compare bitwise.
  template <class Record>
  void store(size_t i, const Record& r) const {
    static_assert(std::is_trivially_copyable_v<Record>, "a record is stored as its bytes");
    assert(sizeof r == bytes_);
    std::memcpy((*this)[i], &r, sizeof r);
  }

 private:
  unsigned char* first_;
  size_t begin_, end_, bytes_;
};

/// A neighbourhood stage computes one fixed-size record per owned point. It must be a pure
/// function of the point and of the neighbours within its support, taken in (distance, id)
/// order: that is what makes output bits independent of tiles and threads.
class TileStage {
 public:
  virtual ~TileStage() = default;
  virtual std::string name() const = 0;
  /// Called once after the scan; the stage may size its support from the spacing.
  virtual void configure(const ScanSummary& summary) { (void)summary; }
  virtual StageNeeds needs() const = 0;
  virtual size_t recordBytes() const = 0;
  /// The parameters that change results, for the resume journal's consistency check.
  virtual std::string signature() const = 0;
  /// Per-tile data shared by all ranges of the tile, built once before computeRange runs on
  /// the tile; handed back through TileView::context.
  virtual std::shared_ptr<const TileContext> prepareTile(const TileView& tile) const {
    (void)tile;
    return nullptr;
  }
  /// The records of owned points [out.begin(), out.end()). Called concurrently on disjoint
  /// ranges.
  virtual void computeRange(const TileView& tile, const TileRecords& out) const = 0;
};

}  // namespace mscale::engine
