#include "mscale/app/edit_output.h"

#include <cstdio>

#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "mscale/io/store_attributes.h"
#include "mscale/io/store_layout.h"

namespace mscale::app {

using multiscale::Analysis;
using multiscale::EditRequest;
using multiscale::EditResult;
using multiscale::LevelRange;
using multiscale::Region;

namespace {

std::string number(double v, const char* format = "%.9g") {
  char b[40];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string list(const std::vector<double>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i], "%.17g");
  return s;
}

/// "levels 3-7 (t 0.031 .. 0.012)": the band's place in the decomposition, coarsest level first.
std::string bandText(const LevelRange& b, const std::vector<double>& t) {
  if (b.empty()) return "no level";
  const std::string levels =
      b.first == b.last ? "level " + std::to_string(b.first) : "levels " + std::to_string(b.first) + "-" + std::to_string(b.last);
  const std::string ts = b.first == b.last ? "t " + number(t[size_t(b.first)])
                                           : "t " + number(t[size_t(b.first)]) + " .. " + number(t[size_t(b.last)]);
  return levels + " (" + ts + ")";
}

std::string tomlString(const std::string& text) {
  std::string s = "\"";
  for (char ch : text) {
    if (ch == '"' || ch == '\\') s += '\\';
    s += ch;
  }
  return s + "\"";
}

std::string analysedInput(const io::StoreReader& r) {
  return r.hasAttribute("/", "input") ? r.stringAttribute("/", "input") : std::string("?");
}

}  // namespace

std::vector<std::string> editComments(const Analysis& a, const EditRequest& q, const std::string& command) {
  const io::StoreReader r(a.path);
  std::vector<std::string> c = {"mscale edit of " + a.path, "command: " + command,
                                "analysis: " + a.path + " of " + analysedInput(r)};
  c.push_back("gains: " + list(q.gains));
  for (size_t b = 0; b < q.bands.size(); ++b)
    c.push_back("band b" + std::to_string(b) + ": gain " + number(q.gains[b]) + ", " + bandText(q.bands[b], a.t));
  c.push_back("roi: " + q.region.describe());
  c.push_back("edit_weight: strength of the edit, 1 inside the region, 0 beyond the falloff");
  c.push_back("edit_offset: distance of each point from its input position (input units)");
  if (q.region.kind() != Region::Kind::Whole) c.push_back("falloff: " + number(q.falloff, "%.17g"));
  return c;
}

void writeEditPly(const std::string& path, const Analysis& a, const EditRequest& q, const EditResult& e,
                  const std::string& command) {
  const io::StoreReader r(a.path);
  PointSet pts;
  pts.positions = e.positions;
  pts.normals = e.normals;
  pts.attributes.push_back({"edit_weight", ScalarType::Float32, {e.weight.begin(), e.weight.end()}});
  pts.attributes.push_back({"edit_offset", ScalarType::Float32, {e.offset.begin(), e.offset.end()}});
  // Input attributes of the same name as a field of the edit give way to it.
  for (auto& att : io::readAttributes(r, a.path, a.points()))
    if (!pts.attribute(att.name)) pts.attributes.push_back(std::move(att));
  pts.faces = io::readMeshFaces(r, a.path, a.points());
  io::writeScanAtomically(path, pts, editComments(a, q, command));
}

void writeEditStore(const std::string& path, const Analysis& a, const EditRequest& q, const EditResult& e,
                    const std::string& command) {
  const io::StoreReader r(a.path);
  const uint64_t n = a.points();
  std::string config = "[edit]\ngains = [" + list(q.gains) + "]\nbands = [";
  for (size_t b = 0; b < q.bands.size(); ++b)
    config += (b ? ", " : "") + (q.bands[b].empty() ? std::string("[]")
                                                     : "[" + std::to_string(q.bands[b].first) + ", " +
                                                           std::to_string(q.bands[b].last) + "]");
  config += "]\nroi = " + tomlString(q.region.kind() == Region::Kind::Whole ? std::string() : q.region.describe()) + "\n";
  config += "falloff = " + number(q.falloff, "%.17g") + "\n";
  const auto attributes = io::readAttributes(r, a.path, n);
  const auto faces = io::readMeshFaces(r, a.path, n);
  io::StoreWriter w(path, io::StoreInfo{command, config, a.path, n});
  io::createDataset(w, io::layout::kEditedPosition, {n, 3});
  w.writeRows(io::layout::kEditedPosition.path, 0, n, e.positions.data());
  if (!e.normals.empty()) {
    io::createDataset(w, io::layout::kEditedNormal, {n, 3});
    w.writeRows(io::layout::kEditedNormal.path, 0, n, e.normals.data());
  }
  io::createDataset(w, io::layout::kEditWeight, {n});
  w.writeRows(io::layout::kEditWeight.path, 0, n, e.weight.data());
  io::createDataset(w, io::layout::kEditOffset, {n});
  w.writeRows(io::layout::kEditOffset.path, 0, n, e.offset.data());
  io::AttributeColumns columns;
  for (const auto& att : attributes) columns.emplace_back(att.name, att.type);
  io::createAttributeDatasets(w, columns, n, analysedInput(r));
  io::writeAttributeRows(w, columns, 0, n, attributes);
  io::writeMeshFaces(w, faces);
  w.commit();
}

}  // namespace mscale::app
