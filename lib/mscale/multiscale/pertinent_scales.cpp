#include "mscale/multiscale/pertinent_scales.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "mscale/core/error.h"
#include "mscale/core/json_writer.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/png_writer.h"
#include "mscale/io/scan_writer.h"

namespace mscale::multiscale {

Analysis openAnalysis(const std::string& path) {
  io::StoreReader r(path);
  if (!r.hasAttribute("/", "complete") || r.intAttribute("/", "complete") != 1)
    throw InputError(path, "the file is not marked complete (an interrupted run?)");
  for (const char* d : {"/scales/t", "/points/position", "/pertinence/beta", "/multiscale/displacement"})
    if (!r.has(d)) throw InputError(path, std::string("no ") + d + ": not an `mscale analyze` output");
  Analysis a;
  a.path = path;
  a.t = r.readDouble("/scales/t");
  a.spacing = r.hasAttribute("/scales/t", "spacing") ? r.doubleAttribute("/scales/t", "spacing") : 0.0;
  a.positions = r.readDouble("/points/position");
  const auto dims = r.dims("/pertinence/beta");
  if (dims.size() != 2 || dims[0] != a.points() || dims[1] != a.t.size())
    throw InputError(path, "/pertinence/beta is not N x L");
  return a;
}

std::vector<double> accumulatePertinence(const std::string& path, const std::vector<uint32_t>& members, size_t L) {
  io::StoreReader r(path);
  const uint64_t n = r.dims("/pertinence/beta")[0];
  std::vector<double> beta(L, 0.0);
  constexpr uint64_t kBlock = 1 << 16;
  size_t m = 0;
  while (m < members.size()) {
    const uint64_t row0 = members[m] / kBlock * kBlock, rows = std::min(kBlock, n - row0);
    const auto block = r.readFloat("/pertinence/beta", row0, rows);
    for (; m < members.size() && members[m] < row0 + rows; ++m) {
      const float* b = &block[(members[m] - row0) * L];
      for (size_t l = 0; l < L; ++l)
        if (std::isfinite(b[l])) beta[l] += double(b[l]);
    }
  }
  return beta;
}

RegionScales regionScales(const Analysis& a, const Region& roi, const ScaleClusterParams& params) {
  RegionScales out;
  out.region = roi.describe();
  const auto res = roi.resolve(a.positions.data(), a.points());
  out.regionPoints = res.members.size();
  out.maxMatchDistance = res.maxMatchDistance;
  if (res.members.empty()) throw UsageError("--roi " + roi.describe() + ": the region holds no point of " + a.path);
  const auto t0 = std::chrono::steady_clock::now();
  out.beta = accumulatePertinence(a.path, res.members, a.t.size());
  ScaleClusterParams p = params;
  p.negligibleMass = std::max(p.negligibleMass, 1e-9 * double(out.regionPoints));
  out.clusters = findPertinentScales(a.t, out.beta, p);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

/// Both panels as rectangles and polylines in a [0,1] x [0,1] box each, drawn by an SVG or a
/// raster back end, so the two formats show the same figure.
struct Figure {
  struct Rect {
    double x0, y0, x1, y1;  // figure pixels
    const char* colour;
  };
  std::vector<Rect> rects;
  struct Text {
    double x, y;
    std::string s;
    bool middle;
  };
  std::vector<Text> texts;
  int width = 720, height = 560;
};

Figure buildFigure(const Analysis& a, const RegionScales& r) {
  Figure f;
  const ScaleClusters& c = r.clusters;
  const size_t L = a.t.size();
  // Panel 1: beta_l against log t (levels are log-spaced), bars coloured by cluster.
  const double px0 = 70, px1 = 690, py0 = 40, py1 = 280;
  double bmax = 0;
  for (double b : r.beta) bmax = std::max(bmax, b);
  if (!(bmax > 0)) bmax = 1;
  const double lt0 = std::log(a.t.back()), lt1 = std::log(a.t.front());
  auto xOf = [&](double t) { return px0 + (lt1 > lt0 ? (std::log(t) - lt0) / (lt1 - lt0) : 0.5) * (px1 - px0); };
  const double barW = (px1 - px0) / double(std::max<size_t>(L, 1)) * 0.8;
  f.rects.push_back({px0, py1, px1, py1 + 1, "#000000"});
  f.rects.push_back({px0, py0, px0 + 1, py1, "#000000"});
  for (size_t l = 0; l < L; ++l) {
    const double x = xOf(a.t[l]), h = r.beta[l] / bmax * (py1 - py0);
    const char* col = c.k > 0 ? kColours[size_t(c.cluster[l]) % 8] : "#888888";
    f.rects.push_back({x - barW / 2, py1 - h, x + barW / 2, py1, col});
  }
  for (size_t j = 0; j < c.centres.size(); ++j) {
    const double x = xOf(c.centres[j]);
    f.rects.push_back({x - 1, py0, x + 1, py1, "#000000"});
    char b[64];
    std::snprintf(b, sizeof b, "c%zu", j + 1);
    f.texts.push_back({x, py0 - 6, b, true});
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "beta_l over %zu scales (log axis %.3g .. %.3g), region: %zu points", L, a.t.back(),
                a.t.front(), r.regionPoints);
  f.texts.push_back({px0, 22, buf, false});
  // Panel 2: alpha_k for k = 1..k_max.
  const double qx0 = 70, qx1 = 690, qy0 = 340, qy1 = 520;
  f.rects.push_back({qx0, qy1, qx1, qy1 + 1, "#000000"});
  f.rects.push_back({qx0, qy0, qx0 + 1, qy1, "#000000"});
  const size_t K = c.alpha.size();
  for (size_t k = 0; k < K; ++k) {
    const double x = qx0 + (double(k) + 0.5) / double(std::max<size_t>(K, 1)) * (qx1 - qx0);
    const double h = std::min(1.0, std::max(0.0, c.alpha[k])) * (qy1 - qy0);
    f.rects.push_back({x - 18, qy1 - h, x + 18, qy1, int(k + 1) == c.k ? "#d62728" : "#7f7f7f"});
    std::snprintf(buf, sizeof buf, "%zu", k + 1);
    f.texts.push_back({x, qy1 + 16, buf, true});
  }
  std::snprintf(buf, sizeof buf, "alpha_k = s_k / s_(k-1) (axis 0..1); chosen k = %d", c.k);
  f.texts.push_back({qx0, qy0 - 14, buf, false});
  return f;
}

void writeSvg(const std::string& path, const Figure& f) {
  std::string s;
  char b[256];
  std::snprintf(b, sizeof b,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\">\n"
                "<rect width=\"100%%\" height=\"100%%\" fill=\"#ffffff\"/>\n",
                f.width, f.height, f.width, f.height);
  s += b;
  for (const auto& r : f.rects) {
    std::snprintf(b, sizeof b, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n", r.x0, r.y0,
                  r.x1 - r.x0, r.y1 - r.y0, r.colour);
    s += b;
  }
  for (const auto& t : f.texts) {
    std::snprintf(b, sizeof b, "<text x=\"%.2f\" y=\"%.2f\" font-family=\"sans-serif\" font-size=\"13\"%s>", t.x, t.y,
                  t.middle ? " text-anchor=\"middle\"" : "");
    for (char ch : t.s) s += ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : ch == '&' ? "&amp;" : std::string(1, ch);
    s += "</text>\n";
  }
  s += "</svg>\n";
  io::AtomicFile out(path);
  FILE* fp = std::fopen(out.tempPath().c_str(), "wb");
  if (!fp || std::fwrite(s.data(), 1, s.size(), fp) != s.size() || std::fclose(fp) != 0)
    throw IoError(path, "cannot write the figure");
  out.commit();
}

void writePngFigure(const std::string& path, const Figure& f) {
  std::vector<uint8_t> rgb(size_t(f.width) * size_t(f.height) * 3, 255);
  for (const auto& r : f.rects) {
    unsigned col = 0;
    std::sscanf(r.colour + 1, "%x", &col);
    const int x0 = std::max(0, int(std::floor(r.x0))), x1 = std::min(f.width, int(std::ceil(r.x1)));
    const int y0 = std::max(0, int(std::floor(r.y0))), y1 = std::min(f.height, int(std::ceil(r.y1)));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        uint8_t* p = &rgb[(size_t(y) * size_t(f.width) + size_t(x)) * 3];
        p[0] = uint8_t(col >> 16), p[1] = uint8_t(col >> 8), p[2] = uint8_t(col);
      }
  }
  // Text is left to the SVG; the raster shows the bars, the centres and the chosen k in red.
  io::writePng(path, f.width, f.height, rgb);
}

}  // namespace

void writeScalesFigure(const std::string& path, const Analysis& a, const RegionScales& r) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (auto& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  const Figure f = buildFigure(a, r);
  if (ext == "svg") writeSvg(path, f);
  else if (ext == "png") writePngFigure(path, f);
  else throw UsageError("--plot " + path + ": the figure is written as .svg or .png");
}

}  // namespace mscale::multiscale
