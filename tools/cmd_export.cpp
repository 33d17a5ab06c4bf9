// mscale export OUT.h5 -o OUT.ply --field NAME[,NAME...] [--scale l]: HDF5 fields as PLY
// scalar properties that CloudCompare and MeshLab display.
#include <algorithm>
#include <cstdio>

#include "commands.h"
#include "mscale/core/error.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "options.h"

namespace mscale::cli {

namespace {
/// A short field name to its dataset: "normal_status" -> /points/normal_status, "tau" ->
/// /gls/tau, ...; a name starting with '/' is a dataset path.
std::string datasetOf(const io::StoreReader& r, const std::string& file, const std::string& field) {
  if (!field.empty() && field[0] == '/') return field;
  for (const char* group : {"/points/", "/gls/", "/pertinence/", "/multiscale/", "/curvature/", "/igss/"}) {
    const std::string d = group + field;
    if (r.has(d)) return d;
  }
  throw InputError(file, "no field '" + field + "' in the file (give a dataset path such as /points/normal_status)");
}

/// The keypoints of an `mscale igss` output as a point set with radius, response, t and
/// scale_index properties (CloudCompare can draw each as a sphere of its radius).
int exportKeypoints(const io::StoreReader& r, const std::string& file, const std::vector<double>& vertices,
                    const std::string& output) {
  if (!r.has("/igss/keypoints/vertex")) throw InputError(file, "no /igss/keypoints: not an `mscale igss` output");
  const auto vertex = r.readDouble("/igss/keypoints/vertex");
  PointSet out;
  io::ScanLayout layout;
  layout.points = vertex.size();
  layout.comments = {"mscale keypoints of " + file};
  for (double v : vertex) {
    const size_t i = size_t(v);
    if (3 * i + 2 >= vertices.size()) throw InputError(file, "keypoint vertex " + std::to_string(i) + " out of range");
    out.positions.insert(out.positions.end(), {vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]});
  }
  for (const char* name : {"radius", "response", "t", "scale_index", "vertex"}) {
    Attribute a;
    a.name = name;
    a.type = ScalarType::Float64;
    a.values = r.readDouble(std::string("/igss/keypoints/") + name);
    layout.attributes.emplace_back(a.name, a.type);
    out.attributes.push_back(std::move(a));
  }
  io::AtomicFile atomic(output);
  auto w = io::createPlyWriter(atomic.tempPath(), layout);
  w->write(out);
  w->close();
  atomic.commit();
  return 0;
}
}  // namespace

