// Scale-dependent local descriptors of keypoints and their matching by the distinctiveness
// (ratio) test (seed 000 §4.3).
//
// The seed uses a "scale-dependent geodesic fan" [5, 24] inside the keypoint's support region.
// This project's choice is its rotation-invariant reduction, a geodesic ring descriptor: the
// support disk U(v, t) (geodesic radius sigma = sqrt(2 A_bar t), keypoints.h) is cut into R
// concentric rings of equal width in geodesic distance under the input metric, and each ring
// holds two sums over its vertices at the keypoint's own saved scale s:
//   ring r, channel 0: sum K_i(t_s)           (integrated Gaussian curvature, Eq. 5)
//   ring r, channel 1: sum t_s (Delta K)_i(t_s) (the scale-normalised response, Eq. 14)
// Why rings instead of a fan's angular sectors: a fan needs a reference direction at the
// keypoint, which a curvature-only scale space does not give stably; rings need none. Both
// channels are dimensionless and unchanged by rigid motion and uniform scaling of the mesh.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "mscale/igss/keypoints.h"
#include "mscale/igss/scale_space.h"
#include "mscale/mesh/intrinsic_geometry.h"

namespace mscale::igss {

struct DescriptorOptions {
  size_t rings = 8;
};

/// One row of 2 * rings values per keypoint, in the order of `keypoints` (ring-major:
/// ring r at [2r], [2r + 1]). `geometry` is the input metric the keypoints' radii refer to.
std::vector<std::vector<double>> ringDescriptors(const mesh::IntrinsicGeometry& geometry, const ScaleSpace& space,
                                                 const std::vector<Keypoint>& keypoints,
                                                 const DescriptorOptions& options = {});

struct DescriptorMatch {
  uint32_t query;   // index into the query's keypoints
  uint32_t target;  // index of the nearest target keypoint
  double distance;  // Euclidean distance of the two descriptors
  double ratio;     // distance / distance to the second-nearest target descriptor
};

struct MatchOptions {
  double maxRatio = 0.8;  // distinctiveness: nearest / second-nearest distance
  /// "Only matches with high confidence (small matching distance) are selected" (§4.3).
  double maxDistance = std::numeric_limits<double>::infinity();
  /// Which (query, target) pairs may match at all, e.g. keypoints at close scales; empty: all.
  std::function<bool(uint32_t query, uint32_t target)> admissible;
};

/// Lowe's distinctiveness test (the seed's [8]): a query keypoint matches its nearest target
/// descriptor when that is clearly nearer than the second nearest admissible one, ratio < maxRatio, and near,
/// distance <= maxDistance. (The seed's
/// sentence says "much greater"; the test it cites, and its purpose, "only distinctive
/// keypoints", need the nearest to be much smaller.) Brute force over all pairs: keypoint sets
/// are thousands, not millions. Deterministic: ties go to the lower target index.
std::vector<DescriptorMatch> matchDescriptors(const std::vector<std::vector<double>>& query,
                                              const std::vector<std::vector<double>>& target, const MatchOptions& options = {});

}  // namespace mscale::igss
