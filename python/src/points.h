// What the bindings build from Python arguments: point sets and engine options.
#pragma once
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "mscale/core/point_set.h"
#include "mscale/engine/engine.h"
#include "run.h"

namespace mscale::python {

namespace py = pybind11;

/// A count, size or seed from Python as the library's unsigned type T. The bindings take them as
/// long long: pybind11's conversion to an unsigned type raised TypeError for a negative int,
/// printing every argument (the arrays too), where the CLI exits 2 naming the option.
template <class T>
T nonNegative(long long v, const char* name) {
  if (v < 0 || static_cast<unsigned long long>(v) > std::numeric_limits<T>::max())
    throw pybind11::value_error(std::string(name) + " must be an integer between 0 and " +
                                std::to_string(std::numeric_limits<T>::max()) + " (got " + std::to_string(v) + ")");
  return T(v);
}

/// A seed or a count of up to 2^64 - 1 from any Python int (long long stops at 2^63): TypeError
/// for a non-integer, ValueError naming the parameter for a negative or larger one.
inline uint64_t unsigned64(const pybind11::handle& v, const char* name) {
  if (!PyLong_Check(v.ptr())) throw pybind11::type_error(std::string(name) + " must be an integer");
  const unsigned long long x = PyLong_AsUnsignedLongLong(v.ptr());
  if (x == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    throw pybind11::value_error(std::string(name) + " must be an integer between 0 and 2^64 - 1 (got " +
                                std::string(pybind11::str(v)) + ")");
  }
  return x;
}

/// A PointSet of `points` (N, 3) and `normals` (None or (N, 3)); ValueError for a bad shape,
/// a NaN or infinite coordinate (naming the row) or a non-finite normal.
PointSet pointSet(const py::handle& points, const py::handle& normals, const char* what);

/// Faces (F, 3) of integers, checked against n vertices (ValueError naming the face).
std::vector<Triangle> triangles(const py::handle& faces, size_t n);

/// None, or three finite numbers (x, y, z): a viewpoint normals are oriented toward.
std::optional<std::array<double, 3>> viewpointOf(const py::handle& v);

/// The engine options of a call: a memory budget ("1G") and the scratch; `threads` (0: all
/// cores; the run context's) is checked here, before any work.
engine::EngineOptions engineOptions(unsigned threads, const std::string& memory, const ScratchFolder& scratch);


}  // namespace mscale::python
