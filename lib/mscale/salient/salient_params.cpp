#include "mscale/salient/salient_params.h"

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::salient {

const char* SalientOptions::configKeys() {
  return "w_curvature,w_variance,w_size,size_radii,max_salient,min_gain,concave_factor,top_fraction,min_grade,"
         "threshold_ratio,max_extent_radii,spin_width,k_max,voxels_per_radius,view_resolution,render_resolution";
}

Config SalientOptions::loadConfig(const std::string& path) { return Config::load(path, kTable, configKeys()); }

CurvatureFunction SalientOptions::parseCurvatureFunction(const std::string& name) {
  if (name == "gaussian") return CurvatureFunction::AbsGaussian;
  if (name == "principal") return CurvatureFunction::MaxAbsPrincipal;
  throw UsageError("--curvature must be gaussian or principal");
}

std::string SalientOptions::curvatureFunctionName() const {
  return descriptors.curvature == CurvatureFunction::AbsGaussian ? "gaussian" : "principal";
}

namespace {
const char* kResolutions = "view_resolution and render_resolution must be in [16, 4096]";
}

SalientOptions SalientOptions::fromConfig(const Config& c) {
  SalientOptions o;
  auto num = [&](const char* key, double& into) {
    if (auto v = c.number(key)) into = *v;
  };
  num("w_curvature", o.features.wCurvature);
  num("w_variance", o.features.wVariance);
  num("w_size", o.features.wSize);
  num("size_radii", o.features.sizeRadii);
  num("min_gain", o.features.minGain);
  num("concave_factor", o.features.concaveFactor);
  num("top_fraction", o.features.topFraction);
  num("min_grade", o.features.minGrade);
  num("threshold_ratio", o.descriptors.thresholdRatio);
  num("max_extent_radii", o.descriptors.maxExtentRadii);
  num("voxels_per_radius", o.curvature.voxelsPerRadius);
  // Whole numbers: a fraction or a negative count is refused rather than cut or wrapped.
  if (auto v = c.number("max_salient"))
    o.features.maxSalient =
        c.checked("max_salient", [&] { return size_t(wholeNumberIn(*v, 1, 1LL << 40, "max_salient must be >= 1")); });
  if (auto v = c.number("spin_width"))
    o.spin.width =
        c.checked("spin_width", [&] { return size_t(wholeNumberIn(*v, 2, 256, "spin_width must be in [2, 256]")); });
  if (auto v = c.number("k_max"))
    o.kMax = c.checked("k_max", [&] { return size_t(wholeNumberIn(*v, 1, 64, "k_max must be in [1, 64]")); });
  if (auto v = c.number("view_resolution"))
    o.viewResolution = c.checked("view_resolution", [&] { return int(wholeNumberIn(*v, 16, 4096, kResolutions)); });
  if (auto v = c.number("render_resolution"))
    o.renderResolution = c.checked("render_resolution", [&] { return int(wholeNumberIn(*v, 16, 4096, kResolutions)); });
  return o;
}

void SalientOptions::validate() const {
  if (features.maxSalient < 1) throw UsageError("max_salient must be >= 1");
  if (!(features.sizeRadii > 0)) throw UsageError("size_radii must be > 0");
  if (!(features.topFraction > 0 && features.topFraction <= 1)) throw UsageError("top_fraction must be in (0, 1]");
  if (spin.width < 2 || spin.width > 256) throw UsageError("spin_width must be in [2, 256]");
  if (kMax < 1 || kMax > 64) throw UsageError("k_max must be in [1, 64]");
  if (viewResolution < 16 || viewResolution > 4096 || renderResolution < 16 || renderResolution > 4096)
    throw UsageError(kResolutions);
  if (!(curvature.voxelsPerRadius >= 2 && curvature.voxelsPerRadius <= 256))
    throw UsageError("voxels_per_radius must be in [2, 256]");
  if (viewpoints < 1 || viewpoints > 100000) throw UsageError("--viewpoints must be in [1, 100000]");
  curvature.validate();
}

std::string SalientOptions::toToml() const {
  const auto& f = features;
  return "radii = " + volume::radiiToml(curvature.radii) + "\nabsolute = " +
         (curvature.normalisedRadii ? "false" : "true") + "\ncurvature = \"" + curvatureFunctionName() +
         "\"\nviewpoints = " + std::to_string(viewpoints) + "\n\n[salient]\n" + "w_curvature = " +
         exactNumber(f.wCurvature) + "\nw_variance = " + exactNumber(f.wVariance) + "\nw_size = " +
         exactNumber(f.wSize) + "\nsize_radii = " + exactNumber(f.sizeRadii) + "\nmin_gain = " +
         exactNumber(f.minGain) + "\nconcave_factor = " + exactNumber(f.concaveFactor) + "\ntop_fraction = " +
         exactNumber(f.topFraction) + "\nmax_salient = " + std::to_string(f.maxSalient) + "\nmin_grade = " +
         exactNumber(f.minGrade) + "\nthreshold_ratio = " + exactNumber(descriptors.thresholdRatio) +
         "\nmax_extent_radii = " + exactNumber(descriptors.maxExtentRadii) + "\nspin_width = " +
         std::to_string(spin.width) + "\nk_max = " + std::to_string(kMax) + "\nvoxels_per_radius = " +
         exactNumber(curvature.voxelsPerRadius) + "\nview_resolution = " + std::to_string(viewResolution) +
         "\nrender_resolution = " + std::to_string(renderResolution) + "\n";
}

bool SalientOptions::operator==(const SalientOptions& o) const {
  const auto &f = features, &g = o.features;
  const bool sameUp = up.has_value() == o.up.has_value() && (!up || (up->axis == o.up->axis && up->sign == o.up->sign));
  return curvature == o.curvature && descriptors.curvature == o.descriptors.curvature &&
         descriptors.thresholdRatio == o.descriptors.thresholdRatio &&
         descriptors.maxExtentRadii == o.descriptors.maxExtentRadii && descriptors.signedError == o.descriptors.signedError &&
         f.wCurvature == g.wCurvature && f.wVariance == g.wVariance && f.wSize == g.wSize && f.sizeRadii == g.sizeRadii &&
         f.minGain == g.minGain && f.concaveFactor == g.concaveFactor && f.topFraction == g.topFraction &&
         f.minGrade == g.minGrade && f.maxSalient == g.maxSalient && spin.width == o.spin.width && kMax == o.kMax &&
         viewpoints == o.viewpoints && viewResolution == o.viewResolution && renderResolution == o.renderResolution &&
         sameUp;
}

}  // namespace mscale::salient
