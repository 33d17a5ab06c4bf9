#include "mscale/app/curvature_store.h"

#include "mscale/io/store_attributes.h"
#include "mscale/io/store_layout.h"

namespace mscale::app {

using volume::CurvatureEstimate;
using volume::CurvatureField;

void writeCurvatureStore(const std::string& path, const io::StoreInfo& info, const PointSet& mesh,
                         const CurvatureField& f) {
  const uint64_t V = mesh.size(), R = f.radii.size();
  io::StoreWriter w(path, info);
  io::writeMesh(w, mesh);
  io::createDataset(w, io::layout::kRadii, {R});
  w.writeRows(io::layout::kRadii.path, 0, R, f.radii.data());
  w.setDoubleAttribute(io::layout::kRadii.path, "unit_box_scale", f.unitScale);
  // How the user gave the radii, so that exported fields are named by the radius they asked for.
  w.setStringAttribute(io::layout::kRadii.path, "given_in", f.normalisedRadii ? "unit box" : "input units");
  struct Scalar {
    const io::DatasetSpec& spec;
    double CurvatureEstimate::*member;
  };
  const Scalar scalars[] = {{io::layout::kK1, &CurvatureEstimate::k1},
                            {io::layout::kK2, &CurvatureEstimate::k2},
                            {io::layout::kMean, &CurvatureEstimate::mean},
                            {io::layout::kGaussian, &CurvatureEstimate::gaussian}};
  std::vector<float> buf(V * R);
  for (const auto& s : scalars) {
    for (size_t i = 0; i < V * R; ++i) buf[i] = float(f.estimates[i].*(s.member));
    io::createDataset(w, s.spec, {V, R});
    w.writeRows(s.spec.path, 0, V, buf.data());
  }
  struct Vector {
    const io::DatasetSpec& spec;
    std::array<double, 3> CurvatureEstimate::*member;
  };
  const Vector vectors[] = {{io::layout::kDir1, &CurvatureEstimate::dir1},
                            {io::layout::kDir2, &CurvatureEstimate::dir2},
                            {io::layout::kCurvatureNormal, &CurvatureEstimate::normal}};
  std::vector<float> vec(V * R * 3);
  for (const auto& s : vectors) {
    for (size_t i = 0; i < V * R; ++i)
      for (int k = 0; k < 3; ++k) vec[3 * i + size_t(k)] = float((f.estimates[i].*(s.member))[size_t(k)]);
    io::createDataset(w, s.spec, {V, R, 3});
    w.writeRows(s.spec.path, 0, V, vec.data());
  }
  std::vector<uint8_t> status(V * R);
  for (size_t i = 0; i < V * R; ++i) status[i] = uint8_t(f.estimates[i].status);
  io::createDataset(w, io::layout::kCurvatureStatus, {V, R});
  w.writeRows(io::layout::kCurvatureStatus.path, 0, V, status.data());
  w.commit();
}

}  // namespace mscale::app
