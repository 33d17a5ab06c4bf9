// `mscale salient` (seed 001 §3-§4): curvature at each radius, descriptors, salient features,
// their classification (spin images, MDS, k-means) and the best viewpoints; and its outputs.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mscale/io/hdf5_store.h"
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

/// Throws InputError for a mesh that bounds no solid (see integralInvariantCurvature).
SalientRun runSalient(const PointSet& mesh, const std::string& name, const SalientOptions& options);

/// OUTDIR/curvature.h5 (DESIGN §4 /curvature/*), salient.json (a summary per radius, and `up`,
/// `up_rule`: the views' up axis and how it was chosen), and per radius index s:
/// features_s.json (features, classes, the 2-D embedding, Pham's f(K)), embedding_s.svg (the
/// embedding with axes and a legend of the classes), classes_s.ply (the mesh with per-vertex
/// `class`, -1 outside salient features, and `saliency`), viewpoints_s.json (the ranking),
/// viewpoints_s.ply (the viewpoints with their score), view_s.png (the model from the best
/// view, upright by run.up, salient features coloured by class, a legend of the classes and "no
/// feature", a caption with the radius and the viewpoint; kViewLegendWidth + R wide and
/// kViewTitleHeight + R + kViewCaptionHeight high for R = render_resolution).
void writeSalientOutputs(const std::string& dir, const io::StoreInfo& info, const PointSet& mesh, const SalientRun& run,
                         const SalientOptions& options);
constexpr int kViewLegendWidth = 210, kViewTitleHeight = 36, kViewCaptionHeight = 48;

/// The colour of salient class c in the views and their legends (ten, repeating), and that of
/// vertices in no salient feature.
std::array<uint8_t, 3> classColour(size_t c);
constexpr std::array<uint8_t, 3> kNoFeatureColour = {190, 190, 190};

}  // namespace mscale::salient
