// The streaming engine (DESIGN §3): scan, tile with halos, compute tiles in parallel with a
// bounded number in flight, collect results by point id; resumable through a journal.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "mscale/core/error.h"
#include "mscale/core/run_context.h"
#include "mscale/io/chunk_share.h"
#include "mscale/engine/rank_plan.h"
#include "mscale/engine/ranks.h"
#include "mscale/engine/stage.h"

namespace mscale::engine {

/// What the engine computes with; how it runs (threads, interrupts, progress, messages) is the
/// run context's, given to the Job.
struct EngineOptions {
  uint64_t memoryBytes = 1ull << 30;    // --memory
  uint64_t tilePoints = 0;              // owned points per tile; 0: derived from memoryBytes
  bool resume = false;
  std::string workDir;                  // scratch folder, usually "<output>.work"
  /// The processes of a distributed run (null: this process alone). The work folder must then
  /// be on a filesystem every rank shares; rank 0 scans, plans and writes the output.
  std::shared_ptr<const Ranks> ranks;
};

/// Bytes a tile costs per point while in flight (points, ids, kd-tree, spill buffers), to
/// which the stage's record size is added: the figure `--memory` is divided by.
constexpr uint64_t kBytesPerTilePoint = 160;

/// Tiles alive at once in pass 3: one per thread computing, up to kMaxTilesComputing, and one
/// more loading or writing. Threads beyond that share tiles (each tile's points are split into
/// ranges over all threads): on a 32-core node more tiles in flight would only shrink each tile
/// and grow the share of halo points it loads.
constexpr unsigned kMaxTilesComputing = 4;
uint64_t tilesInFlight(unsigned threads);

/// Owned points per tile for a memory budget (unless --tile-points is given): about half of the
/// budget for the tiles in flight, the rest for the spill buffers and the writer.
uint64_t tilePointsFor(uint64_t memoryBytes, unsigned threads, size_t recordBytes);

/// Statistics of a run, for reports and tests.
struct RunStats {
  uint64_t tiles = 0, tilesResumed = 0, haloPoints = 0, maxTilePoints = 0;
  double tileEdge = 0;
  double scanSeconds = 0, tileSeconds = 0, computeSeconds = 0;  // wall time of the passes
};

/// One run of one stage over one input. Usage: scan(), run(stage), then forEachChunk() to
/// stream points and their records in input order to the one serial writer, then finish().
/// Every pass runs in `context`'s arena (its thread count also sets the tiles in flight),
/// polls its interrupter, reports to its progress sink and logs to its logger ("resuming: N
/// tiles already finished"); the context must outlive the job.
class Job {
 public:
  Job(const RunContext& context, std::string input, EngineOptions options);
  /// A job over points in memory (borrowed: they must outlive the job), named `name` in
  /// messages. The run is the file run's, bit for bit; only --resume is refused, since arrays
  /// have no identity a journal could check.
  Job(const RunContext& context, const PointSet& points, std::string name, EngineOptions options);
  Job(const RunContext& context, const PointSet&& points, std::string name, EngineOptions options) = delete;  // would dangle
  ~Job();
  /// Pass 1: streams the input once: count, bounds, spacing sample, occupancy; copies the
  /// positions (and normals) into the work folder in input order.
  const ScanSummary& scan();
  /// Passes 2 and 3: bins points into tiles with halos of the stage's support and computes
  /// every tile not already in the journal. Refuses whole-object stages.
  void run(const TileStage& stage);
  /// Streams points (positions, normals if the input had them, the input's attributes, ids) in
  /// input order, with the stage's records for those points (null when run() was not called):
  /// the rows [rows.first, rows.second), clipped to the points.
  void forEachChunk(size_t chunkPoints,
                    const std::function<void(const PointSet& points, const unsigned char* records)>& fn,
                    std::pair<uint64_t, uint64_t> rows = {0, UINT64_MAX}) const;
  /// The input's triangles (empty for a point cloud), read and validated by scan(): mesh
  /// outputs write them back.
  const std::vector<Triangle>& faces() const;
  /// Removes the work folder (call after the output has been committed).
  void finish();
  /// False on the ranks other than 0 of a distributed run: they compute tiles and compress
  /// their share of an HDF5 output (writeShard), and rank 0 writes the output.
  bool writesOutput() const;
  /// How the ranks share the compression of the HDF5 output, for io::StoreWriter: each rank
  /// the chunks of an equal run of rows, into a shard in the work folder. One rank: no share.
  io::ChunkShare chunkShare();
  /// A rank other than 0, after run(): `write` (a StoreWriter over chunkShare(), fed the rows
  /// of its rowsToWrite() through forEachChunk, committed) inside the agreement that rank 0's
  /// writer waits in before it reads the shards.
  void writeShard(const std::function<void()>& write);
  /// The plan of `stage` over `ranks` ranks, from the scan alone, without running anything
  /// (`--plan-only`).
  PlanFigures planOnly(const TileStage& stage, int ranks);
  /// True when this job's work folder holds computed tiles and stays if the run fails now:
  /// a failure after this point can say that --resume continues.
  bool keepsTiles() const;
  const std::string& workDir() const;
  const RunStats& stats() const { return stats_; }
  const ScanSummary& summary() const { return summary_; }
  const RunContext& context() const;

 private:
  void scanInArena();
  /// Pass 1 of a distributed run over a binary input: every rank reads its own slice of the
  /// records (at an offset), then writes its points at their rows of the one work copy. False,
  /// before any point is read, when a rank cannot read a slice (rank 0 then scans alone).
  bool scanSlices(const Ranks& ranks);
  void runInArena(const TileStage& stage);
  void runDistributed(const TileStage& stage, const Ranks& ranks);
  void forEachChunkInArena(size_t chunkPoints,
                           const std::function<void(const PointSet& points, const unsigned char* records)>& fn,
                           std::pair<uint64_t, uint64_t> rows) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ScanSummary summary_;
  RunStats stats_;
};

/// The plan of `stage` over `ranks` ranks for `input` without running anything (`--plan-only`):
/// a job of this process alone scans the input into its own scratch folder (beside
/// options.workDir, never a real run's copy), configures the stage on the scan and plans.
PlanFigures planRun(const RunContext& context, const std::string& input, EngineOptions options, TileStage& stage,
                    int ranks);

/// Rethrows `e` (a write of the output that failed), saying, when the job keeps its tiles,
/// that they are kept and --resume continues the run.
[[noreturn]] void rethrowKeepingTiles(const Job& job, const IoError& e);

/// A memory budget such as "1G" or "512M" (core/units.h): UsageError naming `what` below 64M
/// or above this machine's physical memory.
uint64_t parseMemoryBudget(const std::string& text, const std::string& what);

}  // namespace mscale::engine
