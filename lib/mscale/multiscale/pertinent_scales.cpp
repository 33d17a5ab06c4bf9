#include "mscale/multiscale/pertinent_scales.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "mscale/core/error.h"
#include "mscale/core/json_writer.h"
#include "mscale/plot/figure.h"

namespace mscale::multiscale {

namespace {
/// An unsigned key in the order of the floats (negative ones bit-flipped), for histograms.
uint32_t orderKey(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}
}  // namespace

std::vector<double> levelMedians(size_t L, const RowPasses& rows) {
  // Exact medians in bounded memory: pass 1 counts the values per level in 65536 bins of the
  // top 16 bits of their order key; pass 2 keeps only the values in the bins of the middle ranks.
  constexpr size_t kBins = 1 << 16;
  std::vector<uint32_t> hist(L * kBins, 0);
  std::vector<uint64_t> finite(L, 0);
  rows([&](const float* v) {
    for (size_t l = 0; l < L; ++l)
      if (std::isfinite(v[l])) ++hist[l * kBins + (orderKey(v[l]) >> 16)], ++finite[l];
  });
  std::vector<uint32_t> bin1(L, 0), bin2(L, 0);
  std::vector<uint64_t> below(L, 0);
  for (size_t l = 0; l < L; ++l) {
    if (finite[l] == 0) continue;
    const uint64_t k1 = (finite[l] - 1) / 2, k2 = finite[l] / 2;
    uint64_t cum = 0;
    bool found1 = false;
    for (uint32_t b = 0; b < kBins; ++b) {
      const uint64_t next = cum + hist[l * kBins + b];
      if (!found1 && k1 < next) bin1[l] = b, below[l] = cum, found1 = true;
      if (k2 < next) {
        bin2[l] = b;
        break;
      }
      cum = next;
    }
  }
  hist.clear();
  hist.shrink_to_fit();
  std::vector<std::vector<float>> middle(L);
  rows([&](const float* v) {
    for (size_t l = 0; l < L; ++l) {
      if (!std::isfinite(v[l])) continue;
      const uint32_t b = orderKey(v[l]) >> 16;
      if (b == bin1[l] || b == bin2[l]) middle[l].push_back(v[l]);
    }
  });
  // Bins between bin1 and bin2 are empty (the two ranks are adjacent), so rank k sits at
  // k - below in the sorted values of the two bins.
  std::vector<double> out(L, NAN);
  for (size_t l = 0; l < L; ++l) {
    if (finite[l] == 0) continue;
    std::sort(middle[l].begin(), middle[l].end());
    const uint64_t k1 = (finite[l] - 1) / 2, k2 = finite[l] / 2;
    if (k2 - below[l] >= middle[l].size()) throw std::logic_error("levelMedians: the two passes saw different rows");
    out[l] = 0.5 * (double(middle[l][k1 - below[l]]) + double(middle[l][k2 - below[l]]));
  }
  return out;
}

std::vector<double> accumulatePertinence(const float* beta, size_t L, const std::vector<uint32_t>& members) {
  std::vector<double> sum(L, 0.0);
  for (uint32_t m : members)
    for (size_t l = 0; l < L; ++l)
      if (std::isfinite(beta[size_t(m) * L + l])) sum[l] += double(beta[size_t(m) * L + l]);
  return sum;
}

RegionScales clusterRegion(const std::vector<double>& t, std::vector<uint32_t> members, std::vector<double> beta,
                           const ScaleClusterParams& params) {
  RegionScales out;
  out.regionPoints = members.size();
  out.members = std::move(members);
  out.beta = std::move(beta);
  ScaleClusterParams p = params;
  p.negligibleMass = std::max(p.negligibleMass, 1e-9 * double(out.regionPoints));
  out.clusters = findPertinentScales(t, out.beta, p);
  return out;
}

std::string scalesJson(const Analysis& a, const RegionScales& r) {
  const ScaleClusters& c = r.clusters;
  JsonWriter j;
  j.beginObject();
  j.key("k").value(c.k);
  j.key("scales").beginArray();
  for (double v : c.centres) j.value(v);
  j.endArray();
  j.key("scales_in_spacing").beginArray();
  for (double v : c.centres) j.value(a.spacing > 0 ? v / a.spacing : NAN);
  j.endArray();
  j.key("bands").beginArray();
  for (const auto& b : c.bands) {
    if (b.empty()) {
      j.null();
      continue;
    }
    j.beginArray().value(b.first).value(b.last).endArray();
  }
  j.endArray();
  auto list = [&](const char* name, const std::vector<double>& v) {
    j.key(name).beginArray();
    for (double x : v) j.value(x);
    j.endArray();
  };
  list("beta", r.beta);
  list("s", c.s);
  list("alpha", c.alpha);
  list("pham", c.pham);
  list("t", a.t);
  j.key("cluster").beginArray();
  for (int v : c.cluster) j.value(v);
  j.endArray();
  j.key("spacing").value(a.spacing);
  j.key("region").value(r.region);
  j.key("region_points").value((unsigned long long)r.regionPoints);
  j.endObject();
  return j.str() + "\n";
}

std::vector<LevelRange> readBandsJson(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "cannot open the bands file");
  std::string text;
  char buf[65536];
  for (size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, got);
  std::fclose(f);
  const size_t key = text.find("\"bands\"");
  if (key == std::string::npos) throw InputError(path, "no \"bands\" key (write it with mscale scales --json)");
  size_t i = text.find('[', key);
  const auto bad = [&](const std::string& what) {
    return InputError(path, "\"bands\" at byte " + std::to_string(i) + ": " + what);
  };
  if (i == std::string::npos) throw bad("expected a list");
  ++i;
  auto skip = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  auto integer = [&]() -> int {
    skip();
    size_t j = i;
    if (j < text.size() && text[j] == '-') ++j;
    while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
    if (j == i) throw bad("expected a level index");
    const int v = std::stoi(text.substr(i, j - i));
    i = j;
    return v;
  };
  std::vector<LevelRange> bands;
  for (;;) {
    skip();
    if (i >= text.size()) throw bad("unterminated list");
    if (text[i] == ']') break;
    if (text.compare(i, 4, "null") == 0) {
      bands.push_back({0, -1});
      i += 4;
    } else if (text[i] == '[') {
      ++i;
      const int first = integer();
      skip();
      if (i >= text.size() || text[i] != ',') throw bad("expected [first, last]");
      ++i;
      const int last = integer();
      skip();
      if (i >= text.size() || text[i] != ']') throw bad("expected [first, last]");
      ++i;
      if (first < 0 || last < first) throw bad("a band must have 0 <= first <= last");
      bands.push_back({first, last});
    } else {
      throw bad("expected [first, last] or null");
    }
    skip();
    if (i < text.size() && text[i] == ',') ++i;
  }
  if (bands.empty()) throw bad("no band");
  return bands;
}


