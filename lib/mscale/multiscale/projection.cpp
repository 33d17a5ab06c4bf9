#include "mscale/multiscale/projection.h"

#include <cmath>
#include <vector>

#include "mscale/fit/gls.h"

namespace mscale::multiscale {

uint8_t projectOntoSurface(const spatial::KdTree& tree, const double* xyz, const float* normals, const double x[3],
                           double t, const ProjectionParams& params, double y[3]) {
  thread_local std::vector<spatial::Neighbor> nb;
  for (int k = 0; k < 3; ++k) y[k] = x[k];
  for (unsigned it = 0; it < params.maxIterations; ++it) {
    const double drift = std::sqrt((y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) +
                                   (y[2] - x[2]) * (y[2] - x[2]));
    if (drift + t > params.reach) return kLeftSupport;
    tree.radiusUnsorted(y, t, nb);
    // Fixed-point sums: the fit does not depend on the neighbour order (tiles, threads).
    const fit::GlsSample g = fit::sphereFitAt(xyz, normals, y, nb, t);
    if (g.status == fit::FitStatus::Undefined) return kNoFit;
    // x in the frame of the fit (centred at y), projected, back to global.
    fit::Vec3 local{x[0] - y[0], x[1] - y[1], x[2] - y[2]};
    if (!g.sphere.project(local)) return kNoFit;
    double step2 = 0;
    double next[3];
    for (int k = 0; k < 3; ++k) {
      next[k] = y[k] + local[size_t(k)];
      step2 += (next[k] - y[k]) * (next[k] - y[k]);
      y[k] = next[k];
    }
    if (step2 < (params.tolerance * t) * (params.tolerance * t)) return 0;
  }
  return kNotConverged;
}

}  // namespace mscale::multiscale
