#include "cli_context.h"

#include <unistd.h>

#include <cstdio>

namespace mscale::cli {

namespace {

// At namespace scope, constant-initialised: a function-local static's first-use guard is not
// async-signal-safe, and the signal handler may be the first to reach it.
Interrupter g_programInterrupter;

/// "label: done/total unit (pct%), seconds", redrawn in place; a newline after the last.
void drawProgressLine(const ProgressUpdate& u) {
  const double pct = u.total ? 100.0 * double(u.done) / double(u.total) : 0.0;
  std::fprintf(stderr, "\r%s: %llu/%llu %s (%.0f%%), %.1f s%s", u.label.c_str(), (unsigned long long)u.done,
               (unsigned long long)u.total, u.unit.c_str(), pct, u.seconds, u.final ? "\n" : "   ");
  std::fflush(stderr);
}

void logLine(const std::string& message) { std::fprintf(stderr, "%s\n", message.c_str()); }

}  // namespace

Interrupter& programInterrupter() { return g_programInterrupter; }

CliContext::CliContext(unsigned threads, bool quiet) : RunContext(threads, programInterrupter()) {
  if (quiet) return;
  if (isatty(STDERR_FILENO)) setProgressSink(drawProgressLine);
  setLogger(logLine);
}

}  // namespace mscale::cli
