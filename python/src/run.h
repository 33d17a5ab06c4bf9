// Running a library call from Python: off the interpreter's thread with the GIL released, in a
// task arena of the caller's thread count, with Ctrl-C and a progress callback served from the
// interpreter's thread.
#pragma once
#include <pybind11/pybind11.h>

#include <string>

namespace mscale::python {

namespace py = pybind11;

/// Polls every 50 ms. Ctrl-C (the Python SIGINT handler raising KeyboardInterrupt) asks the
/// library to stop at its next checkInterrupt; the work thread is joined and the
/// KeyboardInterrupt raised, so no thread outlives the call. `progress` (None or a callable
/// taking (label: str, done: int, total: int)) is called from the interpreter's thread.
void runReleased(unsigned threads, const py::object& progress, const std::function<void()>& work);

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
