#include "mscale/io/store_layout.h"

#include <stdexcept>

namespace mscale::io {

size_t DatasetSpec::rank() const {
  size_t r = 1;
  for (const char* c = shape; *c; ++c) r += *c == 'x';
  return r;
}

const char* h5TypeName(H5Type t) {
  switch (t) {
    case H5Type::Float64: return "float64";
    case H5Type::Float32: return "float32";
    case H5Type::UInt8: return "uint8";
    case H5Type::Int64: return "int64";
    case H5Type::UInt64: return "uint64";
    case H5Type::Int8: return "int8";
    case H5Type::Int16: return "int16";
    case H5Type::UInt16: return "uint16";
    case H5Type::Int32: return "int32";
    case H5Type::UInt32: return "uint32";
  }
  return "?";
}

void createDataset(StoreWriter& w, const DatasetSpec& spec, const std::vector<uint64_t>& dims) {
  if (dims.size() != spec.rank())
    throw std::logic_error(std::string("createDataset: ") + spec.path + " is " + spec.shape + ", given " +
                           std::to_string(dims.size()) + " extents");
  w.createDataset(spec.path, spec.type, dims, spec.description, spec.units,
                  spec.shape[0] == 'N' ? RowsAre::Points : RowsAre::Other);
}

namespace layout {
using T = H5Type;
const DatasetSpec kPosition{"/points/position", T::Float64, "N x 3", "input positions", "input units", "normals analyze"};
const DatasetSpec kNormal{"/points/normal", T::Float32, "N x 3", "unit normals, given or estimated", "", "normals analyze"};
const DatasetSpec kNormalStatus{"/points/normal_status", T::UInt8, "N",
                                "status of the estimated normal: 0 stable, 1 unstable (fewer neighbours than asked), 2 undefined",
                                "", "normals analyze"};
// One dataset per input attribute, named and typed as read (the float64 here stands for "the
// input's type": the tests and the docs take the type from the input); createAttributeDatasets
// writes a description that names the attribute, the input and its type.
const DatasetSpec kAttribute{"/points/attributes/NAME", T::Float64, "N", "per-point attribute of the input, as on input",
                             "", "normals analyze edit"};
const DatasetSpec kPointFaces{"/mesh/faces", T::Int64, "F x 3", "input mesh triangles (indices of /points rows)", "",
                         "normals analyze edit"};

const DatasetSpec kScales{"/scales/t", T::Float64, "L", "scales t_l, index 0 = coarsest, strictly decreasing (seed 002 §3)",
                          "input units", "analyze"};
const DatasetSpec kBase{"/multiscale/base", T::Float64, "N x 3", "P^0, the coarsest level", "input units", "analyze"};
const DatasetSpec kDisplacement{"/multiscale/displacement", T::Float32, "N x L x 3",
                                "D^l = P^{l+1} - P^l with P^L the input; P(a) = P^0 + sum a_l D^l (seed 002 Eq. 3)",
                                "input units", "analyze"};
const DatasetSpec kTau{"/gls/tau", T::Float32, "N x L", "GLS offset tau at (p_i, t_l); NaN where the fit is undefined",
                       "input units", "analyze"};
const DatasetSpec kKappa{"/gls/kappa", T::Float32, "N x L", "GLS curvature kappa at (p_i, t_l); NaN where the fit is undefined",
                         "1/input units", "analyze"};
const DatasetSpec kEta{"/gls/eta", T::Float32, "N x L x 3", "GLS unit normal eta at (p_i, t_l); NaN where the fit is undefined",
                       "", "analyze"};
const DatasetSpec kVariation{"/gls/variation", T::Float32, "N x L",
                             "geometric variation nu (seed 002 Eq. 4); NaN where the fit is undefined", "", "analyze"};
const DatasetSpec kFitStatus{"/gls/status", T::UInt8, "N x L",
                             "bits 0-1: fit status (0 stable, 1 unstable, 2 undefined); 4: projection not converged; "
                             "8: projection left the support; 16: no fit during the projection",
                             "", "analyze"};
const DatasetSpec kBeta{"/pertinence/beta", T::Float32, "N x L", "pertinence beta(p_i, t_l) (seed 002 §4.2)", "", "analyze"};

const DatasetSpec kEditedPosition{"/points/position", T::Float64, "N x 3", "edited positions (seed 002 Eq. 3)", "input units",
                                  "edit"};
const DatasetSpec kEditedNormal{"/points/normal", T::Float32, "N x 3", "PCA normals of the edited surface", "", "edit"};
const DatasetSpec kEditWeight{"/edit/weight", T::Float32, "N",
                              "strength of the edit: 1 inside the region, 0 beyond the falloff", "", "edit"};
const DatasetSpec kEditOffset{"/edit/offset", T::Float32, "N", "distance of each edited point from its input position",
                              "input units", "edit"};

const DatasetSpec kMeshVertices{"/mesh/vertices", T::Float64, "V x 3", "input mesh vertices", "input units",
                                "curvature salient igss"};
const DatasetSpec kMeshFaces{"/mesh/faces", T::Int64, "F x 3", "input mesh triangles (vertex indices)", "",
                             "curvature salient igss"};

const DatasetSpec kRadii{"/curvature/radii", T::Float64, "R", "integral-invariant ball radii", "input length unit",
                         "curvature salient"};
const DatasetSpec kK1{"/curvature/k1", T::Float32, "V x R",
                      "larger principal curvature (covariance estimator, seed 001 §3.1; > 0 where the solid is convex)",
                      "1/length", "curvature salient"};
const DatasetSpec kK2{"/curvature/k2", T::Float32, "V x R", "smaller principal curvature (k1 >= k2)", "1/length",
                      "curvature salient"};
const DatasetSpec kMean{"/curvature/mean", T::Float32, "V x R",
                        "mean curvature from the ball volume, H = 8/(3r) - 4V/(pi r^4)", "1/length", "curvature salient"};
const DatasetSpec kGaussian{"/curvature/gaussian", T::Float32, "V x R", "Gaussian curvature k1 * k2", "1/length^2",
                            "curvature salient"};
const DatasetSpec kDir1{"/curvature/dir1", T::Float32, "V x R x 3", "principal direction of k1", "", "curvature salient"};
const DatasetSpec kDir2{"/curvature/dir2", T::Float32, "V x R x 3", "principal direction of k2", "", "curvature salient"};
const DatasetSpec kCurvatureNormal{"/curvature/normal", T::Float32, "V x R x 3",
                                   "outward unit normal (smallest covariance eigenvector)", "", "curvature salient"};
const DatasetSpec kCurvatureStatus{"/curvature/status", T::UInt8, "V x R",
                                   "0 = ok, 1 = the ball misses the solid, 2 = the ball lies inside the solid, 3 = "
                                   "unreliable: the ball reaches past an open mesh's boundary",
                                   "", "curvature salient"};

const DatasetSpec kFlowTime{"/igss/t", T::Float64, "S", "Ricci flow time of each saved step (seed 000 Eq. 7), increasing",
                            "", "igss"};
const DatasetSpec kFlowCurvature{"/igss/curvature", T::Float64, "S x V",
                                 "angle-deficit curvature K_i at each saved step (seed 000 Eq. 5 and 11, transposed)", "rad",
                                 "igss"};
const DatasetSpec kKeypointVertex{"/igss/keypoints/vertex", T::Int64, "K", "keypoint vertex index", "", "igss"};
const DatasetSpec kKeypointScale{"/igss/keypoints/scale_index", T::Int64, "K", "keypoint saved-step index into /igss/t", "",
                                 "igss"};
const DatasetSpec kKeypointTime{"/igss/keypoints/t", T::Float64, "K", "keypoint flow time", "", "igss"};
const DatasetSpec kKeypointResponse{"/igss/keypoints/response", T::Float64, "K",
                                    "t * Laplacian(K) at the keypoint (seed 000 Eq. 13, 14)", "", "igss"};
const DatasetSpec kKeypointRadius{"/igss/keypoints/radius", T::Float64, "K",
                                  "geodesic support radius sqrt(2 t A_bar) (seed 000 Eq. 16; A_bar = mean vertex area)",
                                  "input length unit", "igss"};
const DatasetSpec kSaliency{"/igss/saliency", T::Float64, "V", "saliency map (seed 000 Eq. 18, 19)", "", "igss"};
}  // namespace layout

const std::vector<const DatasetSpec*>& storeLayout() {
  using namespace layout;
  static const std::vector<const DatasetSpec*> all = {
      &kPosition, &kNormal, &kNormalStatus, &kAttribute, &kPointFaces,
      &kScales, &kBase, &kDisplacement, &kTau, &kKappa, &kEta, &kVariation, &kFitStatus, &kBeta,
      &kEditedPosition, &kEditedNormal, &kEditWeight, &kEditOffset,
      &kMeshVertices, &kMeshFaces,
      &kRadii, &kK1, &kK2, &kMean, &kGaussian, &kDir1, &kDir2, &kCurvatureNormal, &kCurvatureStatus,
      &kFlowTime, &kFlowCurvature, &kKeypointVertex, &kKeypointScale, &kKeypointTime, &kKeypointResponse,
      &kKeypointRadius, &kSaliency};
  return all;
}

}  // namespace mscale::io
