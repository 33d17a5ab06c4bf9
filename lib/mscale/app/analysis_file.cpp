#include "mscale/app/analysis_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "mscale/core/error.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/store_layout.h"
#include "mscale/plot/figure.h"

namespace mscale::app {

multiscale::Analysis openAnalysis(const std::string& path) {
  // Every dataset scales and edit read is checked here, before any work: shapes and types
  // from the metadata; the values of the scales and positions, read whole anyway, for NaN.
  io::StoreReader r(path);
  r.requireComplete("an `mscale analyze` output");
  constexpr uint64_t any = io::StoreReader::kAny;
  const uint64_t L = r.require(io::layout::kScales.path, {any}, true)[0];
  const uint64_t n = r.require(io::layout::kPosition.path, {any, 3}, true)[0];
  if (L < 2) throw InputError(path, "/scales/t holds " + std::to_string(L) + " scale(s), expected at least 2");
  if (n == 0) throw InputError(path, "/points/position holds no points");
  r.require(io::layout::kNormal.path, {n, 3}, true);
  r.require(io::layout::kBeta.path, {n, L}, true);
  r.require(io::layout::kDisplacement.path, {n, L, 3}, true);
  multiscale::Analysis a;
  a.path = path;
  a.t = r.readDouble(io::layout::kScales.path);
  io::requireFinite(path, io::layout::kScales.path, a.t, 1);
  for (size_t l = 0; l < a.t.size(); ++l)
    if (!(a.t[l] > 0) || (l > 0 && !(a.t[l] < a.t[l - 1])))
      throw InputError(path, "/scales/t: scale " + std::to_string(l) + " (" + std::to_string(a.t[l]) +
                                 ") breaks the order of an analysis: positive, strictly decreasing from the coarsest");
  a.spacing = r.hasAttribute(io::layout::kScales.path, "spacing") ? r.doubleAttribute(io::layout::kScales.path, "spacing") : 0.0;
  if (r.hasAttribute(io::layout::kScales.path, "units")) a.units = r.stringAttribute(io::layout::kScales.path, "units");
  a.positions = r.readDouble(io::layout::kPosition.path);
  io::requireFinite(path, io::layout::kPosition.path, a.positions, 3);
  return a;
}

namespace {
/// Calls visit(member index m, row) for each member's row of an N x L float dataset, reading
/// only the 65536-row blocks that hold members (members sorted).
template <class Visit>
void forMemberRows(const io::StoreReader& r, const char* dataset, const std::vector<uint32_t>& members, size_t L,
                   Visit visit) {
  const uint64_t n = r.dims(dataset)[0];
  constexpr uint64_t kBlock = 1 << 16;
  // A member beyond the dataset's rows would never be visited (and the loop never end).
  if (!members.empty() && members.back() >= n)
    throw InputError(r.path(), std::string(dataset) + " has " + std::to_string(n) + " rows; point " +
                                   std::to_string(members.back()) + " is beyond them");
  size_t m = 0;
  while (m < members.size()) {
    const uint64_t row0 = members[m] / kBlock * kBlock, rows = std::min(kBlock, n - row0);
    const auto block = r.readFloat(dataset, row0, rows);
    for (; m < members.size() && members[m] < row0 + rows; ++m) visit(m, &block[(members[m] - row0) * L]);
  }
}
}  // namespace

namespace {
/// Adds a member's row of beta to the region's sums (non-finite entries left out).
void addPertinence(const float* b, size_t L, std::vector<double>& beta) {
  for (size_t l = 0; l < L; ++l)
    if (std::isfinite(b[l])) beta[l] += double(b[l]);
}
}  // namespace

std::vector<double> accumulatePertinence(const std::string& path, const std::vector<uint32_t>& members, size_t L) {
  io::StoreReader r(path);
  std::vector<double> beta(L, 0.0);
  forMemberRows(r, io::layout::kBeta.path, members, L, [&](size_t, const float* b) { addPertinence(b, L, beta); });
  return beta;
}

std::vector<float> readPertinence(const multiscale::Analysis& a) {
  io::StoreReader r(a.path);
  r.require(io::layout::kBeta.path, {a.points(), a.t.size()}, false);
  return r.readFloat(io::layout::kBeta.path);
}

std::vector<double> medianVariation(const std::string& path, const std::vector<uint32_t>& members, size_t L) {
  io::StoreReader r(path);
  const char* ds = io::layout::kVariation.path;
  if (!r.has(ds)) throw InputError(path, "no /gls/variation: not an `mscale analyze` output");
  r.require(ds, {io::StoreReader::kAny, L}, false);  // rows: forMemberRows refuses members beyond them
  return multiscale::levelMedians(L, [&](const multiscale::RowVisitor& visit) {
    forMemberRows(r, ds, members, L, [&](size_t, const float* v) { visit(v); });
  });
}

multiscale::RegionScales regionScales(const multiscale::Analysis& a, const multiscale::Region& roi,
                                      const multiscale::ScaleClusterParams& params, const std::vector<float>* rows) {
  const auto res = roi.resolve(a.positions.data(), a.points());
  if (res.members.empty()) throw UsageError("--roi " + roi.describe() + ": the region holds no point of " + a.path);
  const auto t0 = std::chrono::steady_clock::now();
  const size_t L = a.t.size();
  std::vector<double> beta(L, 0.0);
  if (rows) {
    for (const uint32_t m : res.members) addPertinence(rows->data() + size_t(m) * L, L, beta);
  } else {
    beta = accumulatePertinence(a.path, res.members, L);
  }
  multiscale::RegionScales out = multiscale::clusterRegion(a.t, res.members, std::move(beta), params);
  out.region = roi.describe();
  out.maxMatchDistance = res.maxMatchDistance;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void writeScalesFigure(const std::string& path, const multiscale::Analysis& a, const multiscale::RegionScales& r) {
  plot::figureFormat(path);  // refuse a bad extension before reading nu
  multiscale::writeScalesFigure(path, a, r, medianVariation(a.path, r.members, a.t.size()));
}

multiscale::EditResult editSurface(const RunContext& context, const multiscale::Analysis& a,
                                   const multiscale::EditRequest& q) {
  const size_t L = a.t.size();
  multiscale::checkEditRequest(q, L, a.path);
  io::StoreReader r(a.path);
  const auto disp = r.readFloat(io::layout::kDisplacement.path);  // its shape was checked by openAnalysis
  if (disp.size() != a.points() * L * 3) throw InputError(a.path, "/multiscale/displacement is not N x L x 3");
  io::requireFinite(a.path, io::layout::kDisplacement.path, disp, L * 3);
  std::vector<float> normals;
  if (q.normals) {
    normals = r.readFloat(io::layout::kNormal.path);
    io::requireFinite(a.path, io::layout::kNormal.path, normals, 3);
  }
  return multiscale::editPoints(context, a.positions, disp, L, normals, q, a.path);
}

multiscale::EditResult editSurfaces(const RunContext& context, const multiscale::Analysis& a,
                                    const std::vector<multiscale::EditRequest>& edits) {
  if (edits.empty()) throw UsageError("no edit to apply");
  if (edits.size() == 1) return editSurface(context, a, edits[0]);
  const size_t n = a.points();
  multiscale::EditResult out;
  out.positions = a.positions;
  out.weight.assign(n, 0.0f);
  for (const auto& q0 : edits) {
    auto q = q0;
    q.normals = false;  // once, on the sum
    const auto e = editSurface(context, a, q);
    for (size_t i = 0; i < 3 * n; ++i) out.positions[i] += e.positions[i] - a.positions[i];
    for (size_t i = 0; i < n; ++i) out.weight[i] = std::max(out.weight[i], e.weight[i]);
    out.regionPoints += e.regionPoints;
    out.applySeconds += e.applySeconds;
  }
  out.offset.resize(n);
  for (size_t i = 0; i < n; ++i) {
    double d2 = 0;
    for (size_t k = 0; k < 3; ++k) d2 += (out.positions[3 * i + k] - a.positions[3 * i + k]) * (out.positions[3 * i + k] - a.positions[3 * i + k]);
    out.offset[i] = float(std::sqrt(d2));
  }
  multiscale::checkEditedPoints(out, a.path);  // each edit was finite; their sum may not be
  if (edits[0].normals) {
    io::StoreReader r(a.path);
    auto normals = r.readFloat("/points/normal");
    io::requireFinite(a.path, "/points/normal", normals, 3);
    out.normals = context.run([&] { return multiscale::editNormals(context, out.positions, normals); });
  }
  return out;
}

}  // namespace mscale::app
