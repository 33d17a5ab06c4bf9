// PCA normal of a neighbourhood: the eigenvector of the smallest eigenvalue of the
// covariance, in a local frame at the query point (Hoppe et al. 1992, §3.2).
#pragma once
#include <cstdint>
#include <vector>

#include "mscale/spatial/kd_tree.h"

namespace mscale::fit {

/// Per-point status stored with every fit (DESIGN §2): kernels never throw.
enum class FitStatus : uint8_t {
  Stable = 0,     // the full neighbourhood was available
  Unstable = 1,   // fewer than the requested neighbours (at least 3): usable, less reliable
  Undefined = 2,  // fewer than 3 neighbours or a degenerate (collinear) neighbourhood: no normal
};

struct PcaNormal {
  float normal[3] = {0, 0, 0};
  float surfaceVariation = 0;  // lambda0 / (lambda0 + lambda1 + lambda2), Pauly et al. 2002
  FitStatus status = FitStatus::Undefined;
};

/// Normal of the points `nb` (indices into xyz) around q. Sums run over `nb` in its order
/// (the kd-tree's (distance, id) order) in double, on p - q, so that the result is the same
/// bits wherever the neighbourhood comes from and however far q is from the origin.
/// `wanted` is the neighbourhood size asked for (k, or 0 in radius mode: never Unstable).
PcaNormal pcaNormal(const double* xyz, const double q[3], const std::vector<spatial::Neighbor>& nb, size_t wanted);

}  // namespace mscale::fit
