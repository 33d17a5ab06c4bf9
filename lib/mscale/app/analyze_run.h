// `mscale analyze IN -o OUT.h5` (seed 002 §3-§4.2): a normals pass first when IN has none,
// then the GLS multi-scale stage through the engine, written as an analysis store.
#pragma once
#include <string>

#include "mscale/engine/engine.h"
#include "mscale/multiscale/analyze.h"

namespace mscale::app {

/// The plan of a distributed analyze of `input` over `ranks` ranks, from a scan alone (the
/// work is not run): load balance and halo overhead (`--plan-only`).
engine::PlanFigures planAnalyze(const RunContext& context, const std::string& input,
                                const multiscale::AnalyzeParams& params, const engine::EngineOptions& eopt, int ranks);

/// Streams IN through the engine (resumable: engine.resume) and writes OUT (DESIGN §4) under a
/// temporary name, renamed when complete. Its tiles go to engine.workDir, OUT.work when empty. An input without normals gets them first from
/// runNormals into OUT.normals.ply, kept for --resume and removed when OUT is whole. Runs in
/// `context` (arena, interrupter, progress sink, logger), a parameter rather than an option: it
/// changes no bit of the output (core/run_context.h).
multiscale::AnalyzeReport runAnalyze(const RunContext& context, const std::string& input, const std::string& output,
                                     const multiscale::AnalyzeParams& params, const engine::EngineOptions& engine,
                                     const std::string& commandLine);

}  // namespace mscale::app
