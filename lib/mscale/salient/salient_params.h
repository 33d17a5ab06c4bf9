// SalientOptions: the parameters of `mscale salient` (seed 001 §3-§4; configs/salient.toml),
// their checks and their table (the command-line values, then [salient]).
#pragma once
#include <optional>
#include <string>

#include "mscale/core/config.h"
#include "mscale/salient/salient_features.h"
#include "mscale/salient/spin_image.h"
#include "mscale/salient/surface_descriptors.h"
#include "mscale/salient/viewpoints.h"
#include "mscale/volume/curvature_params.h"

namespace mscale::salient {

struct SalientOptions {
  volume::CurvatureOptions curvature;
  DescriptorOptions descriptors;
  FeatureOptions features;
  SpinImageOptions spin;
  size_t kMax = 8;             // classes tried by Pham's f(K)
  size_t viewpoints = 128;     // on the Fibonacci sphere
  int viewResolution = 256;    // depth buffer for visibility
  int renderResolution = 512;  // the rendered model in view_s.png, pixels square
  std::optional<UpAxis> up;    // the views' up; nullopt: autoUpAxis

  static constexpr const char* kTable = "salient";
  /// The keys of [salient], the only ones a --config file may set (radii, curvature,
  /// viewpoints and up are flags).
  static const char* configKeys();
  static Config loadConfig(const std::string& path);
  /// Defaults, overridden by the keys `c` sets; UsageError on a value no parameter takes.
  static SalientOptions fromConfig(const Config& c);
  /// "gaussian" or "principal" (--curvature); UsageError otherwise.
  static CurvatureFunction parseCurvatureFunction(const std::string& name);
  std::string curvatureFunctionName() const;
  /// UsageError, the CLI's message, unless the parameters can run.
  void validate() const;
  /// Every value used: radii, absolute, curvature and viewpoints, then the [salient] table, so
  /// that the text is a valid --config. descriptors.thresholdRatio as set: the caller resolves
  /// it for the mesh (thresholdRatioFor) to echo the value used.
  std::string toToml() const;
  bool operator==(const SalientOptions& o) const;
  bool operator!=(const SalientOptions& o) const { return !(*this == o); }
};

}  // namespace mscale::salient
