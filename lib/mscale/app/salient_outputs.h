// The outputs of `mscale salient` (seed 001 §3-§4): a folder of the curvature store, JSON
// reports, PLY meshes and figures per radius, staged and moved into place when whole.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "mscale/io/hdf5_store.h"
#include "mscale/salient/pipeline.h"

namespace mscale::app {

/// OUTDIR/curvature.h5 (DESIGN §4 /curvature/*), salient.json (a summary per radius, and `up`,
/// `up_rule`: the views' up axis and how it was chosen), and per radius index s:
/// features_sN.json (features, classes, the 2-D embedding, Pham's f(K)), embedding_sN.svg (the
/// embedding with axes and a legend of the classes), classes_sN.ply (the mesh with per-vertex
/// `class`, -1 outside salient features, and `saliency`), viewpoints_sN.json (the ranking),
/// viewpoints_sN.ply (the viewpoints with their score), view_sN.png (the model from the best
/// view, upright by run.up, salient features coloured by class, a legend of the classes and "no
/// feature", a caption with the radius and the viewpoint; kViewLegendWidth + R wide and
/// kViewTitleHeight + R + kViewCaptionHeight high for R = render_resolution).
void writeSalientOutputs(const std::string& dir, const io::StoreInfo& info, const PointSet& mesh, const salient::SalientRun& run,
                         const salient::SalientOptions& options);
constexpr int kViewLegendWidth = 210, kViewTitleHeight = 36, kViewCaptionHeight = 48;

/// The colour of salient class c in the views and their legends (ten, repeating), and that of
/// vertices in no salient feature.
std::array<uint8_t, 3> classColour(size_t c);
constexpr std::array<uint8_t, 3> kNoFeatureColour = {190, 190, 190};

}  // namespace mscale::app
