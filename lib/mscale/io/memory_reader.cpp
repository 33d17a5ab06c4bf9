#include "mscale/io/memory_reader.h"

#include <cmath>

#include "mscale/core/error.h"

namespace mscale::io {

namespace {

class MemoryReader final : public ScanReader {
 public:
  MemoryReader(const PointSet& points, const std::string& name) : ScanReader(name), points_(points) {
    header_.format = "memory";
    header_.variant = points.faces.empty() ? "points" : "mesh";
    header_.records = points.size();
    header_.faceRecords = points.faces.size();
    header_.hasNormals = points.hasNormals();
    for (const auto& a : points.attributes) header_.attributes.emplace_back(a.name, a.type);
  }

  std::vector<Triangle> readFaces() override { return points_.faces; }

 protected:
  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    const size_t begin = size_t(recordIndex_);
    const size_t n = std::min(maxRecords, points_.size() - begin);
    chunk.positions.insert(chunk.positions.end(), points_.positions.begin() + 3 * begin,
                           points_.positions.begin() + 3 * (begin + n));
    if (header_.hasNormals)
      chunk.normals.insert(chunk.normals.end(), points_.normals.begin() + 3 * begin,
                           points_.normals.begin() + 3 * (begin + n));
    for (size_t a = 0; a < points_.attributes.size(); ++a) {
      const auto& v = points_.attributes[a].values;
      chunk.attributes[a].values.insert(chunk.attributes[a].values.end(), v.begin() + begin, v.begin() + begin + n);
    }
    recordIndex_ += n;
    return n;
  }

 private:
  const PointSet& points_;
};

}  // namespace

std::unique_ptr<ScanReader> readMemory(const PointSet& points, const std::string& name) {
  validatePointSet(points, name);
  return std::make_unique<MemoryReader>(points, name);
}

void validatePointSet(const PointSet& points, const std::string& name) {
  if (points.positions.size() % 3 != 0) throw UsageError(name + ": positions are not N x 3");
  const size_t n = points.size();
  if (points.hasNormals() && points.normals.size() != 3 * n)
    throw UsageError(name + ": " + std::to_string(points.normals.size() / 3) + " normals for " + std::to_string(n) + " points");
  for (const auto& a : points.attributes)
    if (a.values.size() != n)
      throw UsageError(name + ": attribute '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                       std::to_string(n) + " points");
  for (size_t i = 0; i < 3 * n; ++i)
    if (!std::isfinite(points.positions[i]))
      throw InputError(name, "point " + std::to_string(i / 3) + ": " + (std::isnan(points.positions[i]) ? "NaN" : "infinite") +
                                 " coordinate");
  for (size_t i = 0; i < points.normals.size(); ++i)
    if (!std::isfinite(points.normals[i]))
      throw InputError(name, "normal " + std::to_string(i / 3) + ": not a finite number");
  validateFaces(name, points.faces, n);
}

}  // namespace mscale::io