namespace {

/// Level l's cell on the log t axis: halfway (geometrically) to its neighbours; the end
/// levels mirror their one neighbour.
std::pair<double, double> cellOf(const std::vector<double>& t, size_t l) {
  const size_t L = t.size();
  if (L == 1) return {t[0] / 1.2, t[0] * 1.2};
  const double up = l > 0 ? std::sqrt(t[l - 1] * t[l]) : t[0] * std::sqrt(t[0] / t[1]);
  const double down = l + 1 < L ? std::sqrt(t[l] * t[l + 1]) : t[L - 1] * std::sqrt(t[L - 1] / t[L - 2]);
  return {down, up};
}

std::string baseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

double finiteMax(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, x);
  return m;
}

}  // namespace

void writeScalesFigure(const std::string& path, const Analysis& a, const RegionScales& r, const std::vector<double>& nu) {
  plot::figureFormat(path);
  const ScaleClusters& c = r.clusters;
  const size_t L = a.t.size();
  if (L == 0) throw InputError(a.path, "no scales");
  if (nu.size() != L) throw std::logic_error("writeScalesFigure: one median nu per level");
  const std::string region = r.region == "the whole cloud" ? "the whole cloud" : "ROI " + r.region;
  plot::Figure fig(880, 690, "Pertinent scales of " + region + " in " + baseName(a.path) + ": k = " + std::to_string(c.k));
  using plot::Font;
  using plot::HAlign;
  using plot::VAlign;
  fig.text(80, 24, fig.title(), Font{14, {}, true, HAlign::Left, VAlign::Baseline, 0});
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu point%s, %zu levels; β summed over the region (seed 002 Eq. 6), median ν (Eq. 4) of its points",
                r.regionPoints, r.regionPoints == 1 ? "" : "s", L);
  fig.text(80, 42, buf, Font{10.5, plot::hex(0x404040), false, HAlign::Left, VAlign::Baseline, 0});

  // The legend row above the main panel.
  std::vector<plot::LegendEntry> legend;
  const plot::Colour grey = plot::hex(0x9a9a9a), bandShade = plot::hex(0xe9e9e9), edge = plot::hex(0x8a8a8a);
  for (int j = 0; j < c.k; ++j)
    legend.push_back({plot::LegendEntry::Kind::Patch, "βₗ, cluster of c" + std::to_string(j + 1), plot::categorical(size_t(j)), {{}, 0, {}}});
  if (c.k == 0) legend.push_back({plot::LegendEntry::Kind::Patch, "βₗ", grey, {{}, 0, {}}});
  legend.push_back({plot::LegendEntry::Kind::Marker, "median ν (right axis)", plot::hex(0x000000), {plot::hex(0x000000), 1.4, {}}});
  legend.push_back({plot::LegendEntry::Kind::Line, "pertinent scale cⱼ", {}, {plot::hex(0x333333), 1.2, {5, 3}}});
  legend.push_back({plot::LegendEntry::Kind::Patch, "band bⱼ (alternate shading, grey edges)", bandShade, {edge, 0.8, {}}});
  fig.legend(80, 52, legend, Font{9.5, {}, false, HAlign::Left, VAlign::Baseline, 0}, 4);

  // Main panel: beta and median nu against t.
  const double x0 = 80, x1 = 780;
  const double tLo = cellOf(a.t, L - 1).first, tHi = cellOf(a.t, 0).second;
  const double bmax = finiteMax(r.beta), numax = finiteMax(nu);
  plot::Axis xt{tLo, tHi, plot::Scale::Log, "scale t (" + a.units + ", log axis)", {}};
  // Headroom above the tallest bar for the band names and, below them, the scales' labels.
  plot::Axis yb{0, bmax > 0 ? 1.45 * bmax : 1, plot::Scale::Linear, "pertinence βₗ", {}};
  plot::Axes& main = fig.axes({x0, 136, x1, 420}, xt, yb);
  main.setRight({0, numax > 0 ? 1.45 * numax : 1, plot::Scale::Linear, "median ν", {}});
  if (a.spacing > 0) main.setTop("t / spacing (spacing s = " + plot::formatNumber(a.spacing, 3) + " " + a.units + ")", 1 / a.spacing);
  for (size_t b = 0; b < c.bands.size(); ++b) {
    const LevelRange& band = c.bands[b];
    if (band.empty()) continue;
    const double lo = cellOf(a.t, size_t(band.last)).first, hi = cellOf(a.t, size_t(band.first)).second;
    if (b % 2 == 0) main.xSpan(lo, hi, bandShade);
    const double mid = std::sqrt(lo * hi);
    main.text(mid, yb.hi, "b" + std::to_string(b), Font{10, plot::hex(0x555555), true, HAlign::Centre, VAlign::Top, 0}, 0, 4);
  }
  for (size_t l = 0; l < L; ++l) {
    const auto [lo, hi] = cellOf(a.t, l);
    const double w = std::log(hi / lo);
    const plot::Colour col = c.k > 0 && l < c.cluster.size() ? plot::categorical(size_t(c.cluster[l])) : grey;
    if (r.beta[l] > 0) main.rect(lo * std::exp(0.12 * w), hi * std::exp(-0.12 * w), 0, r.beta[l], plot::withAlpha(col, 0.85));
  }
  // Band edges: between the last level of one band and the first of the next.
  for (size_t b = 0; b + 1 < c.bands.size(); ++b)
    if (!c.bands[b].empty()) main.vline(cellOf(a.t, size_t(c.bands[b].last)).first, {edge, 0.8, {}});
  main.line(a.t, nu, {plot::hex(0x000000), 1.4, {}}, plot::YSide::Right);
  main.markers(a.t, nu, plot::Marker::Circle, 4, plot::hex(0x000000), {{}, 0, {}}, plot::YSide::Right);
  for (size_t j = 0; j < c.centres.size(); ++j) {
    const plot::Colour col = plot::categorical(j);
    main.vline(c.centres[j], {col, 1.4, {5, 3}});
    main.text(c.centres[j], yb.hi, "c" + std::to_string(j + 1) + " = " + plot::formatNumber(c.centres[j], 3),
              Font{10, col, true, HAlign::Right, VAlign::Top, 90, plot::hex(0xffffff, 0.7)}, 3, 22);
  }

  // Lower panel: alpha_k against k (seed 002 Fig. 6, bottom row).
  const size_t K = c.alpha.size();
  if (K > 0) {
    plot::Axis xk{0.5, double(K) + 0.5, plot::Scale::Linear, "number of scales k", {}};
    for (size_t k = 1; k <= K; ++k) xk.ticks.push_back({double(k), std::to_string(k)});
    double amax = 1;
    for (double v : c.alpha)
      if (std::isfinite(v)) amax = std::max(amax, v);
    plot::Axes& low = fig.axes({x0, 505, x1, 645}, xk, {0, 1.15 * amax, plot::Scale::Linear, "αₖ = sₖ / sₖ₋₁", {}});
    std::vector<double> ks, threshold;
    for (size_t k = 1; k <= K; ++k) ks.push_back(double(k));
    for (size_t k = 1; k <= K; ++k) threshold.push_back(k == 1 ? NAN : 0.85 * std::pow(double(k - 1) / double(k), 2));
    low.line(ks, threshold, {plot::hex(0x888888), 1.2, {4, 3}});
    low.line(ks, c.alpha, {plot::hex(0x1f77b4), 1.5, {}});
    low.markers(ks, c.alpha, plot::Marker::Circle, 6, plot::hex(0x1f77b4));
    if (c.k >= 1 && size_t(c.k) <= K) {
      low.markers({double(c.k)}, {c.alpha[size_t(c.k) - 1]}, plot::Marker::Circle, 11, plot::hex(0xd62728, 0.9));
      // Beside the marker, on the side with room.
      const bool left = 2 * size_t(c.k) > K + 1;
      low.text(double(c.k), c.alpha[size_t(c.k) - 1], "chosen k = " + std::to_string(c.k),
               Font{10, plot::hex(0xd62728), true, left ? HAlign::Right : HAlign::Left, VAlign::Bottom, 0, plot::hex(0xffffff, 0.85)},
               left ? -8 : 8, -6);
    }
    const std::vector<plot::LegendEntry> lowLegend = {
        {plot::LegendEntry::Kind::Marker, "αₖ (seed 002 Eq. 7)", plot::hex(0x1f77b4), {plot::hex(0x1f77b4), 1.5, {}}},
        {plot::LegendEntry::Kind::Line, "no structure: 0.85 ((k−1)/k)²", {}, {plot::hex(0x888888), 1.2, {4, 3}}}};
    const Font lf{9.5, {}, false, HAlign::Left, VAlign::Baseline, 0};
    const plot::Rect box = fig.legendBox(0, 0, lowLegend, lf, 2);
    fig.legend(x1 - box.width(), 505 - 6 - box.height(), lowLegend, lf, 2);
  } else {
    fig.text((x0 + x1) / 2, 560, "β = 0 at every level: nothing to cluster (k = 0)",
             Font{11, plot::hex(0x555555), false, HAlign::Centre, VAlign::Middle, 0});
  }
  fig.save(path);
}

}  // namespace mscale::multiscale
