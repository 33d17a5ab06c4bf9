#include "mscale/fit/normals.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "mscale/core/error.h"
#include "mscale/core/progress.h"
#include "mscale/fit/normal_orientation.h"

namespace mscale::fit {

void NormalStage::configure(const engine::ScanSummary& s) {
  if (!p_.recompute && s.header.hasNormals && s.points > 0 && s.normalsNone == s.points)
    throw InputError(s.input, "all " + std::to_string(s.points) +
                                  " of its normals are (0, 0, 0), which is none, and they are kept without "
                                  "--recompute: add --recompute to estimate them");
  if (p_.radius > 0) support_ = p_.radius;
  else support_ = p_.maxRadius > 0 ? p_.maxRadius : p_.maxRadiusSpacings * s.spacing;
  if (!p_.viewpoint && s.header.viewpoint) p_.viewpoint = s.header.viewpoint;
}

engine::StageNeeds NormalStage::needs() const { return {engine::StageNeeds::Kind::Neighbourhood, support_}; }

std::string NormalStage::signature() const { return p_.signature(support_); }

/// The per-point kernel shared by the engine stage and the in-core path.
static NormalRecord normalRecord(const spatial::KdTree& tree, const double* xyz, size_t i, const NormalParams& p,
                                 double support, std::vector<spatial::Neighbor>& nb) {
  const double* q = xyz + 3 * i;
  if (p.radius > 0) tree.radius(q, p.radius, nb);
  else tree.knn(q, p.k, support, nb);
  const PcaNormal fit = pcaNormal(xyz, q, nb, p.radius > 0 ? 0 : p.k);
  NormalRecord r{};
  std::memcpy(r.normal, fit.normal, sizeof r.normal);
  r.status = uint8_t(fit.status);
  if (p.viewpoint && fit.status != FitStatus::Undefined) {
    const auto& v = *p.viewpoint;
    const double d = (v[0] - q[0]) * r.normal[0] + (v[1] - q[1]) * r.normal[1] + (v[2] - q[2]) * r.normal[2];
    if (d < 0)
      for (float& c : r.normal) c = -c;
  }
  return r;
}

void NormalStage::computeRange(const engine::TileView& tile, const engine::TileRecords& out) const {
  std::vector<spatial::Neighbor> nb;
  for (size_t i = out.begin(); i < out.end(); ++i)
    out.store(i, normalRecord(tile.tree, tile.points.positions.data(), i, p_, support_, nb));
}

bool wantsMst(const NormalParams& p) { return !p.viewpoint && p.cellSpacings > 0; }

static NormalResult estimateInArena(const Interrupter& interrupter, const PointSet& points, const NormalParams& params,
                                    double spacing, const Bounds3& bounds) {
  engine::ScanSummary s;
  s.spacing = spacing;
  NormalStage stage(params);
  stage.configure(s);
  const NormalParams& p = stage.params();
  spatial::KdTree tree(points.positions.data(), points.ids.empty() ? nullptr : points.ids.data(), points.size());
  NormalResult res;
  res.normals.resize(3 * points.size());
  res.status.resize(points.size());
  // Queries in tree order for cache locality; each point's result is independent of order.
  const auto& order = tree.treeOrder();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    interrupter.check();
    std::vector<spatial::Neighbor> nb;
    for (size_t j = r.begin(); j < r.end(); ++j) {
      const size_t i = order[j];
      const NormalRecord rec = normalRecord(tree, points.positions.data(), i, p, stage.support(), nb);
      std::memcpy(&res.normals[3 * i], rec.normal, 12);
      res.status[i] = rec.status;
    }
  });
  if (wantsMst(p)) {
    CellOrienter orient(bounds.min, p.cellSpacings * spacing);
    orient.add(points.positions.data(), res.normals.data(), points.size());
    orient.solve();
    orient.orient(points.positions.data(), res.normals.data(), points.size());
  }
  return res;
}

NormalResult estimateNormals(const RunContext& context, const PointSet& points, const NormalParams& params,
                             double spacing, const Bounds3& bounds) {
  return context.run([&] { return estimateInArena(context.interrupter(), points, params, spacing, bounds); });
}

NormalResult normalsOfPoints(const RunContext& context, const PointSet& points, const NormalParams& params,
                             const engine::EngineOptions& eopt, const std::string& name) {
  if (params.radius < 0 || (params.radius == 0 && params.k < 3)) throw UsageError("need k >= 3 or a positive radius");
  engine::Job job(context, points, name, eopt);
  const engine::ScanSummary& s = job.scan();
  NormalResult r = estimateNormals(context, points, params, s.spacing, s.bounds);
  job.finish();
  return r;
}

}  // namespace mscale::fit
