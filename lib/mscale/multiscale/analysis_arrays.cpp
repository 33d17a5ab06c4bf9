#include "mscale/multiscale/analysis_arrays.h"

namespace mscale::multiscale {

void AnalysisArrays::resize(size_t n, size_t L) {
  points.positions.resize(3 * n);
  points.normals.resize(3 * n);
  base.resize(3 * n);
  displacement.resize(3 * n * L);
  eta.resize(3 * n * L);
  for (auto* f : {&tau, &kappa, &variation, &beta}) f->resize(n * L);
  status.resize(n * L);
}

}  // namespace mscale::multiscale
