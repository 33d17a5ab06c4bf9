#include "mscale/core/point_set.h"

namespace mscale {

Attribute* PointSet::attribute(const std::string& name) {
  for (auto& a : attributes)
    if (a.name == name) return &a;
  return nullptr;
}

const Attribute* PointSet::attribute(const std::string& name) const {
  for (const auto& a : attributes)
    if (a.name == name) return &a;
  return nullptr;
}

void PointSet::clearPoints() {
  positions.clear();
  normals.clear();
  ids.clear();
  for (auto& a : attributes) a.values.clear();
}

void PointSet::appendPoint(const PointSet& o, size_t i) {
  positions.insert(positions.end(), o.positions.begin() + 3 * i, o.positions.begin() + 3 * i + 3);
  if (o.hasNormals()) normals.insert(normals.end(), o.normals.begin() + 3 * i, o.normals.begin() + 3 * i + 3);
  ids.push_back(o.ids[i]);
  for (size_t a = 0; a < attributes.size(); ++a) attributes[a].values.push_back(o.attributes[a].values[i]);
}

Bounds3 PointSet::bounds() const {
  Bounds3 b;
  for (size_t i = 0; i < size(); ++i) b.extend(position(i));
  return b;
}

}  // namespace mscale