int cmdExport(int argc, char** argv) {
  Options o("export", "FILE.h5 -o OUT.ply --field NAME[,NAME...] [--scale l]",
            "Writes the points of an mscale HDF5 file as a binary PLY with the chosen per-point fields as\n"
            "float properties. Fields of shape N x L need --scale l (0 = coarsest); N x 3 fields become\n"
            "three properties NAME_x, NAME_y, NAME_z (normals become nx ny nz). --field level --scale l\n"
            "writes the points of decomposition level l (P^l, seed 002 Eq. 3) of an analyze output.\n"
            "Short names: normal, normal_status, tau, kappa, eta, variation, status, beta, displacement.\n"
            "Of an `mscale igss` output: --field saliency (on the mesh, with its faces), --field curvature\n"
            "--scale s (saved step s), --field keypoints (the keypoints as points with radius, response, t).");
  o.positional("FILE", "an mscale .h5 file")
      .value("output", "OUT", "output .ply (-o)")
      .value("field", "NAMES", "comma-separated fields (default: normal if present)")
      .value("scale", "L", "scale index for N x L fields");
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("mscale export: -o OUT.ply is required");
  const std::string file = o.get("FILE");
  io::StoreReader r(file);
  if (!r.hasAttribute("/", "complete") || r.intAttribute("/", "complete") != 1)
    throw InputError(file, "the file is not marked complete (an interrupted run?)");
  const bool isMesh = !r.has("/points/position") && r.has("/mesh/vertices");
  const auto pos = r.readDouble(isMesh ? "/mesh/vertices" : "/points/position");
  const uint64_t n = pos.size() / 3;
  std::vector<std::string> fields;
  {
    std::string list = o.has("field") ? o.get("field") : (r.has("/points/normal") ? "normal" : "");
    for (size_t a = 0; a < list.size();) {
      size_t b = list.find(',', a);
      if (b == std::string::npos) b = list.size();
      if (b > a) fields.push_back(list.substr(a, b - a));
      a = b + 1;
    }
  }
  PointSet out;
  out.positions = pos;
  io::ScanLayout layout;
  layout.points = n;
  layout.comments = {"mscale export of " + file};
  if (std::find(fields.begin(), fields.end(), "keypoints") != fields.end()) {
    if (fields.size() != 1) throw UsageError("mscale export: --field keypoints is written alone (a point set of its own)");
    return exportKeypoints(r, file, pos, o.get("output"));
  }
  if (isMesh) {  // the saliency or curvature on the surface, for MeshLab
    const auto f = r.readDouble("/mesh/faces");
    out.faces.resize(f.size() / 3);
    for (size_t i = 0; i < out.faces.size(); ++i)
      out.faces[i] = {uint32_t(f[3 * i]), uint32_t(f[3 * i + 1]), uint32_t(f[3 * i + 2])};
    layout.faces = out.faces.size();
  }
  for (const auto& f : fields) {
    if (f == "curvature" && r.has("/igss/curvature")) {  // S x V: one saved step
      const auto dims = r.dims("/igss/curvature");
      if (!o.has("scale")) throw UsageError("mscale export: /igss/curvature has " + std::to_string(dims[0]) + " saved steps; give --scale");
      const long long l = o.getInt("scale");
      if (l < 0 || uint64_t(l) >= dims[0]) throw UsageError("mscale export: --scale must be in [0, " + std::to_string(dims[0] - 1) + "]");
      Attribute a;
      a.name = "curvature_s" + std::to_string(l);
      a.type = ScalarType::Float32;
      a.values = r.readDouble("/igss/curvature", uint64_t(l), 1);
      layout.attributes.emplace_back(a.name, a.type);
      out.attributes.push_back(std::move(a));
      continue;
    }
    if (f == "level") {
      // P^l = P^0 + sum_{m < l} D^m (seed 002 Eq. 3): the points of level l replace x y z;
      // l = L is the input.
      if (!r.has("/multiscale/base")) throw InputError(file, "no /multiscale/base: not an analyze output");
      const auto dims = r.dims("/multiscale/displacement");
      const uint64_t L = dims.size() == 3 ? dims[1] : 0;
      if (!o.has("scale")) throw UsageError("mscale export: --field level needs --scale l (0 = coarsest, L = input)");
      const long long l = o.getInt("scale");
      if (l < 0 || uint64_t(l) > L) throw UsageError("mscale export: --scale must be in [0, " + std::to_string(L) + "]");
      const auto base = r.readDouble("/multiscale/base");
      const auto disp = r.readFloat("/multiscale/displacement");
      for (uint64_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
          double v = base[3 * i + uint64_t(k)];
          for (uint64_t m = 0; m < uint64_t(l); ++m) v += double(disp[(i * L + m) * 3 + uint64_t(k)]);
          out.positions[3 * i + uint64_t(k)] = v;
        }
      layout.comments.push_back("level " + std::to_string(l) + " of " + std::to_string(L));
      continue;
    }
    const std::string d = datasetOf(r, file, f);
    const auto dims = r.dims(d);
    if (dims.empty() || dims[0] != n) throw InputError(file, d + " is not a per-point dataset");
    const auto v = r.readDouble(d);
    const std::string base = d.substr(d.find_last_of('/') + 1);
    if (dims.size() == 2 && dims[1] == 3 && base == "normal") {
      out.normals.assign(v.begin(), v.end());
      layout.normals = true;
      continue;
    }
    uint64_t cols = 1, pick = 0, inner = 1;
    if (dims.size() >= 2) cols = dims[1];
    if (dims.size() == 3) inner = dims[2];
    const bool scaled = dims.size() == 3 || (dims.size() == 2 && dims[1] != 3);
    if (scaled) {
      if (!o.has("scale")) throw UsageError("mscale export: " + d + " has " + std::to_string(cols) + " scales; give --scale");
      const long long l = o.getInt("scale");
      if (l < 0 || uint64_t(l) >= cols) throw UsageError("mscale export: --scale must be in [0, " + std::to_string(cols - 1) + "]");
      pick = uint64_t(l);
    }
    const uint64_t comps = scaled ? inner : cols;
    const uint64_t stride = dims.size() == 1 ? 1 : (dims.size() == 2 ? cols : cols * inner);
    for (uint64_t c = 0; c < comps; ++c) {
      Attribute a;
      a.name = base + (comps == 3 ? std::string("_") + "xyz"[c] : comps > 1 ? "_" + std::to_string(c) : "");
      if (scaled) a.name += "_l" + std::to_string(pick);
      a.type = ScalarType::Float32;
      a.values.resize(n);
      for (uint64_t i = 0; i < n; ++i) a.values[i] = v[i * stride + (scaled ? pick * inner : 0) + c];
      layout.attributes.emplace_back(a.name, a.type);
      out.attributes.push_back(std::move(a));
    }
  }
  io::AtomicFile atomic(o.get("output"));
  auto w = io::createPlyWriter(atomic.tempPath(), layout);
  w->write(out);
  if (isMesh) w->writeFaces(out.faces);
  w->close();
  atomic.commit();
  return 0;
}

}  // namespace mscale::cli
