// Synthetic scans with known ground truth: plane-waves, sphere, torus, golfball, bumpy-sphere.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/core/run_context.h"
#include "mscale/synth/shape_params.h"

namespace mscale::synth {

/// One sample: exact position on the (noiseless) surface plus noise, and the exact normal.
struct Sample {
  double p[3];
  float n[3];
};

/// Sample i of the shape: a pure function of (params, i), so any chunking gives the same
/// points. Throws UsageError for unknown shapes or invalid parameters.
Sample sampleAt(const ShapeParams& params, uint64_t i);
/// params.validate(), for the callers of before.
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
