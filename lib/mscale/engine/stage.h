// TileStage: what a neighbourhood algorithm hands to the streaming engine (DESIGN §3).
#pragma once
#include <cstddef>
#include <memory>
#include <string>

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
  uint64_t faces = 0;  // triangles after the points (meshes); validated, kept by the Job
  Bounds3 bounds;
  double spacing = 0;  // spatial::SpacingSampler estimate
};

/// The points of one tile: the owned points [0, owned) first, then the halo. `tree` indexes
/// all of them. Ids are input indices.
struct TileView {
  const PointSet& points;
  size_t owned;
  const spatial::KdTree& tree;
  const void* context = nullptr;  // what the stage's prepareTile built for this tile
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
  /// Per-tile data shared by all ranges of the tile (e.g. extra indices), built once before
  /// computeRange runs on the tile; handed back through TileView::context.
  virtual std::shared_ptr<const void> prepareTile(const TileView& tile) const {
    (void)tile;
    return nullptr;
  }
  /// Records of owned points [begin, end) into out (out[0] is point `begin`'s record).
  /// Called concurrently on disjoint ranges.
  virtual void computeRange(const TileView& tile, size_t begin, size_t end, unsigned char* out) const = 0;
};

}  // namespace mscale::engine
