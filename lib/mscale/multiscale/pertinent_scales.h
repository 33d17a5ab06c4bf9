// `mscale scales`: the pertinent scales of a region of an analyze output (seed 002 §4.3).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "mscale/multiscale/region.h"
#include "mscale/multiscale/scale_clusters.h"

namespace mscale::multiscale {

/// What `scales` and `edit` need of an analyze output (app::openAnalysis reads and checks it).
struct Analysis {
  std::string path;               // the store; its name titles figures and messages
  std::vector<double> t;          // /scales/t
  double spacing = 0;             // the spacing analyze estimated (/scales/t attribute)
  std::string units = "input units";  // /scales/t's units attribute
  std::vector<double> positions;  // /points/position, N x 3
  size_t points() const { return positions.size() / 3; }
};

struct RegionScales {
  std::string region;
  size_t regionPoints = 0;
  double maxMatchDistance = 0;  // ply regions
  std::vector<uint32_t> members;  // the region's point indices, sorted
  std::vector<double> beta;     // Eq. 6: beta_l summed over the region, per level
  ScaleClusters clusters;
  double seconds = 0;           // accumulation and clustering, without reading the file
};

/// The median of a per-level value over a set of rows, at each of L levels, NaN values left out
/// (NaN where a level has none); the mean of the two middle values for an even count. Exact, in
/// two passes: the first counts the values per level in 65536 bins of their top 16 bits, the
/// second keeps only the values of the one or two bins holding the middle ranks. Memory is L x
/// 65536 counts plus those values: bounded by the levels unless most values share their top 16
/// bits (a constant nu keeps them all). `rows` is called twice, and each call must visit the same
/// rows (L floats each) in the same order.
using RowVisitor = std::function<void(const float* row)>;
using RowPasses = std::function<void(const RowVisitor& visit)>;
std::vector<double> levelMedians(size_t levels, const RowPasses& rows);

/// Eq. 6 from beta in memory (N x L, row-major), summed over the members (sorted) in the order
/// the file version sums them: the same bits.
std::vector<double> accumulatePertinence(const float* beta, size_t L, const std::vector<uint32_t>& members);
/// The pertinent scales (Eq. 7-8) of a region's members (sorted) and their summed beta; what
/// app::regionScales does after reading, and what callers that hold the arrays call (Python).
RegionScales clusterRegion(const std::vector<double>& t, std::vector<uint32_t> members, std::vector<double> beta,
                           const ScaleClusterParams& params);

/// The JSON report: k, scales (c_1 > ... > c_k, absolute), scales_in_spacing, bands ([first,
/// last] level pairs, b_0 first; null for an empty band), beta, s and alpha (indexed by k from
/// k = 1), and t, spacing, pham, cluster, region, region_points.
std::string scalesJson(const Analysis& a, const RegionScales& r);

/// The bands of a JSON report written by scalesJson (or any JSON object with a "bands" list of
/// [first, last] pairs or nulls). InputError naming the file otherwise.
std::vector<LevelRange> readBandsJson(const std::string& path);

/// The figure of seed 002 Fig. 4 to 6: beta_l against t on a log axis (t / spacing on top),
/// bars coloured by cluster, the region's median nu on a right axis, the bands b_0..b_k shaded
/// with their edges, each pertinent scale c_j marked and labelled, a title naming the region
/// and k; below, alpha_k against k with Pham's no-structure threshold and the chosen k. 880 x
/// 690 (points; PNG pixels). PNG, SVG or PDF by the extension (plot::Figure::save); UsageError
/// for another one. `nu`: the region's median nu per level (levelMedians).
void writeScalesFigure(const std::string& path, const Analysis& a, const RegionScales& r, const std::vector<double>& nu);

}  // namespace mscale::multiscale
