#include "mscale/app/analysis_store.h"

#include "mscale/core/bit_round.h"
#include "mscale/core/error.h"
#include "mscale/app/analysis_file.h"

#include "mscale/io/store_layout.h"

namespace mscale::app {

using multiscale::AnalysisArrays;

namespace {
/// The float32 fields AnalyzeParams::keepBits rounds (multiscale::AnalyzeStage).
std::vector<const io::DatasetSpec*> roundedFields() {
  using namespace io::layout;
  return {&kDisplacement, &kTau, &kKappa, &kEta, &kVariation, &kBeta};
}
}  // namespace

AnalysisStoreWriter::AnalysisStoreWriter(const std::string& path, const io::StoreInfo& info, const std::vector<double>& t,
                                         double spacing, const io::AttributeColumns& columns, bool normalStatus,
                                         const std::vector<Triangle>& faces, int keepBits, io::ChunkShare share)
    : store_(path, info, std::move(share)), columns_(columns), normalStatus_(normalStatus) {
  const uint64_t n = info.pointCount, L = t.size();
  io::createDataset(store_, io::layout::kPosition, {n, 3});
  io::createDataset(store_, io::layout::kNormal, {n, 3});
  if (normalStatus_)
    io::createDataset(store_, io::layout::kNormalStatus, {n});
  io::createAttributeDatasets(store_, columns_, n, info.input);
  io::writeMeshFaces(store_, faces);
  io::createDataset(store_, io::layout::kScales, {L});
  store_.writeRows(io::layout::kScales.path, 0, L, t.data());
  store_.setDoubleAttribute(io::layout::kScales.path, "spacing", spacing);
  io::createDataset(store_, io::layout::kBase, {n, 3});
  io::createDataset(store_, io::layout::kDisplacement, {n, L, 3});
  io::createDataset(store_, io::layout::kTau, {n, L});
  io::createDataset(store_, io::layout::kKappa, {n, L});
  io::createDataset(store_, io::layout::kEta, {n, L, 3});
  io::createDataset(store_, io::layout::kVariation, {n, L});
  io::createDataset(store_, io::layout::kFitStatus, {n, L});
  io::createDataset(store_, io::layout::kBeta, {n, L});
  if (keepBits > 0)
    for (const io::DatasetSpec* d : roundedFields()) store_.setIntAttribute(d->path, kBitRoundAttribute, keepBits);
  row_ = store_.rowsToWrite().first;
}

AnalysisStoreWriter::~AnalysisStoreWriter() = default;

void AnalysisStoreWriter::write(const AnalysisArrays& b) {
  const uint64_t n = b.size();
  store_.writeRows(io::layout::kPosition.path, row_, n, b.points.positions.data());
  store_.writeRows(io::layout::kNormal.path, row_, n, b.points.normals.data());
  if (normalStatus_) store_.writeRows(io::layout::kNormalStatus.path, row_, n, b.normalStatus.data());
  io::writeAttributeRows(store_, columns_, row_, n, b.points.attributes);
  store_.writeRows(io::layout::kBase.path, row_, n, b.base.data());
  store_.writeRows(io::layout::kDisplacement.path, row_, n, b.displacement.data());
  store_.writeRows(io::layout::kTau.path, row_, n, b.tau.data());
  store_.writeRows(io::layout::kKappa.path, row_, n, b.kappa.data());
  store_.writeRows(io::layout::kEta.path, row_, n, b.eta.data());
  store_.writeRows(io::layout::kVariation.path, row_, n, b.variation.data());
  store_.writeRows(io::layout::kFitStatus.path, row_, n, b.status.data());
  store_.writeRows(io::layout::kBeta.path, row_, n, b.beta.data());
  row_ += n;
}

void AnalysisStoreWriter::commit() { store_.commit(); }

void saveAnalysis(const std::string& path, const AnalysisArrays& a, const io::StoreInfo& info) {
  io::AttributeColumns columns;
  for (const auto& at : a.points.attributes) columns.emplace_back(at.name, at.type);
  io::StoreInfo i = info;
  i.pointCount = a.size();
  if (i.config.empty()) i.config = a.config;
  AnalysisStoreWriter w(path, i, a.t, a.spacing, columns, !a.normalStatus.empty(), a.points.faces, a.keepBits);
  w.write(a);
  w.commit();
}

AnalysisArrays loadAnalysis(const std::string& path) {
  const multiscale::Analysis checked = openAnalysis(path);  // completeness, t, positions, beta, displacement
  io::StoreReader r(path);
  const uint64_t n = checked.points(), L = checked.t.size();
  for (const char* name : {io::layout::kTau.path, io::layout::kKappa.path, io::layout::kVariation.path, io::layout::kFitStatus.path}) r.require(name, {n, L}, false);
  r.require(io::layout::kEta.path, {n, L, 3}, true);
  r.require(io::layout::kBase.path, {n, 3}, true);
  AnalysisArrays a;
  a.t = checked.t;
  a.spacing = checked.spacing;
  if (r.hasAttribute("/", "config")) a.config = r.stringAttribute("/", "config");
  if (r.hasAttribute(io::layout::kDisplacement.path, kBitRoundAttribute))
    a.keepBits = int(r.intAttribute(io::layout::kDisplacement.path, kBitRoundAttribute));
  a.points.positions = checked.positions;
  a.points.normals = r.readFloat(io::layout::kNormal.path);
  if (r.has(io::layout::kNormalStatus.path)) {
    r.require(io::layout::kNormalStatus.path, {n}, false);
    a.normalStatus = r.readUInt8(io::layout::kNormalStatus.path);
  }
  a.points.ids.resize(n);
  for (uint64_t i = 0; i < n; ++i) a.points.ids[i] = i;
  a.points.attributes = io::readAttributes(r, path, n);
  a.points.faces = io::readMeshFaces(r, path, n);
  a.base = r.readDouble(io::layout::kBase.path);
  io::requireFinite(path, io::layout::kBase.path, a.base, 3);
  a.displacement = r.readFloat(io::layout::kDisplacement.path);
  io::requireFinite(path, io::layout::kDisplacement.path, a.displacement, 3 * L);
  a.eta = r.readFloat(io::layout::kEta.path);
  a.tau = r.readFloat(io::layout::kTau.path);
  a.kappa = r.readFloat(io::layout::kKappa.path);
  a.variation = r.readFloat(io::layout::kVariation.path);
  a.beta = r.readFloat(io::layout::kBeta.path);
  a.status = r.readUInt8(io::layout::kFitStatus.path);
  return a;
}

}  // namespace mscale::app
