#include "engine_options.h"

#include <unistd.h>

#include <cstdio>

#include "mscale/core/error.h"
#include "mscale/core/units.h"

namespace mscale::cli {

engine::EngineOptions engineOptions(const Options& o, const std::string& output) {
  engine::EngineOptions e;
  if (o.has("threads")) {
    const long long t = o.getInt("threads");
    if (t < 0 || t > 1024) throw UsageError("--threads must be between 0 and 1024");
    e.threads = unsigned(t);
  }
  e.memoryBytes = parseByteSize(o.get("memory"), "--memory");
  if (e.memoryBytes < (64ull << 20)) throw UsageError("--memory must be at least 64M");
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0 && e.memoryBytes > uint64_t(pages) * uint64_t(pageSize)) {
    const double gib = double(uint64_t(pages) * uint64_t(pageSize)) / double(1ull << 30);
    char text[64];
    std::snprintf(text, sizeof text, "%.1fG", gib);
    throw UsageError("--memory " + o.get("memory") + " is more than this machine's physical memory (" + text +
                     "); give at most that");
  }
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
