// Salient geometric features (seed 001 §3.3): clusters of adjacent local surface descriptors,
// graded, concave ones suppressed, the top ones kept.
//
// The grade is this project's (REFERENCE §d: Gal and Cohen-Or's exact formula was not
// available), built from the three documented ingredients, with c_i = value_i / c_95 (c_95:
// the 95th percentile of the descriptors' values, a scale that one spike does not set):
//   G(F) = w_curvature * m + w_variance * var_{i in F}(c_i) + w_size * m * min(1, Area(F) / (pi (sizeRadii r)^2)),
//   m = mean_{i in F} c_i.
// The size is relative to the scale of interest r, so features grow to the size of the scale
// (small details at small r, whole parts at large r, seed 001 Fig. 1), and it counts in
// proportion to the curvature: a large flat region is no feature (with an additive size term
// it was, and the largest clusters, not the most curved, led the ranking). A cluster starts at the
// highest-valued descriptor not yet in a cluster and takes, one at a time, the adjacent free
// descriptor that raises G the most; it stops when the best rise is not above `minGain` (the
// grade is maximised, "the contribution of a candidate descriptor is insignificant", §3.3).
// Why a mean and not a sum of curvatures: with a sum every descriptor raises the grade and a
// cluster takes its whole connected high-curvature region (on armadillo_50k two clusters held
// most of the body).
// A cluster whose area-weighted mean curvature (the volume estimator H) is negative is concave
// and its grade is multiplied by `concaveFactor`.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mscale/salient/surface_descriptors.h"

namespace mscale::salient {

struct FeatureOptions {
  double wCurvature = 1.0, wVariance = 1.0, wSize = 4.0;
  double sizeRadii = 4;
  double minGain = 0;
  double concaveFactor = 0.1;
  /// The salient features: the best `topFraction` of the clusters by grade (seed 001 §4.2 uses
  /// 50%), or, when minGrade > 0, every cluster graded at least minGrade.
  double topFraction = 0.5;
  double minGrade = 0;
  /// At most this many salient features (the best graded): the classification's distance
  /// matrix is S x S and its MDS O(S^3). On armadillo_50k at r = 0.03 there are ~1400 clusters.
  size_t maxSalient = 100;
};

struct Feature {
  std::vector<uint32_t> descriptors;  // indices into the descriptor list, in order of joining
  std::vector<uint32_t> vertices;     // union of the descriptors' vertices, sorted
  double grade = 0;                   // after the concave suppression
  double meanCurvature = 0;           // area-weighted H over the vertices
  bool concave = false;
  bool salient = false;
};

/// Descriptors are adjacent when they share a vertex or a mesh edge joins them. Features are
/// returned in order of decreasing grade (ties: order of creation). Deterministic.
std::vector<Feature> extractFeatures(const mesh::SurfaceMesh& mesh, const std::vector<SurfaceDescriptor>& descriptors,
                                     const std::vector<volume::CurvatureEstimate>& estimates,
                                     const std::vector<double>& vertexArea, double r, const FeatureOptions& options = {});

/// Seed 001 §4.2: a vertex's saliency is S(F) / Size(F) for the salient feature F that holds it
/// (the best-graded one if several do), 0 elsewhere.
std::vector<double> vertexSaliency(size_t vertices, const std::vector<Feature>& features);

}  // namespace mscale::salient
