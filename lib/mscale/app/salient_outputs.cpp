#include "mscale/app/salient_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mscale/app/curvature_store.h"
#include "mscale/core/json_writer.h"
#include "mscale/io/scan_writer.h"
#include "mscale/plot/figure.h"

namespace mscale::app {

using namespace salient;

std::array<uint8_t, 3> classColour(size_t c) {
  static const uint8_t palette[10][3] = {{228, 26, 28}, {55, 126, 184}, {77, 175, 74},  {152, 78, 163}, {255, 127, 0},
                                         {255, 215, 0}, {166, 86, 40},  {247, 129, 191}, {0, 206, 209}, {128, 128, 0}};
  const uint8_t* p = palette[c % 10];
  return {p[0], p[1], p[2]};
}

namespace {

plot::Colour colourOf(const std::array<uint8_t, 3>& c) { return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1}; }

void writeText(const std::string& path, const std::string& text) { io::writeTextFile(path, text); }

std::string radiusText(const ScaleResult& s, const SalientOptions& o, size_t si) {
  std::string t = "r = " + plot::formatNumber(s.radius, 4);
  if (o.curvature.normalisedRadii && si < o.curvature.radii.size())
    t += " (" + plot::formatNumber(o.curvature.radii[si], 4) + " of the unit box)";
  return t;
}

/// "1 class", "3 classes", "2 features".
std::string countOf(size_t n, const std::string& one) {
  const bool es = !one.empty() && one.back() == 's';
  return std::to_string(n) + " " + one + (n == 1 ? "" : es ? "es" : "s");
}

/// Features per class among the salient ones.
std::vector<size_t> classSizes(const ScaleResult& s) {
  std::vector<size_t> n(s.classes.k, 0);
  for (uint32_t l : s.classes.label)
    if (l < n.size()) ++n[l];
  return n;
}

/// The embedding (seed 001 Fig. 6b): MDS coordinates on equal axes, one colour per class, a
/// legend, the feature indices of features_sN.json beside the points when they stay legible.
void writeEmbeddingFigure(const std::string& path, const ScaleResult& s, const SalientOptions& o, size_t si) {
  const size_t S = s.embedding.size();
  plot::Figure fig(640, 600, "Embedding of the salient features at " + radiusText(s, o, si));
  const plot::Font sub{10, plot::hex(0x404040), false, plot::HAlign::Left, plot::VAlign::Baseline, 0};
  fig.text(16, 20, fig.title(), plot::Font{12.5, {}, true, plot::HAlign::Left, plot::VAlign::Baseline, 0});
  fig.text(16, 36, "classical MDS of 1 − R (R: correlation of spin images); " + countOf(S, "salient feature") + " in " +
                       countOf(s.classes.k, "class") + " (k-means, K by Pham's f(K))",
           sub);
  if (S <= 40) fig.text(16, 50, "numbers: the feature's index in features_s" + std::to_string(si) + ".json", sub);
  // Equal scales on both axes: MDS distances are the spin-image distances.
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  for (size_t i = 0; i < S; ++i)
    for (int k = 0; k < 2; ++k) {
      lo[k] = i == 0 ? s.embedding[i][size_t(k)] : std::min(lo[k], s.embedding[i][size_t(k)]);
      hi[k] = i == 0 ? s.embedding[i][size_t(k)] : std::max(hi[k], s.embedding[i][size_t(k)]);
    }
  const plot::Rect box{70, 64, 440, 540};
  double span[2] = {hi[0] - lo[0], hi[1] - lo[1]};
  const double unitPerPoint = std::max({span[0] / box.width(), span[1] / box.height(), 1e-12}) * 1.12;
  const double half[2] = {0.5 * unitPerPoint * box.width(), 0.5 * unitPerPoint * box.height()};
  const double mid[2] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])};
  plot::Axes& ax = fig.axes(box, {mid[0] - half[0], mid[0] + half[0], plot::Scale::Linear, "MDS coordinate 1", {}},
                            {mid[1] - half[1], mid[1] + half[1], plot::Scale::Linear, "MDS coordinate 2", {}});
  const auto sizes = classSizes(s);
  for (size_t c = 0; c < s.classes.k; ++c) {
    std::vector<double> x, y;
    for (size_t i = 0; i < S; ++i)
      if (s.classes.label[i] == c) x.push_back(s.embedding[i][0]), y.push_back(s.embedding[i][1]);
    ax.markers(x, y, plot::Marker::Circle, 9, colourOf(classColour(c)), {plot::hex(0x000000, 0.6), 0.6, {}});
  }
  if (S <= 40)
    for (size_t i = 0; i < S; ++i)
      ax.text(s.embedding[i][0], s.embedding[i][1], std::to_string(s.salient[i]),
              plot::Font{8.5, plot::hex(0x333333), false, plot::HAlign::Left, plot::VAlign::Bottom, 0}, 5, -3);
  std::vector<plot::LegendEntry> legend;
  for (size_t c = 0; c < s.classes.k; ++c)
    legend.push_back({plot::LegendEntry::Kind::Marker, "class " + std::to_string(c) + " (" + countOf(sizes[c], "feature") + ")",
                      colourOf(classColour(c)), {{}, 0, {}}});
  fig.legend(box.x1 + 16, box.y0, legend, plot::Font{10, {}, false, plot::HAlign::Left, plot::VAlign::Baseline, 0});
  fig.save(path);
}

