#include "mscale/multiscale/edit.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "mscale/core/error.h"
#include "mscale/core/point_set.h"
#include "mscale/fit/normals.h"
#include "mscale/spatial/spacing.h"

namespace mscale::multiscale {

std::vector<LevelRange> levelBands(size_t levels) {
  std::vector<LevelRange> b(levels);
  for (size_t l = 0; l < levels; ++l) b[l] = {int(l), int(l)};
  return b;
}

std::vector<float> editWeights(const Region& region, const double* xyz, size_t n, double falloff, size_t* members) {
  if (region.kind() == Region::Kind::Whole) {
    if (members) *members = n;
    return std::vector<float>(n, 1.0f);
  }
  const auto res = region.resolve(xyz, n, true, falloff);
  if (members) *members = res.members.size();
  std::vector<float> w(n);
  for (size_t i = 0; i < n; ++i) w[i] = editWeight(res.distance[i], falloff);
  return w;
}

void checkEditRequest(const EditRequest& q, size_t L, const std::string& name) {
  if (q.gains.size() != q.bands.size())
    throw UsageError(std::to_string(q.gains.size()) + (q.gains.size() == 1 ? " gain for " : " gains for ") +
                     std::to_string(q.bands.size()) + (q.bands.size() == 1 ? " band" : " bands") +
                     (q.bands.size() == 1 ? " (give one gain, for b_0)"
                                          : " (give one gain per band b_0..b_" + std::to_string(q.bands.size() - 1) + ")"));
  for (const auto& b : q.bands)
    if (!b.empty() && (b.first < 0 || size_t(b.last) >= L))
      throw UsageError("a band reaches beyond the " + std::to_string(L) + " levels of " + name);
}

void checkEditedPoints(const EditResult& e, const std::string& name) {
  // offset = |edited - input| in float: infinite (or NaN) for a position that is, and for any
  // beyond float range.
  for (size_t i = 0; i < e.offset.size(); ++i)
    if (!std::isfinite(e.offset[i]))
      throw UsageError("the gains move point " + std::to_string(i) + " of " + name +
                       " to infinity: give gains of a reasonable size");
}

std::vector<float> editNormals(const RunContext& context, const std::vector<double>& edited,
                               const std::vector<float>& inputNormals) {
  const size_t n = edited.size() / 3;
  if (inputNormals.size() != 3 * n) throw std::logic_error("editNormals: the input normals are not N x 3");
  // PCA normals of the edited surface (16 nearest), each turned to agree with the input's
  // normal at the same point: the edit keeps the orientation the analysis worked with.
  PointSet pts;
  pts.positions = edited;
  Bounds3 box;
  for (size_t i = 0; i < n; ++i) box.extend(&pts.positions[3 * i]);
  fit::NormalParams np;
  np.cellSpacings = 0;  // no MST: oriented by the input normals below
  const double spacing = spatial::spacingOfPoints(pts.positions.data(), n, n > 200000 ? 0.1 : 1.0);
  auto res = fit::estimateNormals(context, pts, np, spacing, box);
  for (size_t i = 0; i < n; ++i) {
    const float* m = &inputNormals[3 * i];
    float* v = &res.normals[3 * i];
    if (v[0] * m[0] + v[1] * m[1] + v[2] * m[2] < 0) v[0] = -v[0], v[1] = -v[1], v[2] = -v[2];
  }
  return std::move(res.normals);
}

static EditResult editInArena(const RunContext& context, const std::vector<double>& positions,
                              const std::vector<float>& displacement, size_t L, const std::vector<float>& inputNormals,
                              const EditRequest& q, const std::string& name) {
  const size_t n = positions.size() / 3;
  checkEditRequest(q, L, name);
  if (displacement.size() != n * L * 3) throw std::logic_error("editPoints: the displacements are not N x L x 3");
  if (q.normals && inputNormals.size() != 3 * n) throw std::logic_error("editPoints: the input normals are not N x 3");
  std::vector<LevelRange> bands;
  std::vector<double> gains;
  for (size_t b = 0; b < q.bands.size(); ++b)  // empty bands steer no level
    if (!q.bands[b].empty()) bands.push_back(q.bands[b]), gains.push_back(q.gains[b]);
  const Equalizer eq(positions, displacement, L, bands);
  EditResult out;
  out.weight = editWeights(q.region, positions.data(), n, q.falloff, &out.regionPoints);
  const auto t0 = std::chrono::steady_clock::now();
  eq.apply(gains, q.region.kind() == Region::Kind::Whole ? nullptr : out.weight.data(), out.positions);
  out.applySeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.offset.resize(n);
  for (size_t i = 0; i < n; ++i) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (out.positions[3 * i + size_t(k)] - positions[3 * i + size_t(k)]) *
                                      (out.positions[3 * i + size_t(k)] - positions[3 * i + size_t(k)]);
    out.offset[i] = float(std::sqrt(d2));
  }
  checkEditedPoints(out, name);
  if (q.normals) out.normals = editNormals(context, out.positions, inputNormals);
  return out;
}

EditResult editPoints(const RunContext& context, const std::vector<double>& positions,
                      const std::vector<float>& displacement, size_t L, const std::vector<float>& inputNormals,
                      const EditRequest& q, const std::string& name) {
  return context.run([&] { return editInArena(context, positions, displacement, L, inputNormals, q, name); });
}

}  // namespace mscale::multiscale
