// AnalyzeParams: the parameters of `mscale analyze` (seed 002 §3-§4.2, §6; configs/analyze.toml),
// their checks, their [analyze] table and the signature a resume journal checks.
#pragma once
#include <string>

#include "mscale/core/config.h"
#include "mscale/fit/normal_params.h"
#include "mscale/multiscale/pertinence.h"
#include "mscale/multiscale/projection.h"

namespace mscale::multiscale {

/// A scale bound: absolute units, or a multiple of the average spacing.
struct ScaleBound {
  double value = 0;
  bool spacings = true;
  double resolve(double spacing) const { return spacings ? value * spacing : value; }
  /// "2x" = 2 times the spacing, "0.01" = absolute units; UsageError naming `what` otherwise.
  static ScaleBound parse(const std::string& text, const std::string& what);
  /// The text parse() reads back to this bound ("2x", "0.012345678901234567").
  std::string text() const;
  bool operator==(const ScaleBound& o) const { return value == o.value && spacings == o.spacings; }
};

struct AnalyzeParams {
  size_t scales = 30;                 // seed 002 §6: 10 to 30 levels
  ScaleBound scaleMin{2, true};       // seed 002 §6: 2x the spacing
  ScaleBound scaleMax{30, true};      // ... to 30x
  PertinenceParams pertinence;
  ProjectionParams projection;
  /// Opt-in decomposition speed-up (0, the default, is the exact procedure): the projection
  /// at scale t fits on a deterministic subsample of the points (kept when a hash of the id is
  /// 0 modulo 4^j), with the largest j <= 4 that still leaves about this many neighbours within
  /// t (pi t^2 / spacing^2 / 4^j). It changes the coarse levels by more than 1e-2 t at the 99th
  /// percentile on real scans (README, "Speed-up at coarse scales"), and a per-point check
  /// against the fit on all points, which bounds that, cost more than the exact procedure.
  double projectionMinNeighbours = 0;
  /// Opt-in smaller store (0, the default, keeps every bit): the float32 fields of the store
  /// (displacements, tau, kappa, eta, nu, beta) are rounded to this many mantissa bits
  /// (BitRound, core/bit_round.h), each within a relative 2^-(keepBits + 1) of its full value.
  /// The base P^0 is accumulated from the rounded displacements, so the identity edit still
  /// rebuilds the input. 1 to 22; 23 would change nothing.
  int keepBits = 0;
  fit::NormalParams normals;          // for inputs without normals

  static constexpr const char* kTable = "analyze";
  /// The keys of [analyze], the only ones a --config file may set.
  static const char* configKeys();
  static Config loadConfig(const std::string& path);
  /// Defaults, overridden by the keys `c` sets; UsageError on a value no parameter takes.
  static AnalyzeParams fromConfig(const Config& c);
  /// --scales as a whole number in [2, 200], for the CLI and the config alike.
  static size_t checkedScales(double L);
  /// keep_bits / --keep-bits as a whole number in [0, 22].
  static int checkedKeepBits(double b);
  /// UsageError, the CLI's message, unless the parameters can run. Bounds of one kind compare
  /// here; a length against a multiple of the spacing waits for the spacing (the stage).
  void validate() const;
  /// The [analyze] table of these values.
  std::string toToml() const;
  /// What a resume journal must match: the parameters and the scales [tmin, tmax] they
  /// resolved to on the scan.
  std::string signature(double tmin, double tmax) const;
  bool operator==(const AnalyzeParams& o) const;
  bool operator!=(const AnalyzeParams& o) const { return !(*this == o); }
};

}  // namespace mscale::multiscale
