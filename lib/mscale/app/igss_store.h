// The IGSS part of the HDF5 store (DESIGN §4): /mesh/vertices, /mesh/faces, /igss/t,
// /igss/curvature (S x V), /igss/keypoints/{vertex, scale_index, t, response, radius},
// /igss/saliency; written by the CLI and by library callers alike.
#pragma once
#include <string>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/igss/pipeline.h"
#include "mscale/io/hdf5_store.h"

namespace mscale::app {

/// Writes the store atomically (a .part file renamed when complete).
void writeIgssStore(const std::string& path, const io::StoreInfo& info, const PointSet& mesh, const igss::IgssRun& run);

/// The per-vertex saliency of a store written by writeIgssStore; throws InputError naming the
/// file when it has none or when its vertex count is not `vertices`.
std::vector<double> readSaliency(const std::string& path, size_t vertices);

}  // namespace mscale::app
