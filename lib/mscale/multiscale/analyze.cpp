#include "mscale/multiscale/analyze.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "mscale/core/bit_round.h"
#include "mscale/core/error.h"
#include "mscale/core/param_text.h"
#include "mscale/spatial/radius_block.h"

namespace mscale::multiscale {

void AnalyzeStage::configure(const engine::ScanSummary& s) {
  // Normals that are all (0, 0, 0) would leave every fit undefined and a store that looks
  // complete: an exporter's placeholder in the input, or a normals pass that found no normal.
  if (s.header.hasNormals && s.points > 0 && s.normalsNone == s.points) {
    if (normalsEstimated_)
      throw InputError(s.input, "the normals pass found no normal for any of its " + std::to_string(s.points) +
                                    " points (too few neighbours, or collinear points): there is no surface to analyze");
    throw InputError(s.input, "all " + std::to_string(s.points) +
                                  " of its normals are (0, 0, 0), which is none: analyze needs normals. Estimate "
                                  "them first (`mscale normals IN --recompute -o N.ply`, then analyze N.ply), or "
                                  "remove the nx, ny, nz properties so that analyze estimates them");
  }
  const double tmin = p_.scaleMin.resolve(s.spacing), tmax = p_.scaleMax.resolve(s.spacing);
  if (!(tmin > 0) || !(tmax > tmin)) {
    // Here the two bounds are of two kinds (a length and a multiple of the spacing), else
    // AnalyzeParams::validate refused them already: say both as lengths.
    auto given = [](const ScaleBound& b, double t) {
      char text[96];
      if (b.spacings) std::snprintf(text, sizeof text, "%.6gx = %.6g", b.value, t);
      else std::snprintf(text, sizeof text, "%.6g", t);
      return std::string(text);
    };
    char spacing[32];
    std::snprintf(spacing, sizeof spacing, "%.6g", s.spacing);
    throw UsageError("need 0 < --scale-min < --scale-max (got --scale-min " + given(p_.scaleMin, tmin) +
                     " and --scale-max " + given(p_.scaleMax, tmax) + " at the estimated spacing " + spacing + ")");
  }
  if (p_.scales < 2 || p_.scales > 200) throw UsageError("--scales must be between 2 and 200");
  t_ = fit::logScales(tmin, tmax, p_.scales);
  // The projections may drift from their start point; fits near the drifted point must still
  // see all their neighbours: a halo of twice the coarsest scale, checked per query.
  support_ = 2 * t_[0];
  level_.assign(t_.size(), 0);
  if (p_.projectionMinNeighbours > 0)
    for (size_t l = 0; l < t_.size(); ++l) {
      const double expected = M_PI * t_[l] * t_[l] / (s.spacing * s.spacing);
      while (level_[l] < 4 && expected / std::pow(4.0, level_[l] + 1) >= p_.projectionMinNeighbours) ++level_[l];
    }
  // Layer j gathers its points within kGatherMargin x the coarsest scale projected on it (layer
  // 0 at least t_0, for the sweep): projections drift little, so nearly every fit reads a
  // prefix of the gathered points.
  gather_.assign(5, 0.0);
  for (size_t l = 0; l < t_.size(); ++l)
    gather_[size_t(level_[l])] = std::max(gather_[size_t(level_[l])], kGatherMargin * t_[l]);
  gather_[0] = std::max(gather_[0], t_[0]);
  // Rings finer than the scales, out to the gathered radius: a projection's fit then reads a
  // prefix reaching a few percent beyond its radius, not up to the next scale (or, at the
  // coarsest scale, every gathered point).
  sweep_ = std::make_unique<const fit::ScaleSweep>(t_, gather_[0], kRingSubdivisions);
}

namespace {
/// A run sharing one neighbour query spans at most this fraction of the query radius, so the
/// shared query returns at most (1 + kRunExtent)^2 ~ 1.3 times a single query's points.
constexpr double kRunExtent = 0.15;

/// The deepest subsample level j <= 4 that point `id` belongs to: level j keeps the points
/// whose id hash is 0 modulo 4^j, so membership does not depend on tiles and level j+1 is a
/// subset of level j.
int subsampleLevel(uint64_t id) {
  uint64_t x = id + 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  int j = 0;
  while (j < 4 && (x & 3) == 0) ++j, x >>= 2;
  return j;
}

/// The points a tile's fits read, on subsample layers j = 0 (all points) to 4: positions,
/// unit normals and a tree per layer (layer 0 uses the tile's tree and positions).
struct TileLayers final : engine::TileContext {
  struct Layer {
    std::vector<double> xyz;  // empty for layer 0
    std::vector<double> unitNormals;
    std::vector<uint64_t> ids;
    std::unique_ptr<spatial::KdTree> tree;
    const spatial::KdTree* treePtr = nullptr;
    const double* xyzPtr = nullptr;
  };
  Layer layers[5];
};
}  // namespace

std::shared_ptr<const engine::TileContext> AnalyzeStage::prepareTile(const engine::TileView& tile) const {
  auto data = std::make_shared<TileLayers>();
  const PointSet& pts = tile.points;
  auto& base = data->layers[0];
  base.unitNormals = fit::unitNormals(pts.normals.data(), pts.size());
  base.treePtr = &tile.tree;
  base.xyzPtr = pts.positions.data();
  std::vector<uint8_t> level(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) level[i] = uint8_t(subsampleLevel(pts.ids[i]));
  for (int j = 1; j < 5; ++j) {
    if (!(gather_[size_t(j)] > 0)) continue;  // layer not used
    auto& L = data->layers[j];
    for (size_t i = 0; i < pts.size(); ++i) {
      if (level[i] < j) continue;
      L.xyz.insert(L.xyz.end(), pts.positions.begin() + long(3 * i), pts.positions.begin() + long(3 * i + 3));
      L.unitNormals.insert(L.unitNormals.end(), base.unitNormals.begin() + long(3 * i),
                           base.unitNormals.begin() + long(3 * i + 3));
      L.ids.push_back(pts.ids[i]);
    }
    L.tree = std::make_unique<spatial::KdTree>(L.xyz.data(), L.ids.data(), L.ids.size());
    L.treePtr = L.tree.get();
    L.xyzPtr = L.xyz.data();
  }
  return data;
}

engine::StageNeeds AnalyzeStage::needs() const { return {engine::StageNeeds::Kind::Neighbourhood, support_}; }

std::string AnalyzeStage::signature() const { return p_.signature(t_.back(), t_.front()); }

void AnalyzeStage::computeRange(const engine::TileView& tile, const engine::TileRecords& out) const {
  const size_t begin = out.begin(), end = out.end();
  const size_t L = t_.size();
  const fit::ScaleSweep& sweep = *sweep_;
  const double* xyz = tile.points.positions.data();
  const auto& layers = tile.contextAs<TileLayers>().layers;
  // Per point and layer one neighbour set (runs of nearby points, Morton-sorted in the tile,
  // share one tree query), in q's frame and ring order: layer 0 serves the sweep, and prefixes
  // serve nearly every fit of the projections; a fit reaching further queries the layer's tree
  // (FitSource). Neither choice changes a bit: the fits depend on point sets only.
  spatial::RadiusBlock block[5];
  std::vector<double> blockNormals[5];
  size_t runEnd[5] = {begin, begin, begin, begin, begin};
  std::vector<spatial::Neighbor> nb;
  fit::LocalPoints local[5];
  std::vector<uint32_t> ringEnd[5];
  FitSource source[5];
  std::vector<fit::GlsSample> gls;
  std::vector<double> nu(L), beta(L);
  std::vector<uint8_t> flags(L);
  std::vector<float> disp(3 * L);
  ProjectionParams proj = p_.projection;
  proj.reach = support_;
  const size_t rec = recordBytes();
  for (size_t i = begin; i < end; ++i) {
    unsigned char* r = out[i];
    std::memset(r, 0, rec);
    const double* q = xyz + 3 * i;
    for (size_t j = 0; j < 5; ++j) {
      if (!(gather_[j] > 0)) continue;
      const auto& layer = layers[j];
      if (i == runEnd[j]) {
        runEnd[j] = block[j].gather(*layer.treePtr, layer.xyzPtr, xyz, i, end, gather_[j], kRunExtent * gather_[j]);
        const auto& c = block[j].candidates();
        blockNormals[j].resize(3 * c.size());
        for (size_t m = 0; m < c.size(); ++m)
          std::copy_n(&layer.unitNormals[3 * size_t(c[m])], 3, &blockNormals[j][3 * m]);
      }
      block[j].query(q, nb);
      sweep.ringSort(block[j].positions().data(), blockNormals[j].data(), q, nb, local[j], ringEnd[j]);
      FitSource& s = source[j];
      s.local = &local[j], s.ringScales = &sweep.prefixRadii(), s.ringEnd = &ringEnd[j], s.gathered = gather_[j];
      s.tree = layer.treePtr, s.xyz = layer.xyzPtr, s.unitNormals = layer.unitNormals.data();
      s.setCentre(q);
    }
    sweep.compute(local[0], ringEnd[0], gls);
    for (size_t l = 0; l < L; ++l) nu[l] = gls[l].status == fit::FitStatus::Undefined ? NAN : gls[l].nu;
    pertinence(nu.data(), L, p_.pertinence, beta.data());
    // Decomposition (seed 002 §3): P^L = P, P^l = projection of P^{l+1} onto S(t_l), in q's frame.
    double x[3] = {0, 0, 0};
    std::fill(flags.begin(), flags.end(), uint8_t(0));
    std::fill(disp.begin(), disp.end(), 0.0f);
    for (size_t l = L; l-- > 0;) {
      double y[3];
      flags[l] = projectOntoSurface(source[level_[l]], x, t_[l], proj, y);
      if (flags[l] & (kLeftSupport | kNoFit)) continue;  // P^l = P^{l+1}: D^l = 0
      for (int k = 0; k < 3; ++k) {
        disp[3 * l + size_t(k)] = bitRound(float(x[k] - y[k]), p_.keepBits);
        x[k] = y[k];
      }
    }
    // Store D^l as float (rounded to keepBits) and P^0 so that P^0 + sum D^l reproduces the
    // rounded path: accumulate from the input downwards with the stored floats.
    double base[3] = {q[0], q[1], q[2]};
    for (size_t l = 0; l < L; ++l)
      for (int k = 0; k < 3; ++k) base[k] -= double(disp[3 * l + size_t(k)]);
    std::memcpy(r, base, 24);
    unsigned char* s = r + 24;
    for (size_t l = 0; l < L; ++l, s += kPerScaleBytes) {
      const fit::GlsSample& g = gls[l];
      // An undefined fit has no descriptors: NaN, as a reader (h5py, CloudCompare) expects, not 0.
      const bool none = g.status == fit::FitStatus::Undefined;
      const int bits = p_.keepBits;
      auto value = [none, bits](double x) { return none ? NAN : bitRound(float(x), bits); };
      const float v[10] = {value(g.tau), value(g.kappa), value(g.eta[0]), value(g.eta[1]), value(g.eta[2]),
                           value(g.nu), bitRound(float(beta[l]), bits), disp[3 * l], disp[3 * l + 1], disp[3 * l + 2]};
      std::memcpy(s, v, 40);
      s[40] = uint8_t(uint8_t(g.status) | flags[l]);
    }
  }
}

void decodeAnalyzeRecords(const unsigned char* rec, size_t n, size_t L, size_t row, AnalysisArrays& into,
                          AnalyzeReport& rep) {
  const size_t recBytes = 24 + AnalyzeStage::kPerScaleBytes * L;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char* r = rec + i * recBytes;
    std::memcpy(&into.base[3 * (row + i)], r, 24);
    const unsigned char* s = r + 24;
    for (size_t l = 0; l < L; ++l, s += AnalyzeStage::kPerScaleBytes) {
      float v[10];
      std::memcpy(v, s, 40);
      const size_t at = (row + i) * L + l;
      into.tau[at] = v[0], into.kappa[at] = v[1];
      for (int k = 0; k < 3; ++k) into.eta[3 * at + size_t(k)] = v[2 + k], into.displacement[3 * at + size_t(k)] = v[7 + k];
      into.variation[at] = v[5], into.beta[at] = v[6];
      into.status[at] = s[40];
      const uint8_t fitStatus = s[40] & 3;
      ++rep.statusCounts[fitStatus];
      if (s[40] & kNotConverged) ++rep.statusCounts[3];
      if (s[40] & (kLeftSupport | kNoFit)) ++rep.statusCounts[4];
      if (fitStatus != 2)
        for (int k = 0; k < 10; ++k)
          if (!std::isfinite(v[k])) {
            ++rep.nonFinite;
            break;
          }
    }
  }
}

