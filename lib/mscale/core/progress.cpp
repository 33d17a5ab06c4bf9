#include "mscale/core/progress.h"

namespace mscale {

Progress::Progress(const RunContext& context, std::string label, uint64_t total, std::string unit)
    : context_(context), label_(std::move(label)), unit_(std::move(unit)), total_(total),
      enabled_(context.reportsProgress()), start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() { finish(); }

void Progress::add(uint64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_ || now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  report(false);
}

void Progress::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  report(true);
}

void Progress::report(bool final) {
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  context_.reportProgress({label_, unit_, done_.load(), total_, secs, final});
}

}  // namespace mscale
