// Normal estimation (Hoppe et al. 1992): PCA over k nearest or radius neighbours, oriented
// toward a viewpoint or by MST propagation; in core and streamed through the engine.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/engine/engine.h"
#include "mscale/engine/stage.h"
#include "mscale/fit/normal_params.h"
#include "mscale/fit/pca_normal.h"

namespace mscale::fit {

/// One output record per point (16 bytes; padding zeroed so that files compare bitwise).
struct NormalRecord {
  float normal[3];
  uint8_t status;
  uint8_t pad[3];
};
static_assert(sizeof(NormalRecord) == 16, "NormalRecord is a 16-byte record");

/// The engine stage: unoriented (or viewpoint-oriented) PCA normals per point.
class NormalStage final : public engine::TileStage {
 public:
  explicit NormalStage(NormalParams p) : p_(std::move(p)) {}
  std::string name() const override { return "normals"; }
  void configure(const engine::ScanSummary& s) override;
  engine::StageNeeds needs() const override;
  size_t recordBytes() const override { return sizeof(NormalRecord); }
  std::string signature() const override;
  void computeRange(const engine::TileView& tile, const engine::TileRecords& out) const override;
  double support() const { return support_; }
  const NormalParams& params() const { return p_; }

 private:
  NormalParams p_;
  double support_ = 0;
};

/// Whether normals are oriented by MST propagation (Hoppe 1992): no viewpoint, a positive cell.
bool wantsMst(const NormalParams& params);

/// In-core normals of a whole PointSet (tests, small inputs, library users): the same kernel
/// and orientation as the streamed run, hence the same bits. Runs in `context`'s arena and
/// polls its interrupter (the context is a parameter, not an option: core/run_context.h).
struct NormalResult {
  std::vector<float> normals;
  std::vector<uint8_t> status;
};
NormalResult estimateNormals(const RunContext& context, const PointSet& points, const NormalParams& params,
                             double spacing, const Bounds3& bounds);

/// Normals of points in memory (a library caller's), the engine's scan giving the spacing and
/// bounds: the bits `runNormals` writes for the same points (params.recompute is implied;
/// `engine.workDir` is the scan's scratch, removed when done).
NormalResult normalsOfPoints(const RunContext& context, const PointSet& points, const NormalParams& params,
                             const engine::EngineOptions& engine, const std::string& name = "the arrays");

}  // namespace mscale::fit
