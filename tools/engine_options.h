// The engine flags shared by streamed subcommands, turned into EngineOptions.
#pragma once
#include <string>

#include "mscale/engine/engine.h"
#include "command_line.h"

namespace mscale::cli {

/// --memory --tile-points --resume (and checks --threads); the work folder is OUTPUT.work.
engine::EngineOptions engineOptions(const CommandLine& o, const std::string& output);

/// --plan-only RANKS (0 when absent); refused under mpirun, since it runs nothing.
int planOnlyRanks(const CommandLine& o);

/// --threads, for the run context (0 or absent: all cores).
unsigned threadsFlag(const CommandLine& o);

}  // namespace mscale::cli
