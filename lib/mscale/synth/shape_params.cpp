#include "mscale/synth/shape_params.h"

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::synth {

const char* ShapeParams::configKeys() {
  return "points,seed,noise,sampling,offset,radius,minor_radius,size,wavelengths,amplitudes,dimples,dimple_radius,"
         "dimple_depth,bump_amplitude,bump_frequency";
}

Config ShapeParams::loadConfig(const std::string& path) { return Config::load(path, kTable, configKeys()); }

Sampling ShapeParams::parseSampling(const std::string& name) {
  if (name == "uniform") return Sampling::Uniform;
  if (name == "jittered") return Sampling::Jittered;
  throw UsageError("--sampling must be uniform or jittered");
}

ShapeParams ShapeParams::fromConfig(const Config& c) {
  ShapeParams p;
  // Whole numbers below 2^53, where TOML's numbers (read as doubles) are exact.
  if (auto v = c.number("points"))
    p.points = c.checked("points", [&] { return uint64_t(wholeNumberIn(*v, 1, 1LL << 53, "-n must be positive")); });
  if (auto v = c.number("seed"))
    p.seed = c.checked("seed",
                       [&] { return uint64_t(wholeNumberIn(*v, 0, 1LL << 53, "seed must be a whole number >= 0")); });
  if (auto v = c.number("noise")) p.noise = *v;
  if (auto v = c.text("sampling")) p.sampling = parseSampling(*v);
  if (auto v = c.numbers("offset")) {
    if (v->size() != 3) throw UsageError("offset must be three numbers [x, y, z]");
    p.offset = {(*v)[0], (*v)[1], (*v)[2]};
  }
  if (auto v = c.number("radius")) p.radius = *v;
  if (auto v = c.number("minor_radius")) p.minorRadius = *v;
  if (auto v = c.number("size")) p.size = *v;
  if (auto v = c.numbers("wavelengths")) p.wavelengths = *v;
  if (auto v = c.numbers("amplitudes")) p.amplitudes = *v;
  if (auto v = c.number("dimples"))
    p.dimples = c.checked("dimples", [&] {
      return uint32_t(
          wholeNumberIn(*v, 0, 1LL << 31, "golfball needs --dimples > 0, --dimple-radius > 0, --dimple-depth >= 0"));
    });
  if (auto v = c.number("dimple_radius")) p.dimpleRadius = *v;
  if (auto v = c.number("dimple_depth")) p.dimpleDepth = *v;
  if (auto v = c.number("bump_amplitude")) p.bumpAmplitude = *v;
  if (auto v = c.number("bump_frequency")) p.bumpFrequency = *v;
  return p;
}

void ShapeParams::validate() const {
  const ShapeParams& p = *this;
  const std::string& s = p.shape;
  if (s != "plane-waves" && s != "sphere" && s != "torus" && s != "golfball" && s != "bumpy-sphere")
    throw UsageError("unknown shape '" + s + "' (plane-waves, sphere, torus, golfball, bumpy-sphere)");
  if (p.points == 0) throw UsageError("-n must be at least 1");
  if (!(p.noise >= 0)) throw UsageError("--noise must be >= 0");
  if (!(p.radius > 0)) throw UsageError("--radius must be > 0");
  if (s == "torus" && !(p.minorRadius > 0 && p.minorRadius < p.radius))
    throw UsageError("torus needs 0 < --minor-radius < --radius");
  if (s == "plane-waves") {
    if (p.wavelengths.size() != p.amplitudes.size() || p.wavelengths.empty())
      throw UsageError("plane-waves needs as many --amplitudes as --wavelengths");
    for (double l : p.wavelengths)
      if (!(l > 0)) throw UsageError("wavelengths must be > 0");
    if (!(p.size > 0)) throw UsageError("--size must be > 0");
  }
  if (s == "golfball" && (p.dimples == 0 || !(p.dimpleRadius > 0) || !(p.dimpleDepth >= 0)))
    throw UsageError("golfball needs --dimples > 0, --dimple-radius > 0, --dimple-depth >= 0");
}

namespace {
std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exactNumber(v[i]);
  return s + "]";
}
}  // namespace

std::string ShapeParams::toToml() const {
  return "# shape = " + shape + "\n[synth]\npoints = " + std::to_string(points) + "\nseed = " + std::to_string(seed) +
         "\nnoise = " + exactNumber(noise) + "\nsampling = \"" + (sampling == Sampling::Uniform ? "uniform" : "jittered") +
         "\"\noffset = " + list({offset[0], offset[1], offset[2]}) + "\nradius = " + exactNumber(radius) +
         "\nminor_radius = " + exactNumber(minorRadius) + "\nsize = " + exactNumber(size) + "\nwavelengths = " +
         list(wavelengths) + "\namplitudes = " + list(amplitudes) + "\ndimples = " + std::to_string(dimples) +
         "\ndimple_radius = " + exactNumber(dimpleRadius) + "\ndimple_depth = " + exactNumber(dimpleDepth) +
         "\nbump_amplitude = " + exactNumber(bumpAmplitude) + "\nbump_frequency = " + exactNumber(bumpFrequency) + "\n";
}

bool ShapeParams::operator==(const ShapeParams& o) const {
  return shape == o.shape && points == o.points && seed == o.seed && noise == o.noise && sampling == o.sampling &&
         offset == o.offset && radius == o.radius && minorRadius == o.minorRadius && size == o.size &&
         wavelengths == o.wavelengths && amplitudes == o.amplitudes && dimples == o.dimples &&
         dimpleRadius == o.dimpleRadius && dimpleDepth == o.dimpleDepth && bumpAmplitude == o.bumpAmplitude &&
         bumpFrequency == o.bumpFrequency;
}

}  // namespace mscale::synth
