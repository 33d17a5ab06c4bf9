// Progress: a terminal progress line for long runs, and the interrupt flag they poll.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace mscale {

/// Shows "label: done/total unit (pct%), rate" on stderr when stderr is a terminal and the run
/// is not quiet; otherwise prints nothing. Thread-safe; redraws at most 5 times per second.
class Progress {
 public:
  Progress(std::string label, uint64_t total, std::string unit, bool quiet);
  ~Progress();
  void add(uint64_t n);
  void finish();

 private:
  void draw(bool final);
  std::string label_, unit_;
  uint64_t total_;
  std::atomic<uint64_t> done_{0};
  bool enabled_;
  bool observed_ = false;  // a ProgressObserver was set when this Progress began
  bool finished_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// A library caller's view of progress (the Python callback): called with each Progress's
/// label, done and total (0: unknown) at most 5 times per second and once when it finishes,
/// from whichever thread advanced it, whatever the terminal. Null (the default) to stop.
/// Process-wide, like the interrupt flag: one embedding caller at a time.
using ProgressObserver = std::function<void(const std::string& label, uint64_t done, uint64_t total)>;
void setProgressObserver(ProgressObserver observer);

/// Long operations call `checkInterrupt()` between units of work; it throws `Interrupted`
/// after `requestInterrupt()` (the CLI calls it from its SIGINT/SIGTERM handler).
/// `signal` (0: none, e.g. a test) sets the exit code of the Interrupted that follows.
void requestInterrupt(int signal = 0);
void checkInterrupt();
bool interruptRequested();
/// Withdraws a request, once its Interrupted was handled (a library caller's next run).
void clearInterrupt();

}  // namespace mscale
