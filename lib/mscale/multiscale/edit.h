// `mscale edit`: equalizer editing of surface features, global or local (seed 002 §5).
#pragma once
#include <string>
#include <vector>

#include "mscale/core/run_context.h"
#include "mscale/multiscale/equalizer.h"
#include "mscale/multiscale/pertinent_scales.h"
#include "mscale/multiscale/region.h"

namespace mscale::multiscale {

struct EditRequest {
  std::vector<LevelRange> bands;  // b_0..b_k (from `scales`), or one band per level
  std::vector<double> gains;      // one per band
  Region region;                  // where the edit applies (Whole: everywhere)
  double falloff = 0;             // outside the region the edit fades to nothing over this distance
  bool normals = true;            // recompute normals of the edited surface
};

struct EditResult {
  std::vector<double> positions;  // N x 3, the edited points
  std::vector<float> normals;     // N x 3, PCA normals of the edited points, oriented like the input's
  std::vector<float> weight;      // N, the edit's strength (1 inside the region, 0 beyond the falloff)
  std::vector<float> offset;      // N, |edited - input|
  size_t regionPoints = 0;
  double applySeconds = 0;        // the Equalizer pass alone
};

/// The strength of an edit at each of n points (xyz): 1 in the region, fading by editWeight
/// over `falloff` outside it; 1 everywhere for the whole cloud. `members` (optional) gets the
/// region's point count.
std::vector<float> editWeights(const Region& region, const double* xyz, size_t n, double falloff,
                               size_t* members = nullptr);

/// UsageError, naming the analysis `name` of L levels, for gains that do not match the bands or
/// bands beyond the levels: checked before anything is read.
void checkEditRequest(const EditRequest& request, size_t levels, const std::string& name);

/// Edits the points P^L (`positions`, N x 3) of a decomposition (`displacement`, N x L x 3,
/// /multiscale/displacement): builds the Equalizer for the bands and applies the gains, weighted
/// by the region's falloff (editWeight) for a local edit. With request.normals, new PCA normals
/// turned to agree with `inputNormals` (N x 3; unused otherwise). checkEditRequest first. Runs
/// in `context`'s arena (a parameter, not an option: core/run_context.h).
EditResult editPoints(const RunContext& context, const std::vector<double>& positions,
                      const std::vector<float>& displacement, size_t levels, const std::vector<float>& inputNormals,
                      const EditRequest& request, const std::string& name);

/// Gains far beyond any equalizer's (1e300) move points out of float range (the offset, and
/// the outputs' float fields): UsageError naming the first, instead of outputs of infinities.
void checkEditedPoints(const EditResult& e, const std::string& name);

/// PCA normals (16 nearest) of edited points (N x 3), each turned to agree with the input's normal
/// at the same point (N x 3): what editPoints gives an edit, and what several edits summed get.
std::vector<float> editNormals(const RunContext& context, const std::vector<double>& edited,
                               const std::vector<float>& inputNormals);

/// One band per level: --levels a_0..a_{L-1} gives direct control of Eq. 3.
std::vector<LevelRange> levelBands(size_t levels);

}  // namespace mscale::multiscale
