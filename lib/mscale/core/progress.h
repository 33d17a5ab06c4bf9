// Progress: the meter a long run advances; it reports to its run context's progress sink.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include "mscale/core/run_context.h"

namespace mscale {

/// Counts "done of total unit" and hands the count to `context`'s progress sink at most 5
/// times per second and once when it finishes; nothing when the context has no sink (the
/// library never draws by itself: the CLI's sink draws the terminal line). Thread-safe.
class Progress {
 public:
  Progress(const RunContext& context, std::string label, uint64_t total, std::string unit);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void add(uint64_t n);
  void finish();

 private:
  void report(bool final);
  const RunContext& context_;
  std::string label_, unit_;
  uint64_t total_;
  std::atomic<uint64_t> done_{0};
  const bool enabled_;
  bool finished_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace mscale
