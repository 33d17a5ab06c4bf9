// Iterated APSS projection of a point onto S(t) (seed 002 §3; REFERENCE.md §a, MeshLab's
// almost-orthogonal variant), the step between two levels of the decomposition.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "mscale/fit/algebraic_sphere.h"
#include "mscale/fit/local_points.h"
#include "mscale/spatial/kd_tree.h"

namespace mscale::multiscale {

struct ProjectionParams {
  double tolerance = 1e-4;  // relative to t: stop when |y_{k+1} - y_k| < tolerance * t
  unsigned maxIterations = 10;
  /// Every point within `reach` of the centre q is in the tree (the engine's halo): a fit
  /// that would need points further out stops the iteration (flag LeftSupport).
  double reach = INFINITY;
  /// Shorten the path to the fixed point (Aitken extrapolation of slow steps, halving of
  /// flipping ones); off: the plain iteration y_{k+1} = P(y_k).
  bool accelerate = true;
};

enum ProjectionFlags : uint8_t {
  kNotConverged = 4,  // the iteration cap was hit
  kLeftSupport = 8,   // the point wandered out of the neighbourhood the engine provides
  kNoFit = 16,        // no valid fit at some iterate (too few neighbours)
};

/// Where a projection's fits find their points, all in the frame of a centre q. The points
/// within `gathered` of q are in `local`, in the ring order of ScaleSweep::ringSort (ringEnd[m]
/// = entries strictly within ringScales[m], its prefixRadii()): a fit at y with radius t reads the shortest
/// prefix holding every point within |y| + t of q. A fit reaching beyond `gathered` queries
/// `tree` instead. Both give the fit the same set of points, and the fit's fixed-point sums
/// depend on the set only, so which one served a fit never changes a bit.
struct FitSource {
  const fit::LocalPoints* local = nullptr;
  const std::vector<double>* ringScales = nullptr;
  const std::vector<uint32_t>* ringEnd = nullptr;
  double gathered = 0;
  const spatial::KdTree* tree = nullptr;
  const double* xyz = nullptr;  // the tree's points and their unit normals (fit::unitNormals)
  const double* unitNormals = nullptr;
  double q[3] = {0, 0, 0};

  /// The points a tree query gathered for fits beyond `gathered`: every point within `radius`
  /// of `centre` (q's frame), more than one fit needs, so that the next iterates and the next
  /// coarser scale, which move little, read them again instead of querying the tree. A fit
  /// reads the points within its radius only, so a larger set never changes a bit. A cache of
  /// one thread's projections around q: setCentre() empties it.
  struct Beyond {
    fit::LocalPoints points;
    double centre[3] = {0, 0, 0};
    double radius = -1;
  };
  mutable Beyond beyond;
  /// Sets q and empties the cache of points beyond `gathered`.
  void setCentre(const double centre[3]) {
    for (int k = 0; k < 3; ++k) q[k] = centre[k];
    beyond.radius = -1;
  }
};

/// Projects x (in q's frame) onto the zero set of the oriented-sphere field of the source's
/// points at scale t: y_0 = x; repeat { fit u at y_k (points within t of y_k, weights
/// phi(|p - y_k|/t)); y_{k+1} = projection of x onto the sphere u } until the step is below
/// tolerance * t. Returns the flags; y (in q's frame) holds the last valid iterate (x when no
/// fit was possible).
uint8_t projectOntoSurface(const FitSource& source, const double x[3], double t, const ProjectionParams& params,
                           double y[3]);

/// The same with q = x and every fit served by a tree query (x and y in global coordinates).
uint8_t projectOntoSurface(const spatial::KdTree& tree, const double* xyz, const double* unitNormals,
                           const double x[3], double t, const ProjectionParams& params, double y[3]);

}  // namespace mscale::multiscale
