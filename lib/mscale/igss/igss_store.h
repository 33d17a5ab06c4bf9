// The IGSS part of the HDF5 store (DESIGN §4): /mesh/vertices, /mesh/faces, /igss/t,
// /igss/curvature (S x V), /igss/keypoints/{vertex, scale_index, t, response, radius},
// /igss/saliency.
#pragma once
#include <string>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/igss/keypoints.h"
#include "mscale/io/hdf5_store.h"

namespace mscale::igss {

struct IgssRun {
  ScaleSpace space;
  std::vector<Keypoint> keypoints;
  std::vector<double> saliency;
  std::string scheme;          // "implicit" or "explicit"
  size_t partitions = 1;
};

/// Writes the store atomically (a .part file renamed when complete).
void writeIgssStore(const std::string& path, const io::StoreInfo& info, const PointSet& mesh, const IgssRun& run);

/// The per-vertex saliency of a store written by writeIgssStore; throws InputError naming the
/// file when it has none or when its vertex count is not `vertices`.
std::vector<double> readSaliency(const std::string& path, size_t vertices);

/// Quadric weights from a saliency map: W(v) = 1 + lambda S(v) / max S (seed 000 Eq. 20 uses
/// S(v) itself; where no keypoint's support reaches, S = 0 would zero the quadric and let
/// QSlim collapse those regions for free, so this project keeps plain QSlim's weight 1 there and
/// amplifies salient vertices by up to 1 + lambda; lambda = 100 after Lee et al. 2005).
std::vector<double> simplificationWeights(const std::vector<double>& saliency, double lambda = 100);

}  // namespace mscale::igss
