#include "mscale/igss/saliency.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "mscale/mesh/geodesic_ball.h"

namespace mscale::igss {

std::vector<double> saliencyMap(const mesh::IntrinsicGeometry& geo, const std::vector<Keypoint>& keypoints) {
  const size_t V = geo.mesh().vertexCount();
  // Per-thread maxima, merged by max: the result does not depend on how keypoints are shared.
  tbb::enumerable_thread_specific<std::vector<double>> partial([V] { return std::vector<double>(V, 0.0); });
  tbb::enumerable_thread_specific<mesh::GeodesicBall> balls([&geo] { return mesh::GeodesicBall(geo); });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, keypoints.size(), 16), [&](const tbb::blocked_range<size_t>& r) {
    auto& phi = partial.local();
    auto& ball = balls.local();
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const double strength = std::fabs(keypoints[k].response);
      for (const auto& [v, d] : ball.compute(keypoints[k].vertex, keypoints[k].radius)) phi[v] = std::max(phi[v], strength);
    }
  });
  std::vector<double> out(V, 0.0);
  for (const auto& phi : partial)
    for (size_t v = 0; v < V; ++v) out[v] = std::max(out[v], phi[v]);
  return out;
}

std::vector<double> simplificationWeights(const std::vector<double>& saliency, double lambda) {
  double top = 0;
  for (double s : saliency) top = std::max(top, s);
  std::vector<double> w(saliency.size(), 1.0);
  if (top > 0)
    for (size_t v = 0; v < w.size(); ++v) w[v] = 1 + lambda * saliency[v] / top;
  return w;
}

}  // namespace mscale::igss
