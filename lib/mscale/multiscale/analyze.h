// `mscale analyze`: GLS profiles, pertinence and the multi-scale decomposition of a point
// cloud, streamed through the engine (seed 002 §3, §4.1, §4.2; DESIGN §4, §7).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "mscale/engine/engine.h"
#include "mscale/engine/stage.h"
#include "mscale/fit/gls.h"
#include "mscale/fit/normals.h"
#include "mscale/multiscale/analysis_arrays.h"
#include "mscale/multiscale/analyze_params.h"
#include "mscale/multiscale/pertinence.h"
#include "mscale/multiscale/projection.h"

namespace mscale::multiscale {

/// Per point and scale status bits in /gls/status: bits 0-1 the GLS fit status (0 stable,
/// 1 unstable, 2 undefined); 4 projection did not converge within the iteration cap; 8 the
/// projection left the support the engine provides (level kept equal to the finer one);
/// 16 no fit possible during the projection (same).
class AnalyzeStage final : public engine::TileStage {
 public:
  explicit AnalyzeStage(AnalyzeParams p) : p_(std::move(p)) {}
  std::string name() const override { return "analyze"; }
  /// The scan's normals come from analyze's own normals pass, not from the input: configure's
  /// refusal of normals that are all (0, 0, 0) then says the pass found none.
  void setNormalsEstimated(bool estimated) { normalsEstimated_ = estimated; }
  /// InputError for normals that are all (0, 0, 0); UsageError for scale bounds that cross.
  void configure(const engine::ScanSummary& s) override;
  engine::StageNeeds needs() const override;
  size_t recordBytes() const override { return 24 + kPerScaleBytes * t_.size(); }
  std::string signature() const override;
  std::shared_ptr<const engine::TileContext> prepareTile(const engine::TileView& tile) const override;
  void computeRange(const engine::TileView& tile, const engine::TileRecords& out) const override;

  const std::vector<double>& scales() const { return t_; }

  /// Record layout: base position (3 double), then per scale l: tau, kappa, eta (3), nu,
  /// beta, displacement D^l (3) as float, and the status byte.
  static constexpr size_t kPerScaleBytes = 10 * 4 + 1;
  static constexpr double kGatherMargin = 1.3;
  /// Rings of the neighbour sort per scale ring (fit::ScaleSweep): only where a projection's
  /// fit stops reading changes with it, never a result.
  static constexpr int kRingSubdivisions = 4;

 private:
  AnalyzeParams p_;
  std::vector<double> t_;
  std::vector<int> level_;
  std::unique_ptr<const fit::ScaleSweep> sweep_;  // of t_, with its ring table: built once
  std::vector<double> gather_;  // per subsample layer: radius of the per-point neighbour sets, 0 = unused
  double support_ = 0;
  bool normalsEstimated_ = false;
};

struct AnalyzeReport {
  uint64_t points = 0;
  double spacing = 0;
  bool spacingFromBounds = false;  // engine::ScanSummary::spacingFromBounds
  std::vector<double> scales;
  uint64_t statusCounts[5] = {0, 0, 0, 0, 0};  // stable, unstable, undefined, not converged, left support/no fit
  uint64_t nonFinite = 0;
  bool normalsEstimated = false;
  engine::RunStats engine;
  double writeSeconds = 0;  // the store, after pass 3 (rank 0's, in a distributed run)
};

/// Rows [row, row + pts.size()) of `into`: the points as the engine hands them back, and
/// /points/normal_status from their attribute when the run estimated the normals.
void copyPointRows(const PointSet& pts, size_t row, bool normalStatus, AnalysisArrays& into);

/// The effective [analyze] table, the values used (scales resolved), for the store's `config`.
std::string analyzeConfigText(const AnalyzeParams& params, const std::vector<double>& t, double spacing);

/// Decodes n records of the stage (the layout above) into rows [row, row + n) of `into`
/// (sized for them: AnalysisArrays::resize), counting statuses into `rep`.
void decodeAnalyzeRecords(const unsigned char* records, size_t n, size_t L, size_t row, AnalysisArrays& into,
                          AnalyzeReport& rep);

/// `app::runAnalyze` over points in memory (a library caller's arrays, named `name` in messages),
/// returning the arrays the CLI writes: the same engine run, hence the same bits for the same
/// points. Points without normals get them first as the CLI's normals pass gives them
/// (fit::normalsOfPoints). `engine.workDir` is the scratch folder of the tiles (required;
/// removed when done); --resume is refused. The attributes and faces of `points` are kept.
/// Runs in `context` (arena, interrupter, progress sink, logger), a parameter rather than an
/// option: it changes no bit of the result (core/run_context.h).
AnalysisArrays analyzePoints(const RunContext& context, const PointSet& points, const AnalyzeParams& params,
                             const engine::EngineOptions& engine, const std::string& name = "the arrays",
                             AnalyzeReport* report = nullptr);

}  // namespace mscale::multiscale
