#include "points.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include "arrays.h"
#include "mscale/io/memory_reader.h"
#include "mscale/io/scan_reader.h"

namespace mscale::python {

PointSet pointSet(const py::handle& points, const py::handle& normals, const char* what) {
  PointSet p;
  p.positions = rows3<double>(points, what);
  if (!normals.is_none()) {
    p.normals = rows3<float>(normals, "normals");
    if (p.normals.size() != p.positions.size())
      throw py::value_error("normals: " + std::to_string(p.normals.size() / 3) + " rows for " +
                            std::to_string(p.size()) + " points");
  }
  if (p.size() == 0) throw py::value_error(std::string(what) + ": no points");
  io::validatePointSet(p, what);
  return p;
}

std::vector<Triangle> triangles(const py::handle& faces, size_t n) {
  // forcecast would truncate 2.7 to vertex 2: indices come as integers, as the PLY reader wants.
  if (const auto given = py::array::ensure(faces);
      given && given.size() > 0 && given.dtype().kind() != 'i' && given.dtype().kind() != 'u')
    throw py::value_error("faces: expected integer vertex indices, got dtype " + std::string(py::str(given.dtype())));
  auto f = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(faces);
  if (!f || f.ndim() != 2 || f.shape(1) != 3) throw py::value_error("faces: expected shape (F, 3) of vertex indices");
  std::vector<Triangle> t(size_t(f.shape(0)));
  const int64_t* v = f.data();
  for (size_t i = 0; i < t.size(); ++i)
    for (size_t k = 0; k < 3; ++k) {
      const int64_t x = v[3 * i + k];
      if (x < 0 || uint64_t(x) >= n)
        throw py::value_error("faces: face " + std::to_string(i) + ": vertex index " + std::to_string(x) +
                              " out of range (" + std::to_string(n) + " vertices)");
      t[i][k] = uint32_t(x);
    }
  return t;
}

std::optional<std::array<double, 3>> viewpointOf(const py::handle& viewpoint) {
  if (viewpoint.is_none()) return std::nullopt;
  std::vector<double> v;
  try {
    v = viewpoint.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
  }
  if (v.size() != 3 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    throw py::value_error("viewpoint must be three finite numbers (x, y, z)");
  return std::array<double, 3>{v[0], v[1], v[2]};
}

engine::EngineOptions engineOptions(unsigned threads, const std::string& memory, const ScratchFolder& scratch) {
  engine::EngineOptions e;
  if (threads > 1024) throw py::value_error("threads must be between 0 and 1024");
  e.memoryBytes = engine::parseMemoryBudget(memory, "memory");
  e.workDir = scratch.workDir();
  return e;
}


}  // namespace mscale::python
