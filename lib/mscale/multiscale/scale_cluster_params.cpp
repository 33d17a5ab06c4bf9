#include "mscale/multiscale/scale_cluster_params.h"

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::multiscale {

const char* ScaleClusterParams::configKeys() { return "k_max,seed"; }

Config ScaleClusterParams::loadConfig(const std::string& path, const std::string& table) {
  return Config::load(path, table, configKeys());
}

ScaleClusterParams ScaleClusterParams::fromConfig(const Config& c) {
  ScaleClusterParams p;
  if (auto v = c.number("k_max"))
    p.kMax = c.checked("k_max", [&] { return int(wholeNumberIn(*v, 1, 20, "--k-max must be in [1, 20]")); });
  // A seed is a whole number below 2^53, where doubles (TOML's numbers as read) are exact.
  if (auto v = c.number("seed"))
    p.seed = c.checked("seed", [&] { return uint64_t(wholeNumberIn(*v, 0, 1LL << 53, "--seed must be >= 0")); });
  return p;
}

void ScaleClusterParams::validate() const {
  if (kMax < 1 || kMax > 20) throw UsageError("--k-max must be in [1, 20]");
}

std::string ScaleClusterParams::toToml() const {
  return "k_max = " + std::to_string(kMax) + "\nseed = " + std::to_string(seed) + "\n";
}

bool ScaleClusterParams::operator==(const ScaleClusterParams& o) const {
  return kMax == o.kMax && seed == o.seed && restarts == o.restarts && noStructure == o.noStructure &&
         logAxis == o.logAxis && negligibleMass == o.negligibleMass && degenerate == o.degenerate;
}

}  // namespace mscale::multiscale
