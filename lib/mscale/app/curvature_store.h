// The HDF5 output of `mscale curvature` (DESIGN §4): /mesh/{vertices, faces} and /curvature/*.
#pragma once
#include <string>

#include "mscale/core/point_set.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/volume/curvature.h"

namespace mscale::app {

/// /curvature/radii (R, absolute), /curvature/{k1, k2, mean, gaussian} (V x R float32),
/// /curvature/{dir1, dir2, normal} (V x R x 3 float32), /curvature/status (V x R uint8, 0 = ok,
/// 1 = the ball misses the solid, 2 = the ball lies inside it, 3 = it reaches past an open
/// mesh's boundary). Written under a temporary name
/// and committed: an interrupted run leaves no file that looks complete.
void writeCurvatureStore(const std::string& path, const io::StoreInfo& info, const PointSet& mesh,
                         const volume::CurvatureField& field);

}  // namespace mscale::app