void copyPointRows(const PointSet& pts, size_t row, bool normalStatus, AnalysisArrays& into) {
  std::copy(pts.positions.begin(), pts.positions.end(), into.points.positions.begin() + 3 * row);
  std::copy(pts.normals.begin(), pts.normals.end(), into.points.normals.begin() + 3 * row);
  if (normalStatus) {
    const Attribute* a = pts.attribute("normal_status");
    std::copy(a->values.begin(), a->values.end(), into.normalStatus.begin() + row);
  }
}

std::string analyzeConfigText(const AnalyzeParams& params, const std::vector<double>& t, double spacing) {
  AnalyzeParams used = params;
  used.scales = t.size();
  used.scaleMin = ScaleBound{t.back(), false};
  used.scaleMax = ScaleBound{t.front(), false};
  return used.toToml() + "# spacing (estimated) = " + exactNumber(spacing) + "\n";
}

AnalysisArrays analyzePoints(const RunContext& context, const PointSet& points, const AnalyzeParams& params,
                             const engine::EngineOptions& eopt, const std::string& name, AnalyzeReport* report) {
  AnalyzeReport rep;
  PointSet withNormals;
  const PointSet* source = &points;
  std::vector<uint8_t> normalStatus;
  if (!points.hasNormals()) {
    // As the CLI's normals pass (recompute, params.normals), in memory: its bits.
    fit::NormalParams np = params.normals;
    np.recompute = true;
    fit::NormalResult nr = fit::normalsOfPoints(context, points, np, eopt, name);
    withNormals = points;
    withNormals.normals = std::move(nr.normals);
    normalStatus = std::move(nr.status);
    source = &withNormals;
    rep.normalsEstimated = true;
  }
  engine::Job job(context, *source, name, eopt);
  const engine::ScanSummary& s = job.scan();
  AnalyzeStage stage(params);
  stage.setNormalsEstimated(rep.normalsEstimated);
  stage.configure(s);
  rep.points = s.points;
  rep.spacing = s.spacing;
  rep.spacingFromBounds = s.spacingFromBounds;
  rep.scales = stage.scales();
  job.run(stage);
  rep.engine = job.stats();
  AnalysisArrays a;
  const size_t L = stage.scales().size();
  a.t = stage.scales();
  a.spacing = s.spacing;
  a.config = analyzeConfigText(params, a.t, s.spacing);
  a.keepBits = params.keepBits;
  a.resize(s.points, L);
  a.points.ids.resize(s.points);
  a.points.attributes = source->attributes;
  a.points.faces = source->faces;
  size_t row = 0;
  job.forEachChunk(1 << 14, [&](const PointSet& pts, const unsigned char* rec) {
    copyPointRows(pts, row, false, a);
    std::copy(pts.ids.begin(), pts.ids.end(), a.points.ids.begin() + row);
    decodeAnalyzeRecords(rec, pts.size(), L, row, a, rep);
    row += pts.size();
  });
  a.normalStatus = std::move(normalStatus);
  job.finish();
  if (report) *report = rep;
  return a;
}

}  // namespace mscale::multiscale
