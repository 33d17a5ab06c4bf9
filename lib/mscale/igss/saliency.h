// The IGSS saliency map (seed 000 §4.1, Eq. 18 and 19): each keypoint spreads its strength
// |t Delta K| over its geodesic support U(v, t) (Eq. 16, on the input metric); a vertex takes
// the largest strength that reaches it, 0 where none does.
#pragma once
#include <vector>

#include "mscale/igss/keypoints.h"
#include "mscale/mesh/intrinsic_geometry.h"

namespace mscale::igss {

std::vector<double> saliencyMap(const mesh::IntrinsicGeometry& inputMetric, const std::vector<Keypoint>& keypoints);

}  // namespace mscale::igss
