// `mscale salient` (seed 001 §3-§4): curvature at each radius, descriptors, salient features,
// their classification (spin images, MDS, k-means) and the best viewpoints (written by app/salient_outputs.h).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mscale/salient/embedding.h"
#include "mscale/salient/salient_params.h"
#include "mscale/salient/salient_features.h"
#include "mscale/salient/spin_image.h"
#include "mscale/salient/viewpoints.h"
#include "mscale/volume/curvature.h"

namespace mscale::salient {

struct ScaleResult {
  double radius = 0;  // absolute
  std::vector<SurfaceDescriptor> descriptors;
  std::vector<Feature> features;     // by decreasing grade
  std::vector<uint32_t> salient;     // indices into features
  std::vector<double> distance;      // 1 - R of the salient features' spin images, row-major
  std::vector<std::array<double, 2>> embedding;  // classical MDS of `distance`
  Clustering classes;                // of `embedding`
  std::vector<double> saliency;      // per vertex, S(F) / Size(F)
  ViewRanking views;
  double seconds = 0;                // descriptors to the view ranking (curvature, visibility not included)
};

struct SalientRun {
  volume::CurvatureField curvature;
  UpAxis up;           // of the rendered views
  std::string upRule;  // how it was chosen, for captions: "--up", "auto: the +y convention", "auto: the side it stands on"
  double visibilitySeconds = 0;  // which vertices each view sees: once, for every scale
  std::vector<ScaleResult> scales;
};

/// Throws InputError for a mesh that bounds no solid (see integralInvariantCurvature). Runs in
/// `context`'s arena, polls its interrupter and reports the curvature radii to its progress sink
/// (the context is a parameter, not an option: core/run_context.h).
SalientRun runSalient(const RunContext& context, const PointSet& mesh, const std::string& name,
                      const SalientOptions& options);

/// The class of each feature of one radius (-1 for a feature that is not salient).
std::vector<int64_t> featureClasses(const ScaleResult& scale);
/// The class of each of `vertices` vertices: that of the best-graded salient feature holding it,
/// -1 in none (the `class` of classes_s.ply).
std::vector<int32_t> vertexClasses(const ScaleResult& scale, size_t vertices);

}  // namespace mscale::salient
