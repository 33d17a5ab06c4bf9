// Iterated APSS projection of a point onto S(t) (seed 002 §3; REFERENCE.md §a, MeshLab's
// almost-orthogonal variant), the step between two levels of the decomposition.
#pragma once
#include <cstdint>

#include "mscale/fit/algebraic_sphere.h"
#include "mscale/spatial/kd_tree.h"

namespace mscale::multiscale {

struct ProjectionParams {
  double tolerance = 1e-4;  // relative to t: stop when |y_{k+1} - y_k| < tolerance * t
  unsigned maxIterations = 10;
  /// The fit at y only sees neighbours within `reach` of the start point x (the engine's
  /// halo): a query that would reach further stops the iteration (flag LeftSupport).
  double reach = INFINITY;
};

enum ProjectionFlags : uint8_t {
  kNotConverged = 4,  // the iteration cap was hit
  kLeftSupport = 8,   // the point wandered out of the neighbourhood the engine provides
  kNoFit = 16,        // no valid fit at some iterate (too few neighbours)
};

/// Projects x onto the zero set of the oriented-sphere field of (xyz, normals) at scale t:
/// y_0 = x; repeat { fit u at y_k (neighbours within t of y_k, weights phi(|p - y_k|/t));
/// y_{k+1} = projection of x onto the sphere u } until the step is below tolerance * t.
/// Returns the flags; y holds the last valid iterate (x when no fit was possible).
uint8_t projectOntoSurface(const spatial::KdTree& tree, const double* xyz, const float* normals, const double x[3],
                           double t, const ProjectionParams& params, double y[3]);

}  // namespace mscale::multiscale
