// ShapeParams: the parameters of a synthetic scan (configs/synth.toml), their checks and their
// [synth] table.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/core/config.h"

namespace mscale::synth {

enum class Sampling { Uniform, Jittered };

struct ShapeParams {
  std::string shape = "sphere";  // plane-waves | sphere | torus | golfball | bumpy-sphere
  uint64_t points = 100000;
  uint64_t seed = 1;
  double noise = 0;  // standard deviation of a Gaussian offset along the exact normal
  Sampling sampling = Sampling::Uniform;
  std::array<double, 3> offset{0, 0, 0};  // translation applied last (e.g. UTM-like tests)
  // sphere, golfball, bumpy-sphere: radius; torus: major radius
  double radius = 1.0;
  double minorRadius = 0.3;  // torus
  // plane-waves: z = sum_j a_j sin(2 pi x / lambda_j) over [0,size]^2
  double size = 1.0;
  std::vector<double> wavelengths{0.05, 0.25};
  std::vector<double> amplitudes{0.004, 0.02};
  // golfball: dimples centred on a Fibonacci lattice, depth profile d (1 - (s/rd)^2)^2 in
  // geodesic distance s
  uint32_t dimples = 300;
  double dimpleRadius = 0.08;
  double dimpleDepth = 0.01;
  // bumpy-sphere: r = R (1 + a sin(f x) sin(f y) sin(f z)) for unit direction (x, y, z)
  double bumpAmplitude = 0.05;
  double bumpFrequency = 6.0;

  static constexpr const char* kTable = "synth";
  /// The keys of [synth]: every parameter but the shape, which the command line names.
  static const char* configKeys();
  static Config loadConfig(const std::string& path);
  /// Defaults, overridden by the keys `c` sets; UsageError on a value no parameter takes.
  static ShapeParams fromConfig(const Config& c);
  /// "uniform" or "jittered" (--sampling); UsageError otherwise.
  static Sampling parseSampling(const std::string& name);
  /// UsageError, the CLI's message, for unknown shapes or invalid parameters.
  void validate() const;
  /// The [synth] table of these values (the shape as a comment), a valid --config.
  std::string toToml() const;
  bool operator==(const ShapeParams& o) const;
  bool operator!=(const ShapeParams& o) const { return !(*this == o); }
};

}  // namespace mscale::synth
