#include "mscale/volume/curvature_params.h"

#include <cmath>

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::volume {

const char* CurvatureOptions::configKeys() { return "radii,absolute,voxels_per_radius,engine"; }

Config CurvatureOptions::loadConfig(const std::string& path) { return Config::load(path, kTable, configKeys()); }

CurvatureOptions::Engine CurvatureOptions::parseEngine(const std::string& name) {
  if (name == "columns") return Engine::Columns;
  if (name == "vdb") return Engine::OpenVdb;
  throw UsageError("--engine must be columns or vdb");
}

CurvatureOptions CurvatureOptions::fromConfig(const Config& c) {
  CurvatureOptions o;
  if (auto v = c.numbers("radii")) o.radii = *v;
  if (auto v = c.boolean("absolute")) o.normalisedRadii = !*v;
  if (auto v = c.number("voxels_per_radius")) o.voxelsPerRadius = *v;
  if (auto v = c.text("engine")) o.engine = parseEngine(*v);
  return o;
}

void CurvatureOptions::validate() const {
  if (radii.empty()) throw UsageError("--radii: give at least one radius");
  for (double r : radii)
    if (!(r > 0) || !std::isfinite(r)) throw UsageError("--radii must be > 0 and finite (got " + shortestNumber(r) + ")");
  if (!(voxelsPerRadius >= 2 && voxelsPerRadius <= 256)) throw UsageError("--voxels-per-radius must be in [2, 256]");
}

std::string radiiToml(const std::vector<double>& radii) {
  std::string s = "[";
  for (size_t i = 0; i < radii.size(); ++i) s += (i ? "," : "") + shortestNumber(radii[i]);
  return s + "]";
}

std::string CurvatureOptions::toToml() const {
  return "[curvature]\nradii = " + radiiToml(radii) + "\nabsolute = " + (normalisedRadii ? "false" : "true") +
         "\nvoxels_per_radius = " + exactNumber(voxelsPerRadius) + "\nengine = \"" + engineName() + "\"\n";
}

bool CurvatureOptions::operator==(const CurvatureOptions& o) const {
  return radii == o.radii && normalisedRadii == o.normalisedRadii && voxelsPerRadius == o.voxelsPerRadius &&
         engine == o.engine;
}

}  // namespace mscale::volume
