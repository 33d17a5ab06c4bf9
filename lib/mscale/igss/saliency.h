// The IGSS saliency map (seed 000 §4.1, Eq. 18 and 19): each keypoint spreads its strength
// |t Delta K| over its geodesic support U(v, t) (Eq. 16, on the input metric); a vertex takes
// the largest strength that reaches it, 0 where none does.
#pragma once
#include <vector>

#include "mscale/igss/keypoints.h"
#include "mscale/mesh/intrinsic_geometry.h"

namespace mscale::igss {

std::vector<double> saliencyMap(const mesh::IntrinsicGeometry& inputMetric, const std::vector<Keypoint>& keypoints);

/// Quadric weights from a saliency map: W(v) = 1 + lambda S(v) / max S (seed 000 Eq. 20 uses
/// S(v) itself; where no keypoint's support reaches, S = 0 would zero the quadric and let
/// QSlim collapse those regions for free, so this project keeps plain QSlim's weight 1 there and
/// amplifies salient vertices by up to 1 + lambda; lambda = 100 after Lee et al. 2005).
std::vector<double> simplificationWeights(const std::vector<double>& saliency, double lambda = 100);

}  // namespace mscale::igss
