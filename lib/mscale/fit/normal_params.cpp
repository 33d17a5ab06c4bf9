#include "mscale/fit/normal_params.h"

#include <cmath>
#include <cstdio>

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::fit {

const char* NormalParams::configKeys() { return "k,radius,max_radius,max_radius_spacings,orient_cell,recompute"; }

Config NormalParams::loadConfig(const std::string& path) { return Config::load(path, kTable, configKeys()); }

unsigned NormalParams::checkedK(double k) {
  return unsigned(wholeNumberIn(k, 3, 1000, "k must be an integer between 3 and 1000"));
}

NormalParams NormalParams::fromConfig(const Config& c) {
  NormalParams p;
  if (auto v = c.number("k")) p.k = c.checked("k", [&] { return checkedK(*v); });
  if (auto v = c.number("radius")) p.radius = *v;
  // max_radius = 0 is the default, max_radius_spacings x the spacing (configs/normals.toml).
  if (auto v = c.number("max_radius")) p.maxRadius = *v;
  if (auto v = c.number("max_radius_spacings")) p.maxRadiusSpacings = *v;
  if (auto v = c.number("orient_cell")) p.cellSpacings = *v;
  if (auto v = c.boolean("recompute")) p.recompute = *v;
  return p;
}

void NormalParams::validate() const {
  if (k < 3 || k > 1000) throw UsageError("k must be an integer between 3 and 1000");
  if (!(radius >= 0)) throw UsageError("--radius must be > 0");
  if (!(maxRadius >= 0)) throw UsageError("max_radius must be >= 0 (0: max_radius_spacings x the spacing)");
  if (radius > 0 && maxRadius > 0) throw UsageError("--radius and --max-radius exclude each other");
  if (!(maxRadiusSpacings > 0)) throw UsageError("max_radius_spacings must be > 0");
  if (!(cellSpacings >= 0)) throw UsageError("--orient-cell must be >= 0");
  if (viewpoint)
    for (double c : *viewpoint)
      if (!std::isfinite(c)) throw UsageError("--viewpoint must be three finite numbers");
}

std::string NormalParams::toToml() const {
  return "[normals]\nk = " + std::to_string(k) + "\nradius = " + exactNumber(radius) + "\nmax_radius = " +
         exactNumber(maxRadius) + "\nmax_radius_spacings = " + exactNumber(maxRadiusSpacings) +
         "\norient_cell = " + exactNumber(cellSpacings) + "\nrecompute = " + (recompute ? "true" : "false") + "\n";
}

std::string NormalParams::signature(double support) const {
  // std::to_string (six decimals) for the viewpoint: the journals written so far say it so.
  const std::string view = viewpoint ? std::to_string((*viewpoint)[0]) + "," + std::to_string((*viewpoint)[1]) + "," +
                                           std::to_string((*viewpoint)[2])
                                     : "none";
  return "k=" + std::to_string(k) + " radius=" + exactNumber(radius) + " support=" + exactNumber(support) +
         " viewpoint=" + view;
}

bool NormalParams::operator==(const NormalParams& o) const {
  return k == o.k && radius == o.radius && maxRadius == o.maxRadius && maxRadiusSpacings == o.maxRadiusSpacings &&
         viewpoint == o.viewpoint && cellSpacings == o.cellSpacings && recompute == o.recompute;
}

}  // namespace mscale::fit
