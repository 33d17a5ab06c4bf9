#include "mscale/io/store_attributes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mscale/core/error.h"
#include "mscale/io/store_layout.h"

namespace mscale::io {

namespace {
constexpr const char* kGroup = "/points/attributes";

}  // namespace

std::string attributeDataset(const std::string& name) {
  std::string n = name;
  std::replace(n.begin(), n.end(), '/', '_');
  if (n.empty() || n == "." || n == "..") n = "_" + n;
  return std::string(kGroup) + "/" + n;
}

void createAttributeDatasets(StoreWriter& w, const AttributeColumns& columns, uint64_t n, const std::string& input) {
  if (columns.empty()) return;
  w.createGroup(kGroup, "per-point attributes of the input, one dataset each in the input's order and type; row i is "
                        "input point i");
  for (const auto& [name, type] : columns)
    w.createDataset(attributeDataset(name), h5TypeOf(type), {n},
                    "per-point attribute '" + name + "' of " + input + ", " + numpyTypeName(type) + " as on input", "",
                    RowsAre::Points);
}

void writeAttributeRows(StoreWriter& w, const AttributeColumns& columns, uint64_t row0, uint64_t rows,
                        const std::vector<Attribute>& values) {
  std::vector<unsigned char> buf;
  for (const auto& column : columns) {
    const std::string& name = column.first;
    const ScalarType type = column.second;
    const auto a = std::find_if(values.begin(), values.end(), [&](const Attribute& v) { return v.name == name; });
    if (a == values.end() || a->values.size() != rows)
      throw IoError(w.path(), "no values of attribute '" + name + "' to write");
    const size_t s = scalarSize(type);
    buf.resize(s * size_t(rows));
    for (size_t i = 0; i < rows; ++i) storeScalar(&buf[s * i], type, a->values[i]);
    w.writeRows(attributeDataset(name), row0, rows, buf.data());
  }
}

std::vector<Attribute> readAttributes(const StoreReader& r, const std::string& path, uint64_t n) {
  std::vector<Attribute> out;
  if (!r.has(kGroup)) return out;
  for (const auto& name : r.members(kGroup)) {
    const std::string d = std::string(kGroup) + "/" + name;
    const auto dims = r.dims(d);
    if (dims.size() != 1 || dims[0] != n)
      throw InputError(path, d + " is not a column of " + std::to_string(n) + " values, one per point");
    out.push_back({name, scalarTypeOf(r.type(d)), r.readDouble(d)});
  }
  return out;
}

void writeMeshFaces(StoreWriter& w, const std::vector<Triangle>& faces) {
  if (faces.empty()) return;
  const uint64_t F = faces.size();
  std::vector<int64_t> v(3 * F);
  for (size_t f = 0; f < F; ++f)
    for (size_t k = 0; k < 3; ++k) v[3 * f + k] = int64_t(faces[f][k]);
  createDataset(w, layout::kPointFaces, {F, 3});
  w.writeRows(layout::kPointFaces.path, 0, F, v.data());
}

std::vector<Triangle> readMeshFaces(const StoreReader& r, const std::string& path, uint64_t vertices) {
  std::vector<Triangle> faces;
  if (!r.has("/mesh/faces")) return faces;
  const auto dims = r.dims("/mesh/faces");
  if (dims.size() != 2 || dims[1] != 3) throw InputError(path, "/mesh/faces is not F x 3");
  const auto v = r.readDouble("/mesh/faces");
  faces.resize(size_t(dims[0]));
  for (size_t f = 0; f < faces.size(); ++f)
    for (size_t k = 0; k < 3; ++k) {
      const double i = v[3 * f + k];
      if (!(i >= 0 && i < double(vertices) && i == std::floor(i))) {
        // Printed as a double: inf, NaN or 1e19 have no int64 value.
        std::ostringstream index;
        index << i;
        throw InputError(path, "/mesh/faces row " + std::to_string(f) + ": vertex index " + index.str() +
                                   " is not one of the " + std::to_string(vertices) + " vertices");
      }
      faces[f][k] = uint32_t(i);
    }
  return faces;
}

void writeMesh(StoreWriter& w, const PointSet& mesh) {
  const uint64_t V = mesh.size(), F = mesh.faces.size();
  createDataset(w, layout::kMeshVertices, {V, 3});
  w.writeRows(layout::kMeshVertices.path, 0, V, mesh.positions.data());
  std::vector<int64_t> faces(3 * F);
  for (size_t f = 0; f < F; ++f)
    for (size_t k = 0; k < 3; ++k) faces[3 * f + k] = int64_t(mesh.faces[f][k]);
  createDataset(w, layout::kMeshFaces, {F, 3});
  w.writeRows(layout::kMeshFaces.path, 0, F, faces.data());
}

}  // namespace mscale::io
