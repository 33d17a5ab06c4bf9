#include "mscale/igss/keypoints.h"

#include <cmath>

namespace mscale::igss {

double supportRadius(double t, double meanVertexArea) { return std::sqrt(2 * t * meanVertexArea); }

std::vector<Keypoint> detectKeypoints(const mesh::SurfaceMesh& m, const ScaleSpace& s, const KeypointOptions& o) {
  const size_t V = m.vertexCount();
  std::vector<Keypoint> out;
  for (size_t k = 1; k + 1 < s.t.size(); ++k) {
    if (s.t[k] < o.minT) continue;
    const auto &now = s.response[k], &before = s.response[k - 1], &after = s.response[k + 1];
    for (size_t v = 0; v < V; ++v) {
      if (m.isBoundaryVertex(v) || m.isIsolated(v)) continue;
      const double r = now[v];
      if (!(std::fabs(r) > o.minResponse)) continue;
      bool isMax = r > before[v] && r > after[v], isMin = r < before[v] && r < after[v];
      for (uint32_t e : m.vertexEdges(v)) {
        if (!isMax && !isMin) break;
        const uint32_t n = m.opposite(e, v);
        for (const std::vector<double>* level : {&before, &now, &after}) {
          isMax = isMax && r > (*level)[n];
          isMin = isMin && r < (*level)[n];
        }
      }
      if (isMax || isMin)
        out.push_back({uint32_t(v), uint32_t(k), s.t[k], r, supportRadius(s.t[k], s.meanVertexArea)});
    }
  }
  return out;
}

}  // namespace mscale::igss
