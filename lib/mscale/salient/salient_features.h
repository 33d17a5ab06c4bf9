// Salient geometric features (seed 001 §3.3): clusters of adjacent local surface descriptors,
// graded, concave ones suppressed, the top ones kept.
//
// The grade is this project's (REFERENCE §d: Gal and Cohen-Or's exact formula was not
// available), built from the three documented ingredients, with c_i = value_i / max value:
//   G(F) = w_curvature * sum_{i in F} c_i + w_variance * var_{i in F}(c_i) + w_size * Area(F) / Area(mesh)
// A cluster starts at the highest-valued descriptor not yet in a cluster and takes, one at a
// time, the adjacent free descriptor that raises G the most; it stops when the best rise is
// below `minGain` ("the contribution of a candidate descriptor is insignificant", §3.3).
// A cluster whose area-weighted mean curvature (the volume estimator H) is negative is concave
// and its grade is multiplied by `concaveFactor`.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mscale/salient/surface_descriptors.h"

namespace mscale::salient {

struct FeatureOptions {
  double wCurvature = 1.0, wVariance = 1.0, wSize = 1.0;
  double minGain = 0.1;
  double concaveFactor = 0.1;
  /// The salient features: the best `topFraction` of the clusters by grade (seed 001 §4.2 uses
  /// 50%), or, when minGrade > 0, every cluster graded at least minGrade.
  double topFraction = 0.5;
  double minGrade = 0;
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
                                     const std::vector<double>& vertexArea, const FeatureOptions& options = {});

/// Seed 001 §4.2: a vertex's saliency is S(F) / Size(F) for the salient feature F that holds it
/// (the best-graded one if several do), 0 elsewhere.
std::vector<double> vertexSaliency(size_t vertices, const std::vector<Feature>& features);

}  // namespace mscale::salient
