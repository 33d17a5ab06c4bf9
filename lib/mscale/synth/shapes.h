// Synthetic scans with known ground truth: plane-waves, sphere, torus, golfball, bumpy-sphere.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/core/run_context.h"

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
};

/// One sample: exact position on the (noiseless) surface plus noise, and the exact normal.
struct Sample {
  double p[3];
  float n[3];
};

/// Sample i of the shape: a pure function of (params, i), so any chunking gives the same
/// points. Throws UsageError for unknown shapes or invalid parameters.
Sample sampleAt(const ShapeParams& params, uint64_t i);
void validate(const ShapeParams& params);
/// The noiseless sample of a radial shape (sphere, golfball, bumpy-sphere) in unit direction
/// w: position r(w) w and exact normal, proportional to w - grad_T r / r.
Sample radialSampleAt(const ShapeParams& params, const std::array<double, 3>& w);

/// The dimple centres of a golfball (unit directions), for tests and truth files.
std::vector<std::array<double, 3>> dimpleCentres(const ShapeParams& params);

/// The ground truth as a JSON object (shape, parameters, counts), for the sidecar file.
std::string truthJson(const ShapeParams& params);

/// Writes params.points samples to `path` (.ply .pcd .las .xyz) chunk by chunk, holding at
/// most one chunk in memory, and the truth to `path + ".json"`. Output is atomic. Runs in
/// `context`'s arena, polls its interrupter per chunk and reports to its progress sink (a
/// parameter, not an option: core/run_context.h).
void writeSynthetic(const RunContext& context, const ShapeParams& params, const std::string& path);

}  // namespace mscale::synth
