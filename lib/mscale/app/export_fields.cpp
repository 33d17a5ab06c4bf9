#include "mscale/app/export_fields.h"

#include <algorithm>
#include <cstdio>

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/store_layout.h"
#include "mscale/io/scale_label.h"
#include "mscale/io/scan_writer.h"
#include "mscale/io/store_attributes.h"

namespace mscale::app {

namespace {
/// A short field name to its dataset: "normal_status" -> /points/normal_status, "tau" ->
/// /gls/tau, ...; a name starting with '/' is a dataset path.
std::string datasetOf(const io::StoreReader& r, const std::string& file, const std::string& field) {
  if (!field.empty() && field[0] == '/') return field;
  for (const char* group : {"/points/", "/gls/", "/pertinence/", "/multiscale/", "/curvature/", "/igss/", "/points/attributes/"}) {
    const std::string d = group + field;
    if (r.has(d)) return d;
  }
  throw InputError(file, "no field '" + field + "' in the file (give a dataset path such as /points/normal_status)");
}

/// The keypoints of an `mscale igss` output as a point set with radius, response, t and
/// scale_index properties (CloudCompare can draw each as a sphere of its radius).
void exportKeypoints(const io::StoreReader& r, const std::string& file, const std::vector<double>& vertices,
                    const std::string& output, const std::string& command) {
  if (!r.has(io::layout::kKeypointVertex.path)) throw InputError(file, "no /igss/keypoints: not an `mscale igss` output");
  const auto vertex = r.readDouble(io::layout::kKeypointVertex.path);
  PointSet out;
  std::vector<std::string> comments = {"mscale keypoints of " + file, "command: " + command};
  if (r.hasAttribute("/", "input")) comments.push_back("input: " + r.stringAttribute("/", "input"));
  for (const char* name : {"radius", "response", "t", "scale_index", "vertex"}) {
    const std::string d = std::string("/igss/keypoints/") + name;
    if (r.hasAttribute(d, "description")) comments.push_back(std::string(name) + ": " + r.stringAttribute(d, "description"));
  }
  for (double v : vertex) {
    const size_t i = size_t(v);
    if (3 * i + 2 >= vertices.size()) throw InputError(file, "keypoint vertex " + std::to_string(i) + " out of range");
    out.positions.insert(out.positions.end(), {vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]});
  }
  for (const char* name : {"radius", "response", "t", "scale_index", "vertex"}) {
    Attribute a;
    a.name = name;
    a.type = std::string(name) == "scale_index" || std::string(name) == "vertex" ? ScalarType::Int32 : ScalarType::Float64;
    a.values = r.readDouble(std::string("/igss/keypoints/") + name);
    out.attributes.push_back(std::move(a));
  }
  io::writeScanAtomically(output, out, comments);
}
/// The PLY type of an exported dataset: integers (indices, status bytes) stay integers, as
/// 32 bits at most (PLY has no 64-bit type); everything else is float, as CloudCompare keeps it.
ScalarType propertyType(io::H5Type t) {
  switch (t) {
    case io::H5Type::Float32: case io::H5Type::Float64: return ScalarType::Float32;
    case io::H5Type::Int64: return ScalarType::Int32;
    case io::H5Type::UInt64: return ScalarType::UInt32;
    default: return scalarTypeOf(t);
  }
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

void ExportRequest::addFields(const std::string& list) {
  for (size_t a = 0; a < list.size();) {
    size_t b = list.find(',', a);
    if (b == std::string::npos) b = list.size();
    if (b > a) fields.push_back(list.substr(a, b - a));
    a = b + 1;
  }
}

ExportRequest ExportRequest::fromConfig(const Config& c) {
  ExportRequest q;
  if (auto f = c.text("field")) {
    q.fieldsGiven = true;
    q.addFields(*f);
  }
  if (auto s = c.number("scale"))
    q.scale = c.checked("scale", [&] { return wholeNumberIn(*s, 0, 1LL << 31, "scale must be a whole number >= 0"); });
  return q;
}

void exportFields(const std::string& file, const std::string& output, const ExportRequest& q) {
  if (q.fieldsGiven && q.fields.empty()) throw UsageError("the fields given name no field (an empty --field?)");
  // Twice the same field would be two PLY properties of one name, which no reader takes.
  for (size_t i = 0; i < q.fields.size(); ++i)
    if (std::find(q.fields.begin(), q.fields.begin() + long(i), q.fields[i]) != q.fields.begin() + long(i))
      throw UsageError("the fields name '" + q.fields[i] + "' twice");
  io::StoreReader r(file);
  r.requireComplete("an mscale .h5 file");
  const bool isMesh = !r.has(io::layout::kPosition.path) && r.has(io::layout::kMeshVertices.path);
  const std::string where = isMesh ? io::layout::kMeshVertices.path : io::layout::kPosition.path;
  r.require(where, {io::StoreReader::kAny, 3}, true);
  const auto pos = r.readDouble(where);
  io::requireFinite(file, where, pos, 3);
  const uint64_t n = pos.size() / 3;
  if (n == 0) throw InputError(file, std::string(where) + " holds no points");
  std::vector<std::string> fields = q.fields;
  if (!q.fieldsGiven && r.has(io::layout::kNormal.path)) fields = {"normal"};
  PointSet out;
  out.positions = pos;
  std::vector<std::string> comments = {"mscale export of " + file, "command: " + q.command};
  if (r.hasAttribute("/", "input")) comments.push_back("input: " + r.stringAttribute("/", "input"));
  if (std::find(fields.begin(), fields.end(), "keypoints") != fields.end()) {
    if (fields.size() != 1) throw UsageError("--field keypoints is written alone (a point set of its own)");
    exportKeypoints(r, file, pos, output, q.command);
    return;
  }
  // The mesh of an igss or curvature output, or the faces an analysed mesh kept.
  out.faces = io::readMeshFaces(r, file, n);
  auto addProperty = [&](Attribute a) { out.attributes.push_back(std::move(a)); };
  bool scaleUsed = false;  // a --scale no field takes would be ignored: refused below
  for (const auto& f : fields) {
    if (f == "curvature" && r.has(io::layout::kFlowCurvature.path)) {  // S x V: one saved step
      const auto dims = r.dims(io::layout::kFlowCurvature.path);
      if (!q.scale.has_value()) throw UsageError("/igss/curvature has " + std::to_string(dims[0]) + " saved steps; give --scale");
      const long long l = *q.scale;
      if (l < 0 || uint64_t(l) >= dims[0]) throw UsageError("--scale must be in [0, " + std::to_string(dims[0] - 1) + "]");
      scaleUsed = true;
      const io::ScaleLabel label = io::scaleLabel(r, io::layout::kFlowCurvature.path, uint64_t(l));
      addProperty({"curvature" + label.suffix, ScalarType::Float32, r.readDouble(io::layout::kFlowCurvature.path, uint64_t(l), 1)});
      comments.push_back("curvature" + label.suffix + ": /igss/curvature " + label.where);
      continue;
    }
    if (f == "level") {
      // P^l = P^0 + sum_{m < l} D^m (seed 002 Eq. 3): the points of level l replace x y z;
      // l = L is the input.
      if (!r.has(io::layout::kBase.path)) throw InputError(file, "no /multiscale/base: not an analyze output");
      r.require(io::layout::kBase.path, {n, 3}, true);
      const uint64_t L = r.require(io::layout::kDisplacement.path, {n, io::StoreReader::kAny, 3}, true)[1];
      if (!q.scale.has_value()) throw UsageError("--field level needs --scale l (0 = coarsest, L = input)");
      const long long l = *q.scale;
      if (l < 0 || uint64_t(l) > L) throw UsageError("--scale must be in [0, " + std::to_string(L) + "]");
      scaleUsed = true;
      const auto base = r.readDouble(io::layout::kBase.path);
      const auto disp = r.readFloat(io::layout::kDisplacement.path);
      io::requireFinite(file, io::layout::kBase.path, base, 3);
      io::requireFinite(file, io::layout::kDisplacement.path, disp, 3 * L);
      for (uint64_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
          double v = base[3 * i + uint64_t(k)];
          for (uint64_t m = 0; m < uint64_t(l); ++m) v += double(disp[(i * L + m) * 3 + uint64_t(k)]);
          out.positions[3 * i + uint64_t(k)] = v;
        }
      const std::string level = "level: P^" + std::to_string(l) + " of P^0..P^" + std::to_string(L);
      comments.push_back(uint64_t(l) == L ? level + ", the input points"
                                                 : level + ", the projection onto S(t_" + std::to_string(l) + ") " +
                                                       io::scaleLabel(r, io::layout::kScales.path, uint64_t(l)).where);
      continue;
    }
    const std::string d = datasetOf(r, file, f);
    if (d.rfind("/points/attributes/", 0) == 0) continue;  // written below with all the others
    const auto dims = r.dims(d);
    if (dims.empty() || dims[0] != n) throw InputError(file, d + " is not a per-point dataset");
    const auto v = r.readDouble(d);
    const std::string base = d.substr(d.find_last_of('/') + 1);
    if (dims.size() == 2 && dims[1] == 3 && base == "normal") {
      out.normals.assign(v.begin(), v.end());
      continue;
    }
    uint64_t cols = 1, pick = 0, inner = 1;
    if (dims.size() >= 2) cols = dims[1];
    if (dims.size() == 3) inner = dims[2];
    const bool scaled = dims.size() == 3 || (dims.size() == 2 && dims[1] != 3);
    io::ScaleLabel label;
    if (scaled) {
      if (!q.scale.has_value()) throw UsageError(d + " has " + std::to_string(cols) + " scales; give --scale");
      const long long l = *q.scale;
      if (l < 0 || uint64_t(l) >= cols) throw UsageError("--scale must be in [0, " + std::to_string(cols - 1) + "]");
      pick = uint64_t(l);
      scaleUsed = true;
      label = io::scaleLabel(r, d, pick);
    }
    const uint64_t comps = scaled ? inner : cols;
    const uint64_t stride = dims.size() == 1 ? 1 : (dims.size() == 2 ? cols : cols * inner);
    const ScalarType type = propertyType(r.type(d));
    std::vector<std::string> names;
    for (uint64_t c = 0; c < comps; ++c) {
      Attribute a;
      a.name = base + (comps == 3 ? std::string("_") + "xyz"[c] : comps > 1 ? "_" + std::to_string(c) : "") + label.suffix;
      a.type = type;
      a.values.resize(n);
      for (uint64_t i = 0; i < n; ++i) a.values[i] = v[i * stride + (scaled ? pick * inner : 0) + c];
      names.push_back(a.name);
      addProperty(std::move(a));
    }
    if (scaled) comments.push_back(joined(names) + ": " + d + " " + label.where);
    else if (r.hasAttribute(d, "description")) comments.push_back(joined(names) + ": " + d + ", " + r.stringAttribute(d, "description"));
  }
  if (q.scale.has_value() && !scaleUsed)
    throw UsageError("--scale " + std::to_string(*q.scale) + " picks a scale of an N x L field, and none of the fields (" +
                     joined(fields) + ") has scales");
  // The input's own attributes, under their names and types, unless a field took the name.
  for (auto& a : io::readAttributes(r, file, n))
    if (!out.attribute(a.name)) addProperty(std::move(a));
  io::writeScanAtomically(output, out, comments);
}

}  // namespace mscale::app
