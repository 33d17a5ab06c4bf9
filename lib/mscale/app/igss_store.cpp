#include "mscale/app/igss_store.h"

#include <algorithm>

#include "mscale/core/error.h"

#include "mscale/io/store_attributes.h"
#include "mscale/io/store_layout.h"

namespace mscale::app {

using igss::IgssRun;
using igss::Keypoint;
using igss::ScaleSpace;

void writeIgssStore(const std::string& path, const io::StoreInfo& info, const PointSet& mesh, const IgssRun& run) {
  const ScaleSpace& s = run.space;
  const uint64_t V = mesh.size(), S = s.t.size(), K = run.keypoints.size();
  io::StoreWriter w(path, info);
  io::writeMesh(w, mesh);
  io::createDataset(w, io::layout::kFlowTime, {S});
  w.writeRows(io::layout::kFlowTime.path, 0, S, s.t.data());
  io::createDataset(w, io::layout::kFlowCurvature, {S, V});
  for (uint64_t k = 0; k < S; ++k) w.writeRows(io::layout::kFlowCurvature.path, k, 1, s.curvature[k].data());
  std::vector<int64_t> vertex(K), scale(K);
  std::vector<double> t(K), response(K), radius(K);
  for (size_t k = 0; k < K; ++k) {
    const Keypoint& p = run.keypoints[k];
    vertex[k] = p.vertex, scale[k] = p.scaleIndex, t[k] = p.t, response[k] = p.response, radius[k] = p.radius;
  }
  io::createDataset(w, io::layout::kKeypointVertex, {K});
  w.writeRows(io::layout::kKeypointVertex.path, 0, K, vertex.data());
  io::createDataset(w, io::layout::kKeypointScale, {K});
  w.writeRows(io::layout::kKeypointScale.path, 0, K, scale.data());
  io::createDataset(w, io::layout::kKeypointTime, {K});
  w.writeRows(io::layout::kKeypointTime.path, 0, K, t.data());
  io::createDataset(w, io::layout::kKeypointResponse, {K});
  w.writeRows(io::layout::kKeypointResponse.path, 0, K, response.data());
  io::createDataset(w, io::layout::kKeypointRadius, {K});
  w.writeRows(io::layout::kKeypointRadius.path, 0, K, radius.data());
  io::createDataset(w, io::layout::kSaliency, {V});
  w.writeRows(io::layout::kSaliency.path, 0, V, run.saliency.data());
  w.setDoubleAttribute(io::layout::kFlowCurvature.path, "mean_vertex_area", s.meanVertexArea);
  w.setStringAttribute(io::layout::kFlowCurvature.path, "scheme", run.scheme);
  w.setStringAttribute(io::layout::kFlowCurvature.path, "initial_radii", s.initialisation);
  w.setIntAttribute(io::layout::kFlowCurvature.path, "partitions", int64_t(run.partitions));
  w.setIntAttribute(io::layout::kFlowCurvature.path, "step_halvings", int64_t(s.halvings));
  w.setIntAttribute(io::layout::kFlowCurvature.path, "flow_steps", int64_t(s.stepsTaken));
  w.setIntAttribute(io::layout::kFlowCurvature.path, "degenerate_faces", int64_t(s.degenerateFaces));
  w.commit();
}

std::vector<double> readSaliency(const std::string& path, size_t vertices) {
  io::StoreReader r(path);
  if (!r.has(io::layout::kSaliency.path)) throw InputError(path, "no /igss/saliency: not an `mscale igss` output");
  if (!r.hasAttribute("/", "complete") || r.intAttribute("/", "complete") != 1)
    throw InputError(path, "the file is not marked complete (an interrupted run?)");
  std::vector<double> s = r.readDouble(io::layout::kSaliency.path);
  if (s.size() != vertices)
    throw InputError(path, "/igss/saliency has " + std::to_string(s.size()) + " values, the mesh " +
                               std::to_string(vertices) + " vertices");
  return s;
}

}  // namespace mscale::app
