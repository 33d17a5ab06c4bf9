#include "mscale/multiscale/projection.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mscale/fit/gls.h"

namespace mscale::multiscale {

namespace {
/// The points for a fit at y, radius t: a prefix of the ring-sorted local points when it holds
/// every point within |y| + t of q, else a tree query gathered into `scratch`.
const fit::LocalPoints& fitPoints(const FitSource& s, const double y[3], double t, fit::LocalPoints& scratch,
                                  size_t& end) {
  // Points within t of y lie within |y| + t of q; the margin covers the rounding of |p - y|.
  const double r = (std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) + t) * (1 + 1e-9);
  if (s.local && r <= s.gathered) {
    const std::vector<double>& ts = *s.ringScales;
    // The finest ring scale t_l >= r: its prefix holds every point closer than t_l.
    auto it = std::upper_bound(ts.begin(), ts.end(), r, std::greater<double>());  // first t_l < r
    if (it == ts.begin()) {
      end = s.local->size();
    } else {
      end = (*s.ringEnd)[size_t(it - ts.begin()) - 1];
    }
    return *s.local;
  }
  const double at[3] = {s.q[0] + y[0], s.q[1] + y[1], s.q[2] + y[2]};
  fit::gatherLocal(*s.tree, s.xyz, s.unitNormals, s.q, at, t, scratch);
  end = scratch.size();
  return scratch;
}
}  // namespace

uint8_t projectOntoSurface(const FitSource& source, const double x[3], double t, const ProjectionParams& params,
                           double y[3]) {
  thread_local fit::LocalPoints scratch;
  for (int k = 0; k < 3; ++k) y[k] = x[k];
  double prev[3] = {0, 0, 0}, prevLen = 0;
  bool prevPlain = false;
  for (unsigned it = 0; it < params.maxIterations; ++it) {
    if (std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) + t > params.reach) return kLeftSupport;
    size_t end = 0;
    const fit::LocalPoints& pts = fitPoints(source, y, t, scratch, end);
    const fit::GlsSample g = fit::sphereFitLocal(pts, end, y, t);
    if (g.status == fit::FitStatus::Undefined) return kNoFit;
    // x in the frame of the fit (centred at y), projected, back to q's frame.
    fit::Vec3 local{x[0] - y[0], x[1] - y[1], x[2] - y[2]};
    if (!g.sphere.project(local)) return kNoFit;
    double step[3], len2 = 0;
    for (int k = 0; k < 3; ++k) step[k] = (y[k] + local[size_t(k)]) - y[k], len2 += step[k] * step[k];
    if (len2 < (params.tolerance * t) * (params.tolerance * t)) {
      for (int k = 0; k < 3; ++k) y[k] += step[k];
      return 0;
    }
    // y_{k+1} = P(y_k) converges linearly; on noisy data slowly (successive steps nearly
    // parallel, ratio r close to 1) or by oscillating (steps flipping). After a plain step,
    // the next one is extrapolated to the limit (Aitken: times 1 / (1 - r)) or halved. The
    // fixed point is the same; only the path to it is shorter.
    const double len = std::sqrt(len2);
    double scale = 1;
    if (params.accelerate && prevPlain && prevLen > 0) {
      const double r = len / prevLen;
      const double cosine = (step[0] * prev[0] + step[1] * prev[1] + step[2] * prev[2]) / (len * prevLen);
      if (cosine < -0.5) scale = 0.5;
      else if (cosine > 0.95 && r > 0.2 && r < 0.9) scale = std::min(1 / (1 - r), 0.1 * t / len);
    }
    for (int k = 0; k < 3; ++k) prev[k] = step[k], y[k] += scale * step[k];
    prevLen = len;
    prevPlain = scale == 1;
  }
  return kNotConverged;
}

uint8_t projectOntoSurface(const spatial::KdTree& tree, const double* xyz, const double* unitNormals,
                           const double x[3], double t, const ProjectionParams& params, double y[3]) {
  FitSource s;
  s.tree = &tree, s.xyz = xyz, s.unitNormals = unitNormals;
  for (int k = 0; k < 3; ++k) s.q[k] = x[k];
  const double origin[3] = {0, 0, 0};
  double local[3];
  const uint8_t flags = projectOntoSurface(s, origin, t, params, local);
  for (int k = 0; k < 3; ++k) y[k] = x[k] + local[k];
  return flags;
}

}  // namespace mscale::multiscale
