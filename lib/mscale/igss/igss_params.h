// IgssOptions: the parameters of the intrinsic geometric scale space (seed 000 §2-§4.2;
// configs/igss.toml), their checks and their [igss] table.
#pragma once
#include <string>

#include "mscale/core/config.h"
#include "mscale/igss/keypoints.h"
#include "mscale/igss/scale_space.h"

namespace mscale::igss {

struct IgssOptions {
  ScaleSpaceOptions flow;
  KeypointOptions keypoints;

  static constexpr const char* kTable = "igss";
  static const char* configKeys();
  static Config loadConfig(const std::string& path);
  /// Defaults, overridden by the keys `c` sets; UsageError on a value no parameter takes.
  static IgssOptions fromConfig(const Config& c);
  /// "implicit" or "explicit" (--scheme); UsageError otherwise.
  static ricci::TimeScheme parseScheme(const std::string& name);
  std::string schemeName() const;
  /// UsageError, the CLI's message, unless the parameters can run.
  void validate() const;
  /// The [igss] table of these values, a valid --config.
  std::string toToml() const;
  bool operator==(const IgssOptions& o) const;
  bool operator!=(const IgssOptions& o) const { return !(*this == o); }
};

}  // namespace mscale::igss
