#include "run.h"

#include <csignal>

#include <chrono>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include "mscale/core/error.h"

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

namespace {

/// The interrupter of the call running on the interpreter's main thread, the one thread that
/// installs the SIGINT handler below (a handler takes no argument, hence this one pointer).
std::atomic<Interrupter*> g_sigintTarget{nullptr};
static_assert(std::atomic<Interrupter*>::is_always_lock_free, "read in a signal handler");

/// SIGINT during a call from the interpreter's main thread: requests on the call's interrupter
/// (lock-free atomics only: async-signal-safe). Python's own handler would only set a flag that
/// the interpreter reads when it runs bytecode, which it does not while the library computes.
extern "C" void interruptLibrary(int signal) {
  if (Interrupter* target = g_sigintTarget.load()) target->request(signal);
}

/// Installs interruptLibrary for SIGINT for its lifetime, aimed at `target`, when constructed on
/// the main thread (where Python delivers Ctrl-C); restores the previous handler after.
class SigintToInterrupt {
 public:
  SigintToInterrupt(bool mainThread, Interrupter& target) : active_(mainThread) {
    if (!active_) return;
    g_sigintTarget.store(&target);
    struct sigaction sa{};
    sa.sa_handler = interruptLibrary;
    sa.sa_flags = SA_RESTART;  // as the CLI's handler: a read in progress completes, then the check stops the run
    sigemptyset(&sa.sa_mask);
    active_ = ::sigaction(SIGINT, &sa, &previous_) == 0;
    if (!active_) g_sigintTarget.store(nullptr);
  }
  ~SigintToInterrupt() {
    if (!active_) return;
    ::sigaction(SIGINT, &previous_, nullptr);
    g_sigintTarget.store(nullptr);
  }

 private:
  bool active_;
  struct sigaction previous_{};
};

std::mutex g_hdf5Mutex;                  // see CallLock
thread_local bool t_inCallback = false;  // this thread runs a progress callback of a call

void refuseFromCallback() {
  if (t_inCallback)
    throw py::value_error("an mscale function was called from a progress callback of another mscale call; "
                          "call it after that call returns");
}

}  // namespace

CallLock::CallLock() {
  refuseFromCallback();
  py::gil_scoped_release release;  // another thread's call may need the GIL to finish
  lock_ = std::unique_lock<std::mutex>(g_hdf5Mutex);
}

void runReleased(unsigned threads, const py::object& progress, UsesHdf5 hdf5,
                 const std::function<void(const RunContext&)>& work) {
  refuseFromCallback();
  std::optional<CallLock> one;
  if (hdf5 == UsesHdf5::Yes) one.emplace();
  const auto threading = py::module_::import("threading");
  const bool mainThread = threading.attr("current_thread")().is(threading.attr("main_thread")());
  const bool report = !progress.is_none();
  auto state = std::make_shared<ProgressState>();
  Interrupter interrupter;
  RunContext context(threads, interrupter);
  if (report)
    context.setProgressSink([state](const ProgressUpdate& u) {
      std::lock_guard<std::mutex> lock(state->mutex);
      state->label = u.label, state->done = u.done, state->total = u.total, state->changed = true;
    });
  // The callback runs on a thread of its own, with the GIL, while this one computes without it.
  std::atomic<bool> ended{false};
  std::exception_ptr callbackFailure;
  auto deliver = [&] {
    std::string label;
    uint64_t done, total;
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      if (!state->changed) return;
      state->changed = false;
      label = state->label, done = state->done, total = state->total;
    }
    py::gil_scoped_acquire gil;
    t_inCallback = true;
    try {
      progress(label, done, total);
      t_inCallback = false;
    } catch (...) {
      t_inCallback = false;  // an exception in the callback stops the run and is raised in its place
      if (!callbackFailure) callbackFailure = std::current_exception();
      interrupter.request();
    }
  };
  std::thread reporter;
  if (report)
    reporter = std::thread([&] {
      while (!ended) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        deliver();
      }
    });
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    // On the calling thread, as the CLI computes on its main thread: the same allocator arena,
    // the same speed (a worker thread measured 10% slower on a 1M-point analysis).
    SigintToInterrupt sigint(mainThread, interrupter);
    try {
      context.run([&] { work(context); });
    } catch (...) {
      failure = std::current_exception();
    }
    ended = true;
    if (reporter.joinable()) reporter.join();
  }
  if (report && !failure && !callbackFailure) deliver();  // the final counts
  const bool interrupted = interrupter.requested();
  if (callbackFailure) std::rethrow_exception(callbackFailure);
  if (failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const Interrupted&) {
      if (!interrupted) throw;
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
  }
  if (interrupted) {  // Ctrl-C after the run's last check: raised, as Python would have, not lost
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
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
