#include "mscale/igss/igss_store.h"

#include <algorithm>

#include "mscale/core/error.h"

namespace mscale::igss {

void writeIgssStore(const std::string& path, const io::StoreInfo& info, const PointSet& mesh, const IgssRun& run) {
  using io::H5Type;
  const ScaleSpace& s = run.space;
  const uint64_t V = mesh.size(), F = mesh.faces.size(), S = s.t.size(), K = run.keypoints.size();
  io::StoreWriter w(path, info);
  w.createDataset("/mesh/vertices", H5Type::Float64, {V, 3}, "input mesh vertices");
  w.writeRows("/mesh/vertices", 0, V, mesh.positions.data());
  std::vector<int64_t> faces(3 * F);
  for (size_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) faces[3 * f + size_t(k)] = int64_t(mesh.faces[f][size_t(k)]);
  w.createDataset("/mesh/faces", H5Type::Int64, {F, 3}, "input mesh triangles (vertex indices)");
  w.writeRows("/mesh/faces", 0, F, faces.data());
  w.createDataset("/igss/t", H5Type::Float64, {S}, "Ricci flow time of each saved step (seed 000 Eq. 7), increasing");
  w.writeRows("/igss/t", 0, S, s.t.data());
  w.createDataset("/igss/curvature", H5Type::Float64, {S, V},
                  "angle-deficit curvature K_i at each saved step (seed 000 Eq. 5 and 11, transposed)", "rad");
  for (uint64_t k = 0; k < S; ++k) w.writeRows("/igss/curvature", k, 1, s.curvature[k].data());
  std::vector<int64_t> vertex(K), scale(K);
  std::vector<double> t(K), response(K), radius(K);
  for (size_t k = 0; k < K; ++k) {
    const Keypoint& p = run.keypoints[k];
    vertex[k] = p.vertex, scale[k] = p.scaleIndex, t[k] = p.t, response[k] = p.response, radius[k] = p.radius;
  }
  w.createDataset("/igss/keypoints/vertex", H5Type::Int64, {K}, "keypoint vertex index");
  w.writeRows("/igss/keypoints/vertex", 0, K, vertex.data());
  w.createDataset("/igss/keypoints/scale_index", H5Type::Int64, {K}, "keypoint saved-step index into /igss/t");
  w.writeRows("/igss/keypoints/scale_index", 0, K, scale.data());
  w.createDataset("/igss/keypoints/t", H5Type::Float64, {K}, "keypoint flow time");
  w.writeRows("/igss/keypoints/t", 0, K, t.data());
  w.createDataset("/igss/keypoints/response", H5Type::Float64, {K}, "t * Laplacian(K) at the keypoint (seed 000 Eq. 13, 14)");
  w.writeRows("/igss/keypoints/response", 0, K, response.data());
  w.createDataset("/igss/keypoints/radius", H5Type::Float64, {K},
                  "geodesic support radius sqrt(2 t A_bar) (seed 000 Eq. 16; A_bar = mean vertex area)", "input length unit");
  w.writeRows("/igss/keypoints/radius", 0, K, radius.data());
  w.createDataset("/igss/saliency", H5Type::Float64, {V}, "saliency map (seed 000 Eq. 18, 19)");
  w.writeRows("/igss/saliency", 0, V, run.saliency.data());
  w.setDoubleAttribute("/igss/curvature", "mean_vertex_area", s.meanVertexArea);
  w.setStringAttribute("/igss/curvature", "scheme", run.scheme);
  w.setStringAttribute("/igss/curvature", "initial_radii", s.initialisation);
  w.setIntAttribute("/igss/curvature", "partitions", int64_t(run.partitions));
  w.setIntAttribute("/igss/curvature", "step_halvings", int64_t(s.halvings));
  w.setIntAttribute("/igss/curvature", "degenerate_faces", int64_t(s.degenerateFaces));
  w.commit();
}

std::vector<double> readSaliency(const std::string& path, size_t vertices) {
  io::StoreReader r(path);
  if (!r.has("/igss/saliency")) throw InputError(path, "no /igss/saliency: not an `mscale igss` output");
  if (!r.hasAttribute("/", "complete") || r.intAttribute("/", "complete") != 1)
    throw InputError(path, "the file is not marked complete (an interrupted run?)");
  std::vector<double> s = r.readDouble("/igss/saliency");
  if (s.size() != vertices)
    throw InputError(path, "/igss/saliency has " + std::to_string(s.size()) + " values, the mesh " +
                               std::to_string(vertices) + " vertices");
  return s;
}

std::vector<double> simplificationWeights(const std::vector<double>& saliency, double lambda) {
  double top = 0;
  for (double s : saliency) top = std::max(top, s);
  std::vector<double> w(saliency.size(), 1.0);
  if (top > 0)
    for (size_t v = 0; v < w.size(); ++v) w[v] = 1 + lambda * saliency[v] / top;
  return w;
}

}  // namespace mscale::igss
