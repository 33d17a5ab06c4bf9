#include "mscale/core/progress.h"

#include <unistd.h>

#include <cstdio>

#include "mscale/core/error.h"

namespace mscale {

namespace {
std::atomic<bool> g_interrupt{false};
std::atomic<int> g_signal{0};  // lock-free: set from a signal handler
std::mutex g_observerMutex;
ProgressObserver g_observer;
}

void setProgressObserver(ProgressObserver observer) {
  std::lock_guard<std::mutex> lock(g_observerMutex);
  g_observer = std::move(observer);
}

void clearInterrupt() {
  g_interrupt.store(false);
  g_signal.store(0);
}

void requestInterrupt(int signal) {
  g_signal.store(signal);
  g_interrupt.store(true);
}
bool interruptRequested() { return g_interrupt.load(std::memory_order_relaxed); }
void checkInterrupt() {
  if (interruptRequested()) throw Interrupted(g_signal.load());
}

Progress::Progress(std::string label, uint64_t total, std::string unit, bool quiet)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total),
      enabled_(!quiet && isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()), last_(start_) {
  std::lock_guard<std::mutex> lock(g_observerMutex);
  observed_ = bool(g_observer);
}

Progress::~Progress() { finish(); }

void Progress::add(uint64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  if (!enabled_ && !observed_) return;
  auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  draw(false);
}

void Progress::finish() {
  if ((!enabled_ && !observed_) || finished_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  finished_ = true;
  draw(true);
}

void Progress::draw(bool final) {
  if (observed_) {
    std::lock_guard<std::mutex> lock(g_observerMutex);
    if (g_observer) g_observer(label_, done_.load(), total_);
  }
  if (!enabled_) return;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const uint64_t d = done_.load();
  const double pct = total_ ? 100.0 * double(d) / double(total_) : 0.0;
  std::fprintf(stderr, "\r%s: %llu/%llu %s (%.0f%%), %.1f s%s", label_.c_str(), (unsigned long long)d,
               (unsigned long long)total_, unit_.c_str(), pct, secs, final ? "\n" : "   ");
  std::fflush(stderr);
}

}  // namespace mscale
