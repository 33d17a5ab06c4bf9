// CurvatureOptions: the parameters of integral-invariant curvature (seed 001 §3.1, §4.3;
// configs/curvature.toml), their checks and their [curvature] table.
#pragma once
#include <string>
#include <vector>

#include "mscale/core/config.h"

namespace mscale::volume {

struct CurvatureOptions {
  std::vector<double> radii = {0.03, 0.1};  // seed 001 §4.3
  /// true: radii in the unit box, the model scaled so that its largest bounding-box side spans
  /// [-1, 1] (seed 001 §4.3); false: radii in the input's units.
  bool normalisedRadii = true;
  /// The lattice spacing is h = r / voxelsPerRadius. On a sphere at r = R/5 the rms error of
  /// k1, k2 is 10.5%, 2.5%, 0.63% of 1/R at 8, 16, 32 (tests/volume: about h^2); 32 keeps
  /// every vertex within 2%.
  double voxelsPerRadius = 32;
  /// Columns (default), or OpenVDB's level set with voxel sums (closed meshes only; O((r/h)^3)
  /// per ball: a cross-check, see vdb_solid.h).
  enum class Engine { Columns, OpenVdb } engine = Engine::Columns;

  static constexpr const char* kTable = "curvature";
  static const char* configKeys();
  static Config loadConfig(const std::string& path);
  /// Defaults, overridden by the keys `c` sets; UsageError on a value no parameter takes.
  static CurvatureOptions fromConfig(const Config& c);
  /// "columns" or "vdb" (--engine); UsageError otherwise.
  static Engine parseEngine(const std::string& name);
  std::string engineName() const { return engine == Engine::OpenVdb ? "vdb" : "columns"; }
  /// UsageError, the CLI's message, unless the parameters can run (radii past the unit box are
  /// refused later, by integralInvariantCurvature, which knows the model).
  void validate() const;
  /// The [curvature] table of these values, a valid --config.
  std::string toToml() const;
  bool operator==(const CurvatureOptions& o) const;
  bool operator!=(const CurvatureOptions& o) const { return !(*this == o); }
};

/// The radii as a TOML array, each the shortest text that reads back to it: "[0.03,0.1]".
std::string radiiToml(const std::vector<double>& radii);

}  // namespace mscale::volume
