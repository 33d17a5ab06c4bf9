#include "mscale/multiscale/analyze_params.h"

#include <cmath>
#include <cstdlib>

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::multiscale {

ScaleBound ScaleBound::parse(const std::string& text, const std::string& what) {
  ScaleBound b;
  std::string v = text;
  b.spacings = !v.empty() && (v.back() == 'x' || v.back() == 'X');
  if (b.spacings) v.pop_back();
  char* end = nullptr;
  b.value = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(b.value > 0) || !std::isfinite(b.value))
    throw UsageError(what + " '" + text + "' must be a positive length or a multiple of the spacing such as 2x");
  return b;
}

std::string ScaleBound::text() const { return exactNumber(value) + (spacings ? "x" : ""); }

// k_max is the number of scales `mscale scales` searches (seed 002 §4.3): configs/analyze.toml
// has always listed it, so [analyze] still takes it; analyze itself does not use it.
const char* AnalyzeParams::configKeys() {
  return "scales,scale_min,scale_max,h_v,H_v,projection_tolerance,projection_max_iterations,"
         "projection_min_neighbours,keep_bits,k_max";
}

Config AnalyzeParams::loadConfig(const std::string& path) { return Config::load(path, kTable, configKeys()); }

size_t AnalyzeParams::checkedScales(double L) {
  return size_t(wholeNumberIn(L, 2, 200, "--scales must be an integer in [2, 200]"));
}

int AnalyzeParams::checkedKeepBits(double b) {
  return int(wholeNumberIn(b, 0, 22, "--keep-bits must be an integer in [0, 22] (0 keeps every bit)"));
}

AnalyzeParams AnalyzeParams::fromConfig(const Config& c) {
  AnalyzeParams p;
  if (auto v = c.number("scales")) p.scales = c.checked("scales", [&] { return checkedScales(*v); });
  if (auto v = c.text("scale_min")) p.scaleMin = c.checked("scale_min", [&] { return ScaleBound::parse(*v, "--scale-min"); });
  if (auto v = c.text("scale_max")) p.scaleMax = c.checked("scale_max", [&] { return ScaleBound::parse(*v, "--scale-max"); });
  if (auto v = c.number("h_v")) p.pertinence.hV = *v;
  if (auto v = c.number("H_v")) p.pertinence.HV = *v;
  if (auto v = c.number("projection_tolerance")) p.projection.tolerance = *v;
  if (auto v = c.number("projection_max_iterations"))
    p.projection.maxIterations = c.checked("projection_max_iterations", [&] {
      return unsigned(
          wholeNumberIn(*v, 1, 1000000, "projection_tolerance must be > 0 and projection_max_iterations >= 1"));
    });
  if (auto v = c.number("projection_min_neighbours")) p.projectionMinNeighbours = *v;
  if (auto v = c.number("keep_bits")) p.keepBits = c.checked("keep_bits", [&] { return checkedKeepBits(*v); });
  (void)c.number("k_max");  // type-checked only (see configKeys)
  return p;
}

void AnalyzeParams::validate() const {
  if (scales < 2 || scales > 200) throw UsageError("--scales must be an integer in [2, 200]");
  if (!(projectionMinNeighbours >= 0)) throw UsageError("projection_min_neighbours must be >= 0");
  (void)checkedKeepBits(keepBits);
  if (!(pertinence.hV > 0) || !(pertinence.HV > pertinence.hV)) throw UsageError("need 0 < h_v < H_v");
  if (!(projection.tolerance > 0) || projection.maxIterations < 1)
    throw UsageError("projection_tolerance must be > 0 and projection_max_iterations >= 1");
  for (const ScaleBound* b : {&scaleMin, &scaleMax})
    if (!(b->value > 0) || !std::isfinite(b->value))
      throw UsageError(std::string(b == &scaleMin ? "--scale-min" : "--scale-max") + " '" + b->text() +
                       "' must be a positive length or a multiple of the spacing such as 2x");
  if (scaleMin.spacings == scaleMax.spacings && !(scaleMin.value < scaleMax.value))
    throw UsageError("need 0 < --scale-min < --scale-max (got " +
                     std::string(scaleMin.spacings ? "multiples of the spacing " : "") + std::to_string(scaleMin.value) +
                     " and " + std::to_string(scaleMax.value) + ")");
  normals.validate();
}

std::string AnalyzeParams::toToml() const {
  return "[analyze]\nscales = " + std::to_string(scales) + "\nscale_min = \"" + scaleMin.text() + "\"\nscale_max = \"" +
         scaleMax.text() + "\"\nh_v = " + exactNumber(pertinence.hV) + "\nH_v = " + exactNumber(pertinence.HV) +
         "\nprojection_tolerance = " + exactNumber(projection.tolerance) +
         "\nprojection_max_iterations = " + std::to_string(projection.maxIterations) +
         "\nprojection_min_neighbours = " + exactNumber(projectionMinNeighbours) +
         "\nkeep_bits = " + std::to_string(keepBits) + "\n";
}

std::string AnalyzeParams::signature(double tmin, double tmax) const {
  // "v3": the pertinence rule of 2026-12-14 (Eq. 5 over minima); a journal of an older build is
  // not resumed into a new one.
  return "v3 L=" + std::to_string(scales) + " tmin=" + exactNumber(tmin) + " tmax=" + exactNumber(tmax) +
         " hV=" + exactNumber(pertinence.hV) + " HV=" + exactNumber(pertinence.HV) + " tol=" +
         exactNumber(projection.tolerance) + " iter=" + std::to_string(projection.maxIterations) +
         " sub=" + exactNumber(projectionMinNeighbours) + " accel=" + std::to_string(int(projection.accelerate)) +
         (keepBits ? " bits=" + std::to_string(keepBits) : std::string());
}

bool AnalyzeParams::operator==(const AnalyzeParams& o) const {
  return scales == o.scales && scaleMin == o.scaleMin && scaleMax == o.scaleMax && pertinence.hV == o.pertinence.hV &&
         pertinence.HV == o.pertinence.HV && projection.tolerance == o.projection.tolerance &&
         projection.maxIterations == o.projection.maxIterations && projection.reach == o.projection.reach &&
         projection.accelerate == o.projection.accelerate && projectionMinNeighbours == o.projectionMinNeighbours &&
         keepBits == o.keepBits && normals == o.normals;
}

}  // namespace mscale::multiscale
