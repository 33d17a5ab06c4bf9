#include "mscale/multiscale/projection.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mscale/fit/gls.h"

namespace mscale::multiscale {

namespace {
/// A tree query for fits beyond the local points gathers this times the fit's radius, so that
/// the iterates and scales after it, which move little, find their points in it.
constexpr double kBeyondMargin = 1.3;

/// The end of the shortest prefix of ring-sorted points (ringEnd[m]: those strictly within
/// radii[m], radii decreasing) that holds every point within r: that of the finest radius >= r,
/// or all `size` points when r exceeds them all.
size_t prefixEnd(const std::vector<double>& radii, const std::vector<uint32_t>& ringEnd, double r, size_t size) {
  auto it = std::upper_bound(radii.begin(), radii.end(), r, std::greater<double>());  // first radius < r
  return it == radii.begin() ? size : ringEnd[size_t(it - radii.begin()) - 1];
}

/// |a - b| (3-vectors).
double distance(const double a[3], const double b[3]) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/// The points for a fit at y, radius t: a prefix of the ring-sorted local points when it holds
/// every point within |y| + t of q, else the source's points gathered beyond them, queried
/// again only when they do not hold every point within t of y. The factors 1 + 1e-9 cover the
/// rounding of the distances the queries and the fit compute.
const fit::LocalPoints& fitPoints(const FitSource& s, const double y[3], double t, size_t& end) {
  static constexpr double kOrigin[3] = {0, 0, 0};
  // Points within t of y lie within |y| + t of q.
  const double r = (distance(y, kOrigin) + t) * (1 + 1e-9);
  if (s.local && r <= s.gathered) {
    end = prefixEnd(*s.ringScales, *s.ringEnd, r, s.local->size());
    return *s.local;
  }
  FitSource::Beyond& b = s.beyond;
  // ... and within |y - centre| + t of the beyond points' centre.
  if (!(b.radius > 0 && (distance(y, b.centre) + t) * (1 + 1e-9) <= b.radius)) {
    for (int k = 0; k < 3; ++k) b.centre[k] = y[k];
    b.radius = kBeyondMargin * t;
    const double at[3] = {s.q[0] + y[0], s.q[1] + y[1], s.q[2] + y[2]};
    fit::gatherLocal(*s.tree, s.xyz, s.unitNormals, s.q, at, b.radius, b.points);
  }
  // Every gathered point is read (the fit masks those beyond t): ring-sorting them to read a
  // prefix cost as much as it saved (lone-star: 48.9 against 48.7 s).
  end = b.points.size();
  return b.points;
}
}  // namespace

uint8_t projectOntoSurface(const FitSource& source, const double x[3], double t, const ProjectionParams& params,
                           double y[3]) {
  for (int k = 0; k < 3; ++k) y[k] = x[k];
  double prev[3] = {0, 0, 0}, prevLen = 0;
  bool prevPlain = false;
  for (unsigned it = 0; it < params.maxIterations; ++it) {
    if (std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) + t > params.reach) return kLeftSupport;
    size_t end = 0;
    const fit::LocalPoints& pts = fitPoints(source, y, t, end);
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
  s.setCentre(x);
  const double origin[3] = {0, 0, 0};
  double local[3];
  const uint8_t flags = projectOntoSurface(s, origin, t, params, local);
  for (int k = 0; k < 3; ++k) y[k] = x[k] + local[k];
  return flags;
}

}  // namespace mscale::multiscale
