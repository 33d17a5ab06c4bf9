// An analysis in memory: the arrays of an `mscale analyze` store (DESIGN §4), as the engine
// run gives them (multiscale::analyzePoints) and app/analysis_store.h writes and reads them.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"

namespace mscale::multiscale {

/// The datasets of an analyze store, rows in input order (N points, L scales, coarsest first).
/// Row-major: field(i, l) is at [i * L + l], vectors at [3 * (i * L + l) + k].
struct AnalysisArrays {
  PointSet points;                   // /points/position, /points/normal, attributes, /mesh/faces
  std::vector<uint8_t> normalStatus; // /points/normal_status when normals were estimated, else empty
  std::vector<double> t;             // /scales/t, strictly decreasing
  double spacing = 0;                // /scales/t attribute `spacing`
  std::vector<double> base;          // /multiscale/base, N x 3: P^0
  std::vector<float> displacement;   // /multiscale/displacement, N x L x 3: D^l
  std::vector<float> eta;            // /gls/eta, N x L x 3
  std::vector<float> tau, kappa, variation, beta;  // /gls/{tau,kappa,variation}, /pertinence/beta, N x L
  std::vector<uint8_t> status;       // /gls/status, N x L (bits: AnalyzeStage)
  std::string config;                // the effective [analyze] table (root attribute `config`)
  int keepBits = 0;                  // mantissa bits the float32 fields were rounded to (0: all)

  size_t size() const { return points.size(); }
  size_t levels() const { return t.size(); }
  /// Sizes every per-point array for n points of L levels (values unset).
  void resize(size_t n, size_t L);
};

}  // namespace mscale::multiscale
