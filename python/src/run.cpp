#include "run.h"

#include <tbb/task_arena.h>

#include <chrono>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <atomic>
#include <mutex>
#include <thread>

#include "mscale/core/error.h"
#include "mscale/core/progress.h"
#include "mscale/engine/engine.h"

namespace mscale::python {

namespace {

/// The latest progress of the running call, written by library threads, read by the poller.
struct ProgressState {
  std::mutex mutex;
  std::string label;
  uint64_t done = 0, total = 0;
  bool changed = false;
};

}  // namespace

void runReleased(unsigned threads, const py::object& progress, const std::function<void()>& work) {
  const bool report = !progress.is_none();
  auto state = std::make_shared<ProgressState>();
  if (report)
    setProgressObserver([state](const std::string& label, uint64_t done, uint64_t total) {
      std::lock_guard<std::mutex> lock(state->mutex);
      state->label = label, state->done = done, state->total = total, state->changed = true;
    });
  clearInterrupt();
  std::exception_ptr failure;
  std::atomic<bool> ended{false};
  std::thread worker([&] {
    try {
      // The arena bounds every parallel loop of the call; the engine applies the same count.
      tbb::task_arena arena(int(engine::threadCount(threads)));
      arena.execute(work);
    } catch (...) {
      failure = std::current_exception();
    }
    ended = true;
  });
  auto join = [&] {
    py::gil_scoped_release release;
    worker.join();
    setProgressObserver(nullptr);
    clearInterrupt();
  };
  auto reportProgress = [&] {
    std::string label;
    uint64_t done, total;
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      if (!state->changed) return;
      state->changed = false;
      label = state->label, done = state->done, total = state->total;
    }
    progress(label, done, total);
  };
  try {
    while (!ended) {
      {
        py::gil_scoped_release release;
        for (int i = 0; i < 10 && !ended; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      // The SIGINT handler of Python runs here, on its own thread, and raises KeyboardInterrupt.
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (report) reportProgress();
    }
    if (report) reportProgress();
  } catch (...) {
    requestInterrupt();  // the work stops at its next checkInterrupt (within a tile's range)
    join();
    throw;
  }
  join();
  if (failure) std::rethrow_exception(failure);
}

ScratchFolder::ScratchFolder() {
  const char* tmp = std::getenv("TMPDIR");
  std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/mscale-XXXXXX";
  if (!::mkdtemp(tmpl.data())) throw IoError(tmpl, "cannot create a scratch folder");
  path_ = tmpl;
}

ScratchFolder::~ScratchFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace mscale::python
