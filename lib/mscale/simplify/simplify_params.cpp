#include "mscale/simplify/simplify_params.h"

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::simplify {

const char* SimplifyParams::configKeys() { return "faces,lambda"; }

Config SimplifyParams::loadConfig(const std::string& path) { return Config::load(path, kTable, configKeys()); }

SimplifyParams SimplifyParams::fromConfig(const Config& c) {
  SimplifyParams p;
  // faces = 0 in the file leaves the budget to --faces (configs/simplify.toml).
  if (auto v = c.number("faces"))
    p.faces = c.checked("faces", [&] { return size_t(wholeNumberIn(*v, 0, 1LL << 40, "--faces must be >= 4")); });
  if (auto v = c.number("lambda")) p.lambda = *v;
  return p;
}

void SimplifyParams::validate() const {
  if (faces == 0) throw UsageError("--faces F is required");
  if (faces < 4) throw UsageError("--faces must be >= 4");
  if (!(lambda >= 0)) throw UsageError("--lambda must be >= 0");
}

std::string SimplifyParams::toToml() const {
  return "[simplify]\nfaces = " + std::to_string(faces) + "\nlambda = " + exactNumber(lambda) + "\n";
}

}  // namespace mscale::simplify
