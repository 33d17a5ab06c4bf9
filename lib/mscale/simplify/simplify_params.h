// SimplifyParams: the parameters of saliency-guided simplification (seed 000 §4.1, Eq. 20;
// configs/simplify.toml), their checks and their [simplify] table.
#pragma once
#include <cstddef>
#include <string>

#include "mscale/core/config.h"

namespace mscale::simplify {

struct SimplifyParams {
  size_t faces = 0;     // face budget; 0: not set (required)
  double lambda = 100;  // saliency amplification: W(v) = 1 + lambda S(v) / max S (seed 000 Eq. 20)

  static constexpr const char* kTable = "simplify";
  static const char* configKeys();
  static Config loadConfig(const std::string& path);
  /// Defaults, overridden by the keys `c` sets; UsageError on a value no parameter takes.
  static SimplifyParams fromConfig(const Config& c);
  /// UsageError, the CLI's message, unless the parameters can run.
  void validate() const;
  /// The [simplify] table of these values, a valid --config.
  std::string toToml() const;
  bool operator==(const SimplifyParams& o) const { return faces == o.faces && lambda == o.lambda; }
  bool operator!=(const SimplifyParams& o) const { return !(*this == o); }
};

}  // namespace mscale::simplify
