// RunContext: what one run of the library is given by its caller (issue 15 §3): its threads
// (a task arena), its interrupter, its progress sink and its logger. Nothing of it is global.
#pragma once
#include <tbb/task_arena.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <utility>

namespace mscale {

/// A stop request for the runs that poll it. request() is async-signal-safe (lock-free atomic
/// stores), so that a signal handler may call it; check() throws Interrupted, whose exit code
/// is 128 + the signal (1 without one), between units of work.
class Interrupter {
 public:
  Interrupter() = default;
  Interrupter(const Interrupter&) = delete;
  Interrupter& operator=(const Interrupter&) = delete;
  /// `signal` (0: none, e.g. a progress callback that failed) sets the exit code of the
  /// Interrupted that follows.
  void request(int signal = 0) noexcept {
    signal_.store(signal, std::memory_order_relaxed);
    requested_.store(true, std::memory_order_release);
  }
  /// A relaxed load: cheap enough to call once per ball or per range of points.
  bool requested() const noexcept { return requested_.load(std::memory_order_relaxed); }
  int signal() const noexcept { return signal_.load(std::memory_order_relaxed); }
  void check() const;
  /// Withdraws a request once its Interrupted was handled, for the caller's next run.
  void clear() noexcept {
    requested_.store(false);
    signal_.store(0);
  }

 private:
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
                "request() is called from signal handlers");
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
};

/// One report of a progress meter (core/progress.h): "label: done/total unit".
struct ProgressUpdate {
  const std::string& label;
  const std::string& unit;  // "points", "radii", "steps"
  uint64_t done = 0;
  uint64_t total = 0;       // 0: not known in advance
  double seconds = 0;       // since the meter began
  bool final = false;       // the meter's last report
};
/// Called at most 5 times per second per meter and once when the meter finishes, from
/// whichever thread of the run advanced it; calls through one context never overlap (they
/// hold the context's lock: a sink must not call back into its context). It runs on the run's
/// threads, so a slow sink slows the run: hand the update over and return.
using ProgressSink = std::function<void(const ProgressUpdate&)>;
/// One line of news for a person (no newline), e.g. "resuming: 3 tiles already finished".
/// Calls through one context never overlap, nor overlap its progress reports.
using Logger = std::function<void(const std::string& message)>;

/// The run-level entry points (engine::Job, normalsOfPoints, analyzePoints, runIgss,
/// runSalient, integralInvariantCurvature, ...) take a context as an explicit first parameter,
/// not as a member of their options: options say what is computed and are compared, stored
/// and journaled (signatures, configs), while the context says how this one run executes and
/// changes no bit of its result. A required parameter also keeps an inner call from silently
/// dropping its caller's arena or interrupter. The context must outlive the runs given it;
/// several runs may share one context, from several threads (the arena is shared then).
///
/// Defaults: all cores, an interrupter of its own (request it through interrupter()), no
/// progress reports, a silent logger: an embedding program sees nothing it did not ask for.
class RunContext {
 public:
  /// `threads`: the arena's concurrency, 0 = all cores.
  explicit RunContext(unsigned threads = 0);
  /// With an interrupter of the caller's (a program's signal handler requests on it); it must
  /// outlive the context.
  RunContext(unsigned threads, Interrupter& interrupter);
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  /// Set before the runs start: the setters are not synchronised with them.
  RunContext& setProgressSink(ProgressSink sink);
  RunContext& setLogger(Logger logger);

  /// The arena's concurrency (>= 1).
  unsigned threads() const { return threads_; }
  /// Runs `f` inside the arena: every TBB loop it starts is bounded by threads(). Nested calls
  /// (an entry point calling another with the same context) run directly. `f` returns void or
  /// a value, not a reference (task_arena::execute stores the result).
  template <class F>
  decltype(auto) run(F&& f) const {
    return arena_.execute(std::forward<F>(f));
  }

  Interrupter& interrupter() const { return *interrupter_; }
  /// Throws Interrupted when the interrupter was requested.
  void checkInterrupt() const { interrupter_->check(); }
  bool interruptRequested() const { return interrupter_->requested(); }

  bool reportsProgress() const { return bool(sink_); }
  void reportProgress(const ProgressUpdate& update) const;
  void log(const std::string& message) const;

 private:
  unsigned threads_;
  mutable tbb::task_arena arena_;  // execute() is not const; it changes no observable state
  Interrupter own_;
  Interrupter* interrupter_;
  ProgressSink sink_;
  Logger logger_;
  mutable std::mutex reportMutex_;  // one report or log line at a time, whichever thread
};

}  // namespace mscale
