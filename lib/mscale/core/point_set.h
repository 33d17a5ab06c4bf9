// PointSet: a structure of arrays of points, normals, ids and named attributes (DESIGN §2).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mscale/core/bounds.h"
#include "mscale/core/scalar_type.h"

namespace mscale {

/// A named per-point attribute (intensity, confidence, rgb channel, ...). Values are kept as
/// double, which holds every PLY/PCD/LAS scalar up to 32 bits exactly; `type` is the type
/// the value had on disk, so that writers can give it back unchanged.
struct Attribute {
  std::string name;
  ScalarType type = ScalarType::Float32;
  std::vector<double> values;
};

using Triangle = std::array<uint32_t, 3>;

/// Points in global double coordinates; normals are float and either empty or 3 per point.
/// `ids` are the input indices (row numbers of the input file after NaN points are dropped);
/// they are what makes output order equal input order.
struct PointSet {
  std::vector<double> positions;  // x0 y0 z0 x1 y1 z1 ...
  std::vector<float> normals;     // empty, or nx ny nz per point
  std::vector<uint64_t> ids;
  std::vector<Attribute> attributes;
  std::vector<Triangle> faces;    // empty for point clouds

  size_t size() const { return positions.size() / 3; }
  bool hasNormals() const { return !normals.empty(); }
  const double* position(size_t i) const { return &positions[3 * i]; }
  const float* normal(size_t i) const { return &normals[3 * i]; }

  Attribute* attribute(const std::string& name);
  const Attribute* attribute(const std::string& name) const;
  /// Removes all points but keeps the attribute columns (names, types), for chunk reuse.
  void clearPoints();
  /// Appends point i of `other`, which must have the same attribute columns in the same order.
  void appendPoint(const PointSet& other, size_t i);
  Bounds3 bounds() const;
};

}  // namespace mscale
