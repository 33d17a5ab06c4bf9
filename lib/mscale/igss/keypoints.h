// Scale-space keypoints (seed 000 §3.2): extrema of t * Delta K over space and scale, their
// strength |t Delta K| and geodesic support radius sqrt(2t) (Eq. 16).
#pragma once
#include <cstdint>
#include <vector>

#include "mscale/igss/scale_space.h"

namespace mscale::igss {

struct Keypoint {
  uint32_t vertex;
  uint32_t scaleIndex;  // saved step
  double t;             // flow time
  double response;      // t * Delta K (Eq. 13, 14)
  double radius;        // geodesic support radius, in the input's length unit
};

struct KeypointOptions {
  /// Features below this flow time are noise (seed 000 §4.2: t < 0.005). t is the seed's own
  /// flow time (Eq. 7: du/dt = -K, u = ln gamma dimensionless), invariant under scaling, so
  /// the threshold needs no normalisation of the mesh.
  double minT = 0.005;
  /// |response| at or below this is no feature (flat or converged regions tie at ~0).
  double minResponse = 1e-9;
};

/// The support radius of a feature at flow time t: sigma = sqrt(2 tau) (Eq. 16) with the heat
/// time tau = A_bar t. Why A_bar: the flow moves the integrated curvature by dK/dt = -L K
/// (L = dK/du, an un-normalised cotangent-like Laplacian, REFERENCE.md §f), i.e. the pointwise
/// curvature kappa = K / A_i by d kappa / dt ~ A_bar Delta kappa: a heat flow whose time is A_bar t
/// in the input's units (A_bar: the mean vertex area of the input metric). The radius scales
/// with the mesh, t does not.
double supportRadius(double t, double meanVertexArea);

/// Vertex i is a keypoint at saved step s (0 < s < last) when its response is strictly greater
/// (or strictly smaller) than that of its 1-ring at s and of itself and its 1-ring at s - 1 and
/// s + 1 (§3.2.1). Boundary and isolated vertices are never keypoints. Sorted by (scale,
/// vertex): deterministic.
std::vector<Keypoint> detectKeypoints(const mesh::SurfaceMesh& mesh, const ScaleSpace& space,
                                      const KeypointOptions& options = {});

}  // namespace mscale::igss
