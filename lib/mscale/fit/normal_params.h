// NormalParams: the parameters of normal estimation (Hoppe et al. 1992; configs/normals.toml),
// their checks, their [normals] table and the signature a resume journal checks.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "mscale/core/config.h"

namespace mscale::fit {

struct NormalParams {
  unsigned k = 16;          // neighbours (k-NN mode)
  double radius = 0;        // > 0: radius mode, absolute units
  /// k-NN mode: neighbours are the k nearest within maxRadius (absolute; 0 = maxRadiusSpacings
  /// times the spacing). This bound is the stage's support, so it sizes the engine's halos.
  double maxRadius = 0;
  double maxRadiusSpacings = 10;
  /// Orientation: toward `viewpoint` when given; otherwise MST propagation over cells of
  /// `cellSpacings` times the spacing (0 disables orientation).
  std::optional<std::array<double, 3>> viewpoint;
  double cellSpacings = 4;
  bool recompute = false;  // recompute normals the input already has

  static constexpr const char* kTable = "normals";
  /// The keys of [normals], the only ones a --config file may set.
  static const char* configKeys();
  /// Defaults, overridden by the keys `c` sets (read by loadConfig); UsageError on a value
  /// that is not a parameter's (k = 2.5), the CLI's message.
  static NormalParams fromConfig(const Config& c);
  /// The [normals] table of `path` (Config::load with configKeys()).
  static Config loadConfig(const std::string& path);
  /// k as a whole number in [3, 1000]: the conversion the CLI and the config share.
  static unsigned checkedK(double k);
  /// UsageError, the CLI's message, unless the parameters can run.
  void validate() const;
  /// The [normals] table of these values, a valid --config (no spacing or viewpoint comment).
  std::string toToml() const;
  /// What a resume journal must match, with the support the stage derived from the scan.
  std::string signature(double support) const;
  bool operator==(const NormalParams& o) const;
  bool operator!=(const NormalParams& o) const { return !(*this == o); }
};

}  // namespace mscale::fit
