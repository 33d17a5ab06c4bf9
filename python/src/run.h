// Running a library call from Python: with the GIL released, under a run context of its own
// (a task arena of the caller's thread count, an interrupter Ctrl-C requests, a progress sink
// feeding the Python callback).
#pragma once
#include <pybind11/pybind11.h>

#include <functional>
#include <mutex>
#include <string>

#include "mscale/core/run_context.h"

namespace mscale::python {

namespace py = pybind11;

/// Whether a call reads or writes HDF5 (stores), which Debian's libhdf5 allows from one thread
/// at a time: such calls hold the CallLock.
enum class UsesHdf5 : bool { No, Yes };

/// Runs `work` on the calling thread without the GIL, under a run context of its own: an arena
/// of `threads` (0: all cores), an interrupter that Ctrl-C during the call (from the main
/// thread) requests, KeyboardInterrupt raised when the run has stopped, and the progress sink
/// below. `progress` (None or a callable taking (label: str, done: int, total: int)) is called
/// every 50 ms at most, on a thread of its own holding the GIL; an exception it raises stops
/// the run and is raised in the run's place. A call from inside a progress callback is refused
/// (ValueError): it would hold up the reports of the call that runs the callback, and wait
/// forever for the CallLock when both touch HDF5.
void runReleased(unsigned threads, const py::object& progress, UsesHdf5 hdf5,
                 const std::function<void(const RunContext&)>& work);

/// Held for the length of a call that reads or writes HDF5: Debian's libhdf5 is not
/// thread-safe (nor is the error-printing state mscale saves and restores around its HDF5
/// calls), so such calls from several Python threads run one after another. Everything else a
/// call used to share (the interrupt flag, the progress observer, the TBB thread limit) is now
/// the call's own run context, and calls on arrays alone run concurrently. A call from inside a
/// progress callback is refused (ValueError), as runReleased says.
class CallLock {
 public:
  CallLock();

 private:
  std::unique_lock<std::mutex> lock_;
};

/// A scratch folder under $TMPDIR for the engine's tiles, removed with the object.
class ScratchFolder {
 public:
  ScratchFolder();
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  std::string workDir() const { return path_ + "/work"; }

 private:
  std::string path_;
};

}  // namespace mscale::python