/// The best view (seed 001 Fig. 9): the render, a legend of the classes and of "no feature",
/// a caption with the radius, the viewpoint and the up axis.
void writeViewFigure(const std::string& path, const PointSet& mesh, const ScaleResult& s, const SalientRun& run,
                     const SalientOptions& o, size_t si, const std::vector<double>& vertexClass) {
  const size_t V = mesh.size();
  std::vector<uint8_t> rgb(3 * V);
  for (size_t v = 0; v < V; ++v) {
    const auto c = vertexClass[v] >= 0 ? classColour(size_t(vertexClass[v])) : kNoFeatureColour;
    for (int k = 0; k < 3; ++k) rgb[3 * v + size_t(k)] = c[size_t(k)];
  }
  const auto [centre, radius] = boundingBall(mesh);
  const uint32_t best = s.views.order.front();
  const auto& d = s.views.directions[best];
  const Camera cam(centre, radius, d, o.renderResolution, run.up.vector());
  const int R = o.renderResolution;
  plot::Figure fig(R + kViewLegendWidth, kViewTitleHeight + R + kViewCaptionHeight,
                   "Best view of the salient features at " + radiusText(s, o, si));
  const plot::Font title{12, {}, true, plot::HAlign::Left, plot::VAlign::Baseline, 0};
  const plot::Font small{10, plot::hex(0x303030), false, plot::HAlign::Left, plot::VAlign::Baseline, 0};
  fig.text(10, 23, fig.title(), title);
  fig.image(R, R, renderView(mesh, rgb, cam), {0, double(kViewTitleHeight), double(R), double(kViewTitleHeight + R)});
  // The legend: as many classes as fit, then "no feature".
  const auto sizes = classSizes(s);
  const plot::Font lf{10, {}, false, plot::HAlign::Left, plot::VAlign::Baseline, 0};
  const size_t rows = size_t(std::max(2.0, std::floor((R - 12) / (1.5 * lf.size))));
  std::vector<plot::LegendEntry> legend;
  const size_t shown = std::min(s.classes.k, rows - 1 - (s.classes.k > rows - 1 ? 1 : 0));
  for (size_t c = 0; c < shown; ++c)
    legend.push_back({plot::LegendEntry::Kind::Patch, "class " + std::to_string(c) + " (" + countOf(sizes[c], "feature") + ")",
                      colourOf(classColour(c)), {plot::hex(0x000000, 0.5), 0.5, {}}});
  if (shown < s.classes.k)
    legend.push_back({plot::LegendEntry::Kind::Patch, "… " + std::to_string(s.classes.k - shown) + " more classes",
                      plot::hex(0xffffff), {plot::hex(0x000000, 0.5), 0.5, {}}});
  legend.push_back({plot::LegendEntry::Kind::Patch, "no feature", colourOf(kNoFeatureColour), {plot::hex(0x000000, 0.5), 0.5, {}}});
  fig.legend(R + 8, kViewTitleHeight + 4, legend, lf);
  // The caption, two lines under the render.
  const double y0 = kViewTitleHeight + R;
  fig.text(10, y0 + 18,
           radiusText(s, o, si) + "; " + countOf(s.salient.size(), "salient feature") + " in " + countOf(s.classes.k, "class") +
               "; coloured by class",
           small);
  char buf[256];
  std::snprintf(buf, sizeof buf, "viewpoint %u of %zu (visible saliency %s, the highest), direction (%.3f, %.3f, %.3f); up %s (%s)",
                best, s.views.directions.size(), plot::formatNumber(s.views.score[best], 4).c_str(), d[0], d[1], d[2],
                run.up.name().c_str(), run.upRule.c_str());
  fig.text(10, y0 + 36, buf, small);
  fig.save(path);
}

/// The folder's files per radius index N: STEM_sN.EXT. One list for the writers below and for
/// recognising an earlier run's files.
enum PerRadius { kFeatures, kEmbedding, kClasses, kViewpointsJson, kViewpointsPly, kView, kPerRadiusFiles };
constexpr const char* kStem[kPerRadiusFiles] = {"features", "embedding", "classes", "viewpoints", "viewpoints", "view"};
constexpr const char* kExtension[kPerRadiusFiles] = {"json", "svg", "ply", "json", "ply", "png"};

std::string perRadius(PerRadius file, size_t si) {
  return std::string(kStem[file]) + "_s" + std::to_string(si) + "." + kExtension[file];
}

/// A name salient writes: curvature.h5, salient.json, or STEM_sN.EXT of the list above.
bool isSalientFile(const std::string& name) {
  if (name == "curvature.h5" || name == "salient.json") return true;
  for (int f = 0; f < kPerRadiusFiles; ++f) {
    const std::string head = std::string(kStem[f]) + "_s", tail = std::string(".") + kExtension[f];
    if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
        name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
      continue;
    const std::string index = name.substr(head.size(), name.size() - head.size() - tail.size());
    if (std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; })) return true;
  }
  return false;
}

}  // namespace

