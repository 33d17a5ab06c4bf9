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

/// In-core normals of a whole PointSet (tests, small inputs, library users): the same kernel
/// and orientation as the streamed run, hence the same bits.
struct NormalResult {
  std::vector<float> normals;
  std::vector<uint8_t> status;
};
NormalResult estimateNormals(const PointSet& points, const NormalParams& params, double spacing,
                             const Bounds3& bounds);

/// Normals of points in memory (a library caller's), the engine's scan giving the spacing and
/// bounds: the bits `runNormals` writes for the same points (params.recompute is implied;
/// `engine.workDir` is the scan's scratch, removed when done).
NormalResult normalsOfPoints(const PointSet& points, const NormalParams& params, const engine::EngineOptions& engine,
                             const std::string& name = "the arrays");

/// Counts per status, for reports.
struct NormalReport {
  uint64_t points = 0, stable = 0, unstable = 0, undefined = 0, kept = 0;
  size_t orientationCells = 0, orientationComponents = 0;
  std::string orientation;  // "viewpoint", "mst", "none" or "input"
  engine::RunStats engine;
  double spacing = 0, support = 0;
  double orientSeconds = 0, writeSeconds = 0;
};

/// `mscale normals IN -o OUT`: streams IN through the engine and writes OUT (.h5 store or
/// .ply with nx ny nz and normal_status) under a temporary name, renamed when complete.
NormalReport runNormals(const std::string& input, const std::string& output, const NormalParams& params,
                        const engine::EngineOptions& engine, const std::string& commandLine);

}  // namespace mscale::fit
