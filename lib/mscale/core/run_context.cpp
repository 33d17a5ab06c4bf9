#include "mscale/core/run_context.h"

#include <thread>

#include "mscale/core/error.h"

namespace mscale {

void Interrupter::check() const {
  if (requested_.load(std::memory_order_acquire)) throw Interrupted(signal_.load(std::memory_order_relaxed));
}

namespace {
unsigned resolveThreads(unsigned requested) {
  if (requested) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? hw : 1;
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
