// Running a library call from Python: with the GIL released, in a task arena of the caller's
// thread count, Ctrl-C turned into the library's interrupt, and a progress callback.
#pragma once
#include <pybind11/pybind11.h>

#include <functional>
#include <mutex>
#include <string>

namespace mscale::python {

namespace py = pybind11;

/// Runs `work` on the calling thread without the GIL. Ctrl-C during the call (from the main
/// thread) asks the library to stop at its next checkInterrupt, and KeyboardInterrupt is raised
/// when it has. `progress` (None or a callable taking (label: str, done: int, total: int)) is
/// called every 50 ms at most, on a thread of its own holding the GIL; an exception it raises
/// stops the run and is raised in the run's place.
void runReleased(unsigned threads, const py::object& progress, const std::function<void()>& work);

/// Held for the length of a library call: mscale's interrupt flag, progress observer, TBB
/// thread limit and HDF5 (Debian's libhdf5 is not thread-safe) are process-wide, so calls from
/// several Python threads run one after another. A call from inside a progress callback is
/// refused (ValueError): it would wait for the call that runs the callback.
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
