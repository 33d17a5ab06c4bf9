// The extension module mscale._mscale; the package mscale (python/mscale/__init__.py) wraps it.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "mscale/core/error.h"

namespace py = pybind11;

PYBIND11_MODULE(_mscale, m) {
  m.doc() = "mscale: multi-scale analysis of point clouds and meshes (the C++ library's bindings)";
  m.attr("__version__") = MSCALE_VERSION;
  // The CLI's exit code 2 (bad usage, bad input) is ValueError with the CLI's message; a
  // failure while running (disk, numerics) is OSError or RuntimeError; a stop is KeyboardInterrupt.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mscale::Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const mscale::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const mscale::Error& e) {
      PyErr_SetString(e.exitCode() == 2 ? PyExc_ValueError : PyExc_RuntimeError, e.what());
    }
  });
  mscale::python::bindScans(m);
  mscale::python::bindAnalysis(m);
  mscale::python::bindMeshes(m);
  mscale::python::bindSalient(m);
}
