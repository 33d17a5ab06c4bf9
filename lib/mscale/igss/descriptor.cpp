#include "mscale/igss/descriptor.h"
#include "mscale/core/error.h"

#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "mscale/mesh/geodesic_ball.h"

namespace mscale::igss {

std::vector<std::vector<double>> ringDescriptors(const mesh::IntrinsicGeometry& g, const ScaleSpace& s,
                                                 const std::vector<Keypoint>& keypoints, const DescriptorOptions& o) {
  if (o.rings == 0) throw UsageError("ringDescriptors: rings must be at least 1");
  std::vector<std::vector<double>> out(keypoints.size(), std::vector<double>(2 * o.rings, 0.0));
  tbb::enumerable_thread_specific<mesh::GeodesicBall> balls([&] { return mesh::GeodesicBall(g); });
  // Each row is written by one task and summed in the ball's distance order: thread-count independent.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, keypoints.size()), [&](const tbb::blocked_range<size_t>& r) {
    auto& ball = balls.local();
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const Keypoint& kp = keypoints[k];
      const auto& K = s.curvature.at(kp.scaleIndex);
      const auto& R = s.response.at(kp.scaleIndex);
      for (const auto& [v, d] : ball.compute(kp.vertex, kp.radius)) {
        const size_t ring = std::min(o.rings - 1, size_t(double(o.rings) * d / kp.radius));
        out[k][2 * ring] += K[v];
        out[k][2 * ring + 1] += R[v];
      }
    }
  });
  return out;
}

std::vector<DescriptorMatch> matchDescriptors(const std::vector<std::vector<double>>& q,
                                              const std::vector<std::vector<double>>& t, const MatchOptions& o) {
  std::vector<DescriptorMatch> out;
  for (const auto* set : {&q, &t})
    for (const auto& d : *set)
      if (d.size() != q.front().size()) throw UsageError("matchDescriptors: descriptor lengths differ");
  if (t.size() < 2) return out;  // no second neighbour: nothing is distinctive
  std::vector<DescriptorMatch> best(q.size());
  std::vector<uint8_t> ok(q.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, q.size()), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      double d1 = std::numeric_limits<double>::infinity(), d2 = d1;
      uint32_t j1 = 0;
      for (size_t j = 0; j < t.size(); ++j) {
        if (o.admissible && !o.admissible(uint32_t(i), uint32_t(j))) continue;
        double s = 0;
        for (size_t c = 0; c < q[i].size(); ++c) s += (q[i][c] - t[j][c]) * (q[i][c] - t[j][c]);
        if (s < d1) {
          d2 = d1, d1 = s, j1 = uint32_t(j);
        } else if (s < d2) {
          d2 = s;
        }
      }
      d1 = std::sqrt(d1), d2 = std::sqrt(d2);
      // Two identical nearest, or fewer than two admissible targets: not distinctive.
      const double ratio = d2 > 0 && std::isfinite(d2) ? d1 / d2 : 1.0;
      best[i] = {uint32_t(i), j1, d1, ratio};
      ok[i] = ratio < o.maxRatio && d1 <= o.maxDistance;
    }
  });
  for (size_t i = 0; i < q.size(); ++i)
    if (ok[i]) out.push_back(best[i]);
  return out;
}

}  // namespace mscale::igss
