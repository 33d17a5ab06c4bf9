#include "engine_options.h"

#include "mpi_ranks.h"
#include "mscale/core/error.h"

namespace mscale::cli {

unsigned threadsFlag(const CommandLine& o) {
  if (!o.has("threads")) return 0;
  const long long t = o.getInt("threads");
  if (t < 0 || t > 1024) throw UsageError("--threads must be between 0 and 1024");
  return unsigned(t);
}

int planOnlyRanks(const CommandLine& o) {
  if (!o.has("plan-only")) return 0;
  const long long r = o.getInt("plan-only");
  if (r < 1 || r > 1000000) throw UsageError("--plan-only must be between 1 and 1000000 ranks");
  if (const auto ranks = programRanks(); ranks && ranks->size() > 1)
    throw UsageError("--plan-only plans without running: start it without mpirun");
  return int(r);
}

engine::EngineOptions engineOptions(const CommandLine& o, const std::string& output) {
  engine::EngineOptions e;
  threadsFlag(o);  // refused before the other flags, as it always was
  e.memoryBytes = engine::parseMemoryBudget(o.get("memory"), "--memory");
  if (o.has("tile-points")) {
    const long long t = o.getInt("tile-points");
    if (t < 16) throw UsageError("--tile-points must be at least 16");
    e.tilePoints = uint64_t(t);
  }
  e.resume = o.on("resume");
  e.workDir = output + ".work";
  e.ranks = programRanks();
  return e;
}

}  // namespace mscale::cli
