// `mscale salient` (seed 001 §3-§4): curvature at each radius, descriptors, salient features,
// their classification (spin images, MDS, k-means) and the best viewpoints; and its outputs.
#pragma once
#include <string>
#include <vector>

#include "mscale/io/hdf5_store.h"
#include "mscale/salient/embedding.h"
#include "mscale/salient/salient_features.h"
#include "mscale/salient/spin_image.h"
#include "mscale/salient/viewpoints.h"
#include "mscale/volume/curvature.h"

namespace mscale::salient {

struct SalientOptions {
  volume::CurvatureOptions curvature;
  DescriptorOptions descriptors;
  FeatureOptions features;
  SpinImageOptions spin;
  size_t kMax = 8;             // classes tried by Pham's f(K)
  size_t viewpoints = 128;     // on the Fibonacci sphere
  int viewResolution = 256;    // depth buffer for visibility
  int renderResolution = 512;  // PNG of the best view
  bool quiet = false;
};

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
  double visibilitySeconds = 0;  // which vertices each view sees: once, for every scale
  std::vector<ScaleResult> scales;
};

/// Throws InputError for a mesh that bounds no solid (see integralInvariantCurvature).
SalientRun runSalient(const PointSet& mesh, const std::string& name, const SalientOptions& options);

/// OUTDIR/curvature.h5 (DESIGN §4 /curvature/*), and per radius index s:
/// features_s.json (features, classes, the 2-D embedding, Pham's f(K)), embedding_s.svg,
/// classes_s.ply (the mesh with per-vertex `class`, -1 outside salient features, and
/// `saliency`), viewpoints_s.json (the ranking), viewpoints_s.ply (the viewpoints with their
/// score), view_s.png (the model from the best view, salient features coloured by class).
void writeSalientOutputs(const std::string& dir, const io::StoreInfo& info, const PointSet& mesh, const SalientRun& run,
                         const SalientOptions& options);

}  // namespace mscale::salient
