#include "engine_options.h"

#include "mscale/core/error.h"

namespace mscale::cli {

engine::EngineOptions engineOptions(const CommandLine& o, const std::string& output) {
  engine::EngineOptions e;
  if (o.has("threads")) {
    const long long t = o.getInt("threads");
    if (t < 0 || t > 1024) throw UsageError("--threads must be between 0 and 1024");
    e.threads = unsigned(t);
  }
  e.memoryBytes = engine::parseMemoryBudget(o.get("memory"), "--memory");
  if (o.has("tile-points")) {
    const long long t = o.getInt("tile-points");
    if (t < 16) throw UsageError("--tile-points must be at least 16");
    e.tilePoints = uint64_t(t);
  }
  e.quiet = o.on("quiet");
  e.resume = o.on("resume");
  e.workDir = output + ".work";
  return e;
}

}  // namespace mscale::cli
