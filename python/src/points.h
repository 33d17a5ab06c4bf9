// What the bindings build from Python arguments: point sets and engine options.
#pragma once
#include <pybind11/pybind11.h>

#include <array>
#include <optional>
#include <string>

#include "mscale/core/point_set.h"
#include "mscale/engine/engine.h"
#include "run.h"

namespace mscale::python {

namespace py = pybind11;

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
