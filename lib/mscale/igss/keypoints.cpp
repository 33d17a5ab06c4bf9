#include "mscale/igss/keypoints.h"

#include <cmath>

namespace mscale::igss {

double supportRadius(double t, double meanVertexArea) { return std::sqrt(2 * t * meanVertexArea); }

std::vector<Keypoint> detectKeypoints(const mesh::SurfaceMesh& m, const ScaleSpace& s, const KeypointOptions& o) {
  const size_t V = m.vertexCount();
  // 1-rings from the edges (one CSR build, reused for every scale).
  std::vector<uint32_t> start(V + 1, 0), ring;
  for (size_t e = 0; e < m.edgeCount(); ++e)
    for (uint32_t v : m.edge(e)) ++start[v + 1];
  for (size_t v = 0; v < V; ++v) start[v + 1] += start[v];
  ring.resize(start[V]);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t e = 0; e < m.edgeCount(); ++e) {
    const auto& ij = m.edge(e);
    ring[fill[ij[0]]++] = ij[1];
    ring[fill[ij[1]]++] = ij[0];
  }
  std::vector<Keypoint> out;
  for (size_t k = 1; k + 1 < s.t.size(); ++k) {
    if (s.t[k] < o.minT) continue;
    const auto &now = s.response[k], &before = s.response[k - 1], &after = s.response[k + 1];
    for (size_t v = 0; v < V; ++v) {
      if (m.isBoundaryVertex(v) || m.isIsolated(v)) continue;
      const double r = now[v];
      if (!(std::fabs(r) > o.minResponse)) continue;
      bool isMax = r > before[v] && r > after[v], isMin = r < before[v] && r < after[v];
      for (uint32_t j = start[v]; j < start[v + 1] && (isMax || isMin); ++j) {
        const uint32_t n = ring[j];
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
