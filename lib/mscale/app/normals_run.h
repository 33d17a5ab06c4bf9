// `mscale normals IN -o OUT`: the streamed normals run (fit::NormalStage through the engine),
// oriented, and written as an HDF5 store or a PLY.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/engine/engine.h"
#include "mscale/fit/normals.h"

namespace mscale::app {

/// Counts per status, for reports.
struct NormalReport {
  uint64_t points = 0, stable = 0, unstable = 0, undefined = 0, kept = 0;
  size_t orientationCells = 0, orientationComponents = 0;
  std::string orientation;  // "viewpoint", "mst", "none" or "input"
  engine::RunStats engine;
  double spacing = 0, support = 0;
  bool spacingFromBounds = false;  // engine::ScanSummary::spacingFromBounds
  double orientSeconds = 0, writeSeconds = 0;
};

/// The plan of a distributed normals run of `input` over `ranks` ranks, from a scan alone.
engine::PlanFigures planNormals(const RunContext& context, const std::string& input, const fit::NormalParams& params,
                               const engine::EngineOptions& eopt, int ranks);

/// `mscale normals IN -o OUT`: streams IN through the engine and writes OUT (.h5 store or
/// .ply with nx ny nz and normal_status) under a temporary name, renamed when complete (its tiles
/// in engine.workDir, OUT.work when empty). Runs
/// in `context` (arena, interrupter, progress sink, logger), a parameter rather than an option:
/// it changes no bit of the output (core/run_context.h).
/// `comments` go into a PLY output's header after the run's own (analyze's normals pass
/// records there which file it was made from).
NormalReport runNormals(const RunContext& context, const std::string& input, const std::string& output,
                        const fit::NormalParams& params, const engine::EngineOptions& engine,
                        const std::string& commandLine, const std::vector<std::string>& comments = {});

}  // namespace mscale::app
