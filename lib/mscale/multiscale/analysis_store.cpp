#include "mscale/multiscale/analysis_store.h"

#include "mscale/core/error.h"
#include "mscale/multiscale/pertinent_scales.h"

namespace mscale::multiscale {

void AnalysisArrays::resize(size_t n, size_t L) {
  points.positions.resize(3 * n);
  points.normals.resize(3 * n);
  base.resize(3 * n);
  displacement.resize(3 * n * L);
  eta.resize(3 * n * L);
  for (auto* f : {&tau, &kappa, &variation, &beta}) f->resize(n * L);
  status.resize(n * L);
}

AnalysisStoreWriter::AnalysisStoreWriter(const std::string& path, const io::StoreInfo& info, const std::vector<double>& t,
                                         double spacing, const io::AttributeColumns& columns, bool normalStatus,
                                         const std::vector<Triangle>& faces)
    : store_(path, info), columns_(columns), normalStatus_(normalStatus) {
  const uint64_t n = info.pointCount, L = t.size();
  store_.createDataset("/points/position", io::H5Type::Float64, {n, 3}, "input positions", "input units");
  store_.createDataset("/points/normal", io::H5Type::Float32, {n, 3}, "unit normals, given or estimated");
  if (normalStatus_)
    store_.createDataset("/points/normal_status", io::H5Type::UInt8, {n},
                         "status of the estimated normal: 0 stable, 1 unstable (fewer neighbours than asked), 2 undefined");
  io::createAttributeDatasets(store_, columns_, n, info.input);
  io::writeMeshFaces(store_, faces, "input mesh triangles (indices of /points rows)");
  store_.createDataset("/scales/t", io::H5Type::Float64, {L},
                       "scales t_l, index 0 = coarsest, strictly decreasing (seed 002 §3)", "input units");
  store_.writeRows("/scales/t", 0, L, t.data());
  store_.setDoubleAttribute("/scales/t", "spacing", spacing);
  store_.createDataset("/multiscale/base", io::H5Type::Float64, {n, 3}, "P^0, the coarsest level", "input units");
  store_.createDataset("/multiscale/displacement", io::H5Type::Float32, {n, L, 3},
                       "D^l = P^{l+1} - P^l with P^L the input; P(a) = P^0 + sum a_l D^l (seed 002 Eq. 3)",
                       "input units");
  store_.createDataset("/gls/tau", io::H5Type::Float32, {n, L}, "GLS offset tau at (p_i, t_l); NaN where the fit is undefined", "input units");
  store_.createDataset("/gls/kappa", io::H5Type::Float32, {n, L}, "GLS curvature kappa at (p_i, t_l); NaN where the fit is undefined", "1/input units");
  store_.createDataset("/gls/eta", io::H5Type::Float32, {n, L, 3}, "GLS unit normal eta at (p_i, t_l); NaN where the fit is undefined");
  store_.createDataset("/gls/variation", io::H5Type::Float32, {n, L}, "geometric variation nu (seed 002 Eq. 4); NaN where the fit is undefined");
  store_.createDataset("/gls/status", io::H5Type::UInt8, {n, L},
                       "bits 0-1: fit status (0 stable, 1 unstable, 2 undefined); 4: projection not converged; "
                       "8: projection left the support; 16: no fit during the projection");
  store_.createDataset("/pertinence/beta", io::H5Type::Float32, {n, L}, "pertinence beta(p_i, t_l) (seed 002 §4.2)");
}

AnalysisStoreWriter::~AnalysisStoreWriter() = default;

void AnalysisStoreWriter::write(const AnalysisArrays& b) {
  const uint64_t n = b.size();
  store_.writeRows("/points/position", row_, n, b.points.positions.data());
  store_.writeRows("/points/normal", row_, n, b.points.normals.data());
  if (normalStatus_) store_.writeRows("/points/normal_status", row_, n, b.normalStatus.data());
  io::writeAttributeRows(store_, columns_, row_, n, b.points.attributes);
  store_.writeRows("/multiscale/base", row_, n, b.base.data());
  store_.writeRows("/multiscale/displacement", row_, n, b.displacement.data());
  store_.writeRows("/gls/tau", row_, n, b.tau.data());
  store_.writeRows("/gls/kappa", row_, n, b.kappa.data());
  store_.writeRows("/gls/eta", row_, n, b.eta.data());
  store_.writeRows("/gls/variation", row_, n, b.variation.data());
  store_.writeRows("/gls/status", row_, n, b.status.data());
  store_.writeRows("/pertinence/beta", row_, n, b.beta.data());
  row_ += n;
}

void AnalysisStoreWriter::commit() { store_.commit(); }

void saveAnalysis(const std::string& path, const AnalysisArrays& a, const io::StoreInfo& info) {
  io::AttributeColumns columns;
  for (const auto& at : a.points.attributes) columns.emplace_back(at.name, at.type);
  io::StoreInfo i = info;
  i.pointCount = a.size();
  if (i.config.empty()) i.config = a.config;
  AnalysisStoreWriter w(path, i, a.t, a.spacing, columns, !a.normalStatus.empty(), a.points.faces);
  w.write(a);
  w.commit();
}

AnalysisArrays loadAnalysis(const std::string& path) {
  const Analysis checked = openAnalysis(path);  // completeness, t, positions, beta, displacement
  io::StoreReader r(path);
  const uint64_t n = checked.points(), L = checked.t.size();
  for (const char* name : {"/gls/tau", "/gls/kappa", "/gls/variation", "/gls/status"}) r.require(name, {n, L}, false);
  r.require("/gls/eta", {n, L, 3}, true);
  r.require("/multiscale/base", {n, 3}, true);
  AnalysisArrays a;
  a.t = checked.t;
  a.spacing = checked.spacing;
  if (r.hasAttribute("/", "config")) a.config = r.stringAttribute("/", "config");
  a.points.positions = checked.positions;
  a.points.normals = r.readFloat("/points/normal");
  if (r.has("/points/normal_status")) {
    r.require("/points/normal_status", {n}, false);
    a.normalStatus = r.readUInt8("/points/normal_status");
  }
  a.points.ids.resize(n);
  for (uint64_t i = 0; i < n; ++i) a.points.ids[i] = i;
  a.points.attributes = io::readAttributes(r, path, n);
  a.points.faces = io::readMeshFaces(r, path, n);
  a.base = r.readDouble("/multiscale/base");
  io::requireFinite(path, "/multiscale/base", a.base, 3);
  a.displacement = r.readFloat("/multiscale/displacement");
  io::requireFinite(path, "/multiscale/displacement", a.displacement, 3 * L);
  a.eta = r.readFloat("/gls/eta");
  a.tau = r.readFloat("/gls/tau");
  a.kappa = r.readFloat("/gls/kappa");
  a.variation = r.readFloat("/gls/variation");
  a.beta = r.readFloat("/pertinence/beta");
  a.status = r.readUInt8("/gls/status");
  return a;
}

}  // namespace mscale::multiscale
