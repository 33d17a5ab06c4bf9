#include "mscale/volume/curvature_store.h"

namespace mscale::volume {

void writeCurvatureStore(const std::string& path, const io::StoreInfo& info, const PointSet& mesh,
                         const CurvatureField& f) {
  using io::H5Type;
  const uint64_t V = mesh.size(), F = mesh.faces.size(), R = f.radii.size();
  io::StoreWriter w(path, info);
  w.createDataset("/mesh/vertices", H5Type::Float64, {V, 3}, "input mesh vertices");
  w.writeRows("/mesh/vertices", 0, V, mesh.positions.data());
  std::vector<int64_t> faces(3 * F);
  for (size_t i = 0; i < F; ++i)
    for (int k = 0; k < 3; ++k) faces[3 * i + size_t(k)] = int64_t(mesh.faces[i][size_t(k)]);
  w.createDataset("/mesh/faces", H5Type::Int64, {F, 3}, "input mesh triangles (vertex indices)");
  w.writeRows("/mesh/faces", 0, F, faces.data());
  w.createDataset("/curvature/radii", H5Type::Float64, {R}, "integral-invariant ball radii", "input length unit");
  w.writeRows("/curvature/radii", 0, R, f.radii.data());
  w.setDoubleAttribute("/curvature/radii", "unit_box_scale", f.unitScale);
  // How the user gave the radii, so that exported fields are named by the radius they asked for.
  w.setStringAttribute("/curvature/radii", "given_in", f.normalisedRadii ? "unit box" : "input units");
  struct Scalar {
    const char* name;
    const char* description;
    double CurvatureEstimate::*member;
  };
  const Scalar scalars[] = {
      {"k1", "larger principal curvature (covariance estimator, seed 001 §3.1; > 0 where the solid is convex)",
       &CurvatureEstimate::k1},
      {"k2", "smaller principal curvature (k1 >= k2)", &CurvatureEstimate::k2},
      {"mean", "mean curvature from the ball volume, H = 8/(3r) - 4V/(pi r^4)", &CurvatureEstimate::mean},
      {"gaussian", "Gaussian curvature k1 * k2", &CurvatureEstimate::gaussian}};
  std::vector<float> buf(V * R);
  for (const auto& s : scalars) {
    for (size_t i = 0; i < V * R; ++i) buf[i] = float(f.estimates[i].*(s.member));
    const std::string d = std::string("/curvature/") + s.name;
    w.createDataset(d, H5Type::Float32, {V, R}, s.description, s.name == std::string("gaussian") ? "1/length^2" : "1/length");
    w.writeRows(d, 0, V, buf.data());
  }
  struct Vector {
    const char* name;
    const char* description;
    std::array<double, 3> CurvatureEstimate::*member;
  };
  const Vector vectors[] = {{"dir1", "principal direction of k1", &CurvatureEstimate::dir1},
                            {"dir2", "principal direction of k2", &CurvatureEstimate::dir2},
                            {"normal", "outward unit normal (smallest covariance eigenvector)", &CurvatureEstimate::normal}};
  std::vector<float> vec(V * R * 3);
  for (const auto& s : vectors) {
    for (size_t i = 0; i < V * R; ++i)
      for (int k = 0; k < 3; ++k) vec[3 * i + size_t(k)] = float((f.estimates[i].*(s.member))[size_t(k)]);
    const std::string d = std::string("/curvature/") + s.name;
    w.createDataset(d, H5Type::Float32, {V, R, 3}, s.description);
    w.writeRows(d, 0, V, vec.data());
  }
  std::vector<uint8_t> status(V * R);
  for (size_t i = 0; i < V * R; ++i) status[i] = uint8_t(f.estimates[i].status);
  w.createDataset("/curvature/status", H5Type::UInt8, {V, R},
                  "0 = ok, 1 = the ball misses the solid, 2 = the ball lies inside the solid, 3 = unreliable: the ball reaches past an open mesh's boundary");
  w.writeRows("/curvature/status", 0, V, status.data());
  w.commit();
}

}  // namespace mscale::volume