void writeSalientOutputs(const std::string& dir, const io::StoreInfo& info, const PointSet& mesh, const SalientRun& run,
                         const SalientOptions& o) {
  // Built beside `dir` and moved into place at the end: a killed or failed run leaves no
  // folder of some files under the output's name.
  io::StagedFolder staged(dir);
  const std::string& out = staged.tempPath();
  writeCurvatureStore(out + "/curvature.h5", info, mesh, run.curvature);
  const size_t V = mesh.size();
  const auto [centre, radius] = boundingBall(mesh);
  JsonWriter summary;
  summary.beginObject().key("input").value(info.input).key("vertices").value(V);
  summary.key("up").value(run.up.name()).key("up_rule").value(run.upRule);
  summary.key("visibility_seconds").value(run.visibilitySeconds).key("scales").beginArray();
  for (size_t si = 0; si < run.scales.size(); ++si) {
    const ScaleResult& s = run.scales[si];
    const std::vector<int64_t> classOf = featureClasses(s);
    const std::vector<int32_t> classes = vertexClasses(s, V);
    const std::vector<double> vertexClass(classes.begin(), classes.end());
    JsonWriter j;
    j.beginObject().key("radius").value(s.radius).key("descriptors").value(s.descriptors.size());
    j.key("classes").value(s.classes.k).key("pham_f").beginArray();
    for (double f : s.classes.pham) j.value(f);
    j.endArray().key("features").beginArray();
    for (size_t f = 0; f < s.features.size(); ++f) {
      const Feature& F = s.features[f];
      j.beginObject().key("index").value(f).key("grade").value(F.grade).key("vertices").value(F.vertices.size());
      j.key("descriptors").value(F.descriptors.size()).key("seed_vertex").value(s.descriptors[F.descriptors.front()].centre);
      j.key("mean_curvature").value(F.meanCurvature).key("concave").value(F.concave).key("salient").value(F.salient);
      if (F.salient) {
        const size_t i = size_t(std::find(s.salient.begin(), s.salient.end(), uint32_t(f)) - s.salient.begin());
        j.key("class").value(classOf[f]).key("embedding").beginArray().value(s.embedding[i][0]).value(s.embedding[i][1]).endArray();
      }
      j.endObject();
    }
    j.endArray().endObject();
    writeText(out + "/" + perRadius(kFeatures, si), j.str() + "\n");
    writeEmbeddingFigure(out + "/" + perRadius(kEmbedding, si), s, o, si);

    PointSet cls;
    cls.positions = mesh.positions;
    cls.faces = mesh.faces;
    cls.attributes.push_back({"class", ScalarType::Int32, vertexClass});
    cls.attributes.push_back({"saliency", ScalarType::Float32, s.saliency});
    char radiusNote[128];
    std::snprintf(radiusNote, sizeof radiusNote, "radius: %.9g (input units), radius index %zu of %zu", s.radius, si,
                  run.scales.size());
    io::writeScanAtomically(out + "/" + perRadius(kClasses, si), cls,
             {"mscale salient: class of the salient feature (-1: none)", "command: " + info.command, radiusNote});

    JsonWriter vj;
    vj.beginObject().key("radius").value(s.radius).key("best").value(s.views.order.front()).key("ranking").beginArray();
    PointSet sphere;
    std::vector<double> score;
    for (uint32_t i : s.views.order) {
      const auto& d = s.views.directions[i];
      vj.beginObject().key("view").value(i).key("direction").beginArray().value(d[0]).value(d[1]).value(d[2]).endArray();
      vj.key("score").value(s.views.score[i]).endObject();
    }
    for (size_t i = 0; i < s.views.directions.size(); ++i) {
      const auto& d = s.views.directions[i];
      for (int k = 0; k < 3; ++k) sphere.positions.push_back(centre[size_t(k)] + 1.5 * radius * d[size_t(k)]);
      score.push_back(s.views.score[i]);
    }
    vj.endArray().endObject();
    writeText(out + "/" + perRadius(kViewpointsJson, si), vj.str() + "\n");
    sphere.attributes.push_back({"score", ScalarType::Float32, score});
    io::writeScanAtomically(out + "/" + perRadius(kViewpointsPly, si), sphere,
             {"mscale salient: viewpoints with their visible saliency", "command: " + info.command, radiusNote});

    writeViewFigure(out + "/" + perRadius(kView, si), mesh, s, run, o, si, vertexClass);

    summary.beginObject().key("radius").value(s.radius).key("descriptors").value(s.descriptors.size());
    summary.key("features").value(s.features.size()).key("salient").value(s.salient.size()).key("classes").value(s.classes.k);
    summary.key("best_view").value(s.views.order.front()).key("seconds").value(s.seconds).key("curvature_seconds");
    summary.value(run.curvature.seconds[si]).endObject();
  }
  summary.endArray().endObject();
  writeText(out + "/salient.json", summary.str() + "\n");
  staged.commit(isSalientFile);  // into an earlier run's folder: its files this run does not write go
}

}  // namespace mscale::app
