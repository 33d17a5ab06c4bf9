// `mscale scales`: the pertinent scales of a region of an analyze output (seed 002 §4.3).
#pragma once
#include <string>
#include <vector>

#include "mscale/multiscale/region.h"
#include "mscale/multiscale/scale_clusters.h"

namespace mscale::multiscale {

/// What `scales` and `edit` need of an analyze output, checked on open (InputError otherwise).
struct Analysis {
  std::string path;
  std::vector<double> t;          // /scales/t
  double spacing = 0;             // the spacing analyze estimated (/scales/t attribute)
  std::vector<double> positions;  // /points/position, N x 3
  size_t points() const { return positions.size() / 3; }
};
Analysis openAnalysis(const std::string& path);

struct RegionScales {
  std::string region;
  size_t regionPoints = 0;
  double maxMatchDistance = 0;  // ply regions
  std::vector<double> beta;     // Eq. 6: beta_l summed over the region, per level
  ScaleClusters clusters;
  double seconds = 0;           // accumulation and clustering, without reading the file
};

/// Eq. 6 over the region's members (sorted), reading /pertinence/beta in row blocks.
std::vector<double> accumulatePertinence(const std::string& path, const std::vector<uint32_t>& members, size_t levels);

RegionScales regionScales(const Analysis& a, const Region& roi, const ScaleClusterParams& params);

/// The JSON report: k, scales (c_1 > ... > c_k, absolute), scales_in_spacing, bands ([first,
/// last] level pairs, b_0 first; null for an empty band), beta, s and alpha (indexed by k from
/// k = 1), and t, spacing, pham, cluster, region, region_points.
std::string scalesJson(const Analysis& a, const RegionScales& r);

/// The bands of a JSON report written by scalesJson (or any JSON object with a "bands" list of
/// [first, last] pairs or nulls). InputError naming the file otherwise.
std::vector<LevelRange> readBandsJson(const std::string& path);

/// Figure like seed 002 Figure 6: beta_l over the scales coloured by cluster with the centres
/// marked, and alpha_k against k. SVG (.svg) or PNG (.png) by the extension.
void writeScalesFigure(const std::string& path, const Analysis& a, const RegionScales& r);

}  // namespace mscale::multiscale
