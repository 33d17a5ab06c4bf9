// The engine flags shared by streamed subcommands, turned into EngineOptions.
#pragma once
#include <string>

#include "mscale/engine/engine.h"
#include "command_line.h"

namespace mscale::cli {

/// --threads --memory --tile-points --quiet --resume; the work folder is OUTPUT.work.
engine::EngineOptions engineOptions(const CommandLine& o, const std::string& output);

}  // namespace mscale::cli
