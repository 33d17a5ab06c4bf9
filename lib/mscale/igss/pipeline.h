// The whole `mscale igss` computation on a mesh: validate, flow, keypoints, saliency.
#pragma once
#include <string>

#include "mscale/igss/igss_params.h"
#include "mscale/igss/igss_store.h"

namespace mscale::igss {

/// `mesh` must carry faces; its connectivity is validated (SurfaceMesh, isolated vertices
/// ignored), and InputError names `source` and the face or vertex when it is not a manifold.
IgssRun runIgss(const PointSet& mesh, const std::string& source, const IgssOptions& options);

}  // namespace mscale::igss
