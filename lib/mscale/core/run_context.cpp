#include "mscale/core/run_context.h"

#include <tbb/info.h>

#include "mscale/core/error.h"

namespace mscale {

void Interrupter::check() const {
  if (requested_.load(std::memory_order_acquire)) throw Interrupted(signal_.load(std::memory_order_relaxed));
}

namespace {
/// 0: the cores this process may run on (its affinity mask, as TBB counts them), not every
/// core of the machine: under mpirun's binding of each rank to a core, an arena of the
/// machine's width asked TBB for workers it had none of ("number of workers is currently
/// limited to 0"), and two ranks would share their cores.
unsigned resolveThreads(unsigned requested) {
  if (requested) return requested;
  const int cores = tbb::info::default_concurrency();
  return cores > 0 ? unsigned(cores) : 1;
}
}  // namespace

RunContext::RunContext(unsigned threads) : RunContext(threads, own_) {}

RunContext::RunContext(unsigned threads, Interrupter& interrupter)
    : threads_(resolveThreads(threads)), arena_(int(threads_)), interrupter_(&interrupter) {
  // Now rather than lazily in the first execute(): two threads starting runs under one
  // context must not race to initialise it.
  arena_.initialize();
}

RunContext& RunContext::setProgressSink(ProgressSink sink) {
  sink_ = std::move(sink);
  return *this;
}

RunContext& RunContext::setLogger(Logger logger) {
  logger_ = std::move(logger);
  return *this;
}

void RunContext::reportProgress(const ProgressUpdate& update) const {
  if (!sink_) return;
  std::lock_guard<std::mutex> lock(reportMutex_);
  sink_(update);
}

void RunContext::log(const std::string& message) const {
  if (!logger_) return;
  std::lock_guard<std::mutex> lock(reportMutex_);
  logger_(message);
}

}  // namespace mscale
