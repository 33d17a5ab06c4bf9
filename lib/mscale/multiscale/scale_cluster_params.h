// ScaleClusterParams: the parameters of the pertinent-scale clustering (seed 002 §4.3;
// configs/scales.toml), their checks and their table lines.
#pragma once
#include <cstdint>
#include <string>

#include "mscale/core/config.h"

namespace mscale::multiscale {

struct ScaleClusterParams {
  int kMax = 7;               // seed 002 §4.3
  uint64_t seed = 1;          // k-means++ draws: the same seed, the same result
  int restarts = 10;          // k-means++ runs per k; the lowest s_k is kept
  double noStructure = 0.85;  // Pham et al.: f(k) < 0.85 marks cluster structure
  /// Cluster log t_l rather than t_l (an mscale choice; seed 002 Eq. 7 writes t_l): the levels
  /// are spread logarithmically and features sit at scale ratios, so on the linear axis the
  /// fine features crowd together near 0 and merge (three plane waves at ratios of 3 give
  /// k = 2 linear, k = 3 logarithmic). Centres are then weighted geometric means.
  bool logAxis = true;
  /// Total beta at or below which the region has no pertinent structure (k = 0). Pertinence is
  /// dimensionless and a pair weighs at most H_V, so clusterRegion sets 1e-9 per region point:
  /// a noiseless sphere, whose nu is rounding noise, sums to about 1e-17 per point.
  double negligibleMass = 0;
  /// s_k at or below degenerate x s_1 is no distortion left to reduce: every weighted level is
  /// (to rounding) a centre of its own, and alpha_k = s_k / s_{k-1} measures rounding, not
  /// structure. k is searched only up to the last k with s_k above it.
  double degenerate = 1e-9;

  /// The keys a --config file may set: k_max and seed, in [scales] or [edit] (the bands edit
  /// detects are those `mscale scales` finds).
  static const char* configKeys();
  static Config loadConfig(const std::string& path, const std::string& table);
  /// Defaults, overridden by the keys `c` sets; UsageError on a value no parameter takes.
  static ScaleClusterParams fromConfig(const Config& c);
  /// UsageError, the CLI's message, unless the parameters can run.
  void validate() const;
  /// The k_max and seed lines of a [scales] or [edit] table.
  std::string toToml() const;
  bool operator==(const ScaleClusterParams& o) const;
  bool operator!=(const ScaleClusterParams& o) const { return !(*this == o); }
};

}  // namespace mscale::multiscale
