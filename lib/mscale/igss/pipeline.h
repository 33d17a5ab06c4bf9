// The whole `mscale igss` computation on a mesh: validate, flow, keypoints, saliency.
#pragma once
#include <string>

#include <vector>

#include "mscale/igss/igss_params.h"

namespace mscale::igss {

struct IgssRun {
  ScaleSpace space;
  std::vector<Keypoint> keypoints;
  std::vector<double> saliency;
  std::string scheme;          // "implicit" or "explicit"
  size_t partitions = 1;
};

/// `mesh` must carry faces; its connectivity is validated (SurfaceMesh, isolated vertices
/// ignored), and InputError names `source` and the face or vertex when it is not a manifold.
/// Runs in `context`'s arena, polls its interrupter between flow steps and reports the steps to
/// its progress sink (the context is a parameter, not an option: core/run_context.h).
IgssRun runIgss(const RunContext& context, const PointSet& mesh, const std::string& source, const IgssOptions& options);

}  // namespace mscale::igss
