// mscale.read and mscale.normals.
#include <pybind11/stl.h>

#include <tbb/parallel_for.h>

#include <cmath>

#include "arrays.h"
#include "bindings.h"
#include "mscale/core/error.h"
#include "mscale/fit/normals.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/synth/shapes.h"
#include "points.h"
#include "run.h"

namespace mscale::python {

namespace {

/// The Cloud fields as a dict (the package builds its Cloud from it): every array owned.
py::dict readCloud(const std::string& path) {
  io::ScanHeader header;
  uint64_t nanDropped = 0;
  PointSet p;
  {
    py::gil_scoped_release release;
    p = io::readScan(path, &header, &nanDropped);
  }
  const auto n = py::ssize_t(p.size());
  py::dict d;
  d["points"] = owned(std::move(p.positions), {n, 3});
  d["normals"] = p.hasNormals() ? py::object(owned(std::move(p.normals), {n, 3})) : py::none();
  if (p.faces.empty()) {
    d["faces"] = py::none();
  } else {
    std::vector<int64_t> f(3 * p.faces.size());
    for (size_t i = 0; i < p.faces.size(); ++i)
      for (size_t k = 0; k < 3; ++k) f[3 * i + k] = int64_t(p.faces[i][k]);
    d["faces"] = owned(std::move(f), {py::ssize_t(p.faces.size()), 3});
  }
  py::dict attributes;
  py::dict types;
  for (auto& a : p.attributes) {
    attributes[py::str(a.name)] = owned(std::move(a.values), {n});
    types[py::str(a.name)] = numpyTypeName(a.type);
  }
  d["attributes"] = attributes;
  d["attribute_types"] = types;
  d["viewpoint"] = header.viewpoint ? py::object(py::make_tuple((*header.viewpoint)[0], (*header.viewpoint)[1],
                                                                (*header.viewpoint)[2]))
                                    : py::none();
  d["format"] = header.format + (header.variant.empty() ? "" : " " + header.variant);
  d["nan_dropped"] = nanDropped;
  d["path"] = path;
  return d;
}

py::tuple normals(const py::object& points, long long kGiven, const py::object& radius, const py::object& maxRadius,
                  const py::object& viewpoint, double orientCell, long long threadsGiven, const std::string& memory,
                  const py::object& progress) {
  const auto k = nonNegative<unsigned>(kGiven, "k");
  const auto threads = nonNegative<unsigned>(threadsGiven, "threads");
  PointSet p = pointSet(points, py::none(), "points");
  fit::NormalParams np;
  np.k = k;
  // None is the default (k-NN; 10 x the spacing); a value given must be a length.
  if (!radius.is_none()) {
    np.radius = radius.cast<double>();
    if (!(np.radius > 0)) throw py::value_error("radius must be > 0");
  }
  if (!maxRadius.is_none()) {
    np.maxRadius = maxRadius.cast<double>();
    if (!(np.maxRadius > 0)) throw py::value_error("max_radius must be > 0 (None: 10 x the spacing)");
  }
  np.viewpoint = viewpointOf(viewpoint);
  np.cellSpacings = orientCell;
  np.recompute = true;
  np.validate();  // the CLI's checks and messages
  ScratchFolder scratch;
  engine::EngineOptions e = engineOptions(threads, memory, scratch);
  fit::NormalResult r;
  runReleased(threads, progress, UsesHdf5::No,
              [&](const RunContext& context) { r = fit::normalsOfPoints(context, p, np, e); });
  const auto n = py::ssize_t(p.size());
  return py::make_tuple(owned(std::move(r.normals), {n, 3}), owned(std::move(r.status), {n}));
}

ScalarType scalarTypeOf(const py::dtype& d) {
  const char k = d.kind();
  const auto size = d.itemsize();
  if (k == 'f') return size == 4 ? ScalarType::Float32 : ScalarType::Float64;
  if (k == 'b') return ScalarType::UInt8;
  const bool s = k == 'i';
  if (k != 'i' && k != 'u') throw py::value_error("attributes: " + std::string(py::str(py::handle(d))) + " is not a numeric type");
  switch (size) {
    case 1: return s ? ScalarType::Int8 : ScalarType::UInt8;
    case 2: return s ? ScalarType::Int16 : ScalarType::UInt16;
    case 4: return s ? ScalarType::Int32 : ScalarType::UInt32;
    default: return s ? ScalarType::Int64 : ScalarType::UInt64;
  }
}

void writeCloud(const std::string& path, const py::object& points, const py::object& normals, const py::object& faces,
                const py::dict& attributes) {
  PointSet p = pointSet(points, normals, "points");
  if (!faces.is_none()) p.faces = triangles(faces, p.size());
  for (const auto& [name, values] : attributes) {
    const py::array a = py::array::ensure(values);
    if (!a) throw py::value_error("attributes: " + std::string(py::str(name)) + " is not an array");
    p.attributes.push_back({name.cast<std::string>(), scalarTypeOf(a.dtype()), column<double>(a, p.size(), "attributes")});
  }
  py::gil_scoped_release release;
  io::writeScanAtomically(path, p);
}

py::tuple synthesize(const std::string& shape, long long nGiven, double noise, const py::object& seedGiven,
                     const std::string& sampling, const std::vector<double>& offset, double radius, double minorRadius,
                     double size, const std::vector<double>& wavelengths, const std::vector<double>& amplitudes,
                     long long dimplesGiven,
                     double dimpleRadius, double dimpleDepth, double bumpAmplitude, double bumpFrequency) {
  const auto n = nonNegative<uint64_t>(nGiven, "n");
  const auto seed = unsigned64(seedGiven, "seed");
  const auto dimples = nonNegative<uint32_t>(dimplesGiven, "dimples");
  synth::ShapeParams p;
  p.shape = shape;
  if (n == 0 || n > (uint64_t(1) << 32)) throw py::value_error("n must be between 1 and 2^32");
  p.points = n, p.noise = noise, p.seed = seed;
  p.sampling = synth::ShapeParams::parseSampling(sampling);
  if (offset.size() != 3) throw py::value_error("offset must be (x, y, z)");
  p.offset = {offset[0], offset[1], offset[2]};
  p.radius = radius, p.minorRadius = minorRadius, p.size = size;
  p.wavelengths = wavelengths, p.amplitudes = amplitudes;
  p.dimples = dimples, p.dimpleRadius = dimpleRadius, p.dimpleDepth = dimpleDepth;
  p.bumpAmplitude = bumpAmplitude, p.bumpFrequency = bumpFrequency;
  p.validate();  // the CLI's checks and messages
  std::vector<double> xyz(3 * n);
  std::vector<float> nrm(3 * n);
  {
    py::gil_scoped_release release;
    // Sample i is a pure function of (p, i): the file `mscale synth` writes, in memory.
    tbb::parallel_for(uint64_t(0), n, [&](uint64_t i) {
      const synth::Sample s = synth::sampleAt(p, i);
      std::copy_n(s.p, 3, &xyz[3 * i]);
      std::copy_n(s.n, 3, &nrm[3 * i]);
    });
  }
  const auto rows = py::ssize_t(n);
  return py::make_tuple(owned(std::move(xyz), {rows, 3}), owned(std::move(nrm), {rows, 3}));
}

}  // namespace

void bindScans(py::module_& m) {
  m.def("synth", &synthesize, py::arg("shape"), py::arg("n") = 100000, py::arg("noise") = 0.0, py::arg("seed") = 1,
        py::arg("sampling") = "uniform", py::arg("offset") = std::vector<double>{0, 0, 0}, py::arg("radius") = 1.0,
        py::arg("minor_radius") = 0.3, py::arg("size") = 1.0, py::arg("wavelengths") = std::vector<double>{0.05, 0.25},
        py::arg("amplitudes") = std::vector<double>{0.004, 0.02}, py::arg("dimples") = 300,
        py::arg("dimple_radius") = 0.08, py::arg("dimple_depth") = 0.01, py::arg("bump_amplitude") = 0.05,
        py::arg("bump_frequency") = 6.0,
        R"(Samples of a synthetic shape with exact normals, as `mscale synth` writes them: shape is
plane-waves, sphere, torus, golfball or bumpy-sphere; noise: Gaussian, along the normal (input
units). Returns (points (n, 3) float64, normals (n, 3) float32).)");
  m.def("write", &writeCloud, py::arg("path"), py::arg("points"), py::arg("normals") = py::none(),
        py::arg("faces") = py::none(), py::arg("attributes") = py::dict(),
        R"(Writes a scan by extension: .ply (binary, scalar fields for CloudCompare and MeshLab), .pcd,
.las or .xyz. points (N, 3); normals (N, 3) or None; faces (F, 3) or None (PLY); attributes:
name -> (N,) array, each stored in its numpy type. Written under a temporary name and renamed
when complete.)");
  m.def("_read", &readCloud, py::arg("path"));
  m.def("normals", &normals, py::arg("points"), py::arg("k") = 16, py::arg("radius") = py::none(),
        py::arg("max_radius") = py::none(), py::arg("viewpoint") = py::none(), py::arg("orient_cell") = 4.0,
        py::arg("threads") = 0, py::arg("memory") = "1G", py::arg("progress") = py::none(),
        R"(Unit normals by PCA of the k nearest neighbours (Hoppe et al. 1992), as `mscale normals`.

points: (N, 3) float32 or float64, any memory order (copied once to float64).
k: neighbours per point. radius: use all neighbours within this length instead (input units).
max_radius: k-NN neighbours farther than this are not used (input units; None: 10 x spacing).
viewpoint: orient toward (x, y, z); None: consistent orientation by MST over cells of
orient_cell x the spacing (0: unoriented). threads: 0 for all cores.
Returns (normals (N, 3) float32, status (N,) uint8: 0 stable, 1 unstable, 2 undefined).)");
}

}  // namespace mscale::python
