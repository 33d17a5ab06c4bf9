#include "mscale/salient/pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <tbb/parallel_for.h>

#include "mscale/core/error.h"
#include "mscale/core/json_writer.h"
#include "mscale/core/progress.h"
#include "mscale/io/png_writer.h"
#include "mscale/io/scan_writer.h"
#include "mscale/mesh/surface_mesh.h"
#include "mscale/volume/curvature_store.h"

namespace mscale::salient {

SalientRun runSalient(const PointSet& in, const std::string& name, const SalientOptions& o) {
  // Before the curvature: descriptors grow along mesh edges, so a cloud would give no feature.
  if (in.faces.empty())
    throw InputError(name, "no faces: salient features need a triangle mesh (descriptors grow along its edges); "
                           "`mscale curvature` takes oriented point clouds");
  SalientRun run;
  Progress progress("salient curvature", o.curvature.radii.size(), "radii", o.quiet);
  size_t reported = 0;
  run.curvature = volume::integralInvariantCurvature(in, name, o.curvature, [&](size_t done) {
    progress.add(done - reported);
    reported = done;
  });
  progress.finish();
  const mesh::SurfaceMesh m(in.size(), in.faces, name, mesh::SurfaceMesh::Isolated::Ignore);
  const std::vector<double> area = vertexAreas(m, in.positions);
  const size_t V = in.size(), R = run.curvature.radii.size();
  const auto tv = std::chrono::steady_clock::now();
  const ViewVisibility visibility = viewVisibility(in, o.viewpoints, o.viewResolution);
  run.visibilitySeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count();
  for (size_t ri = 0; ri < R; ++ri) {
    const auto t0 = std::chrono::steady_clock::now();
    ScaleResult s;
    s.radius = run.curvature.radii[ri];
    std::vector<volume::CurvatureEstimate> est(V);
    for (size_t v = 0; v < V; ++v) est[v] = run.curvature.estimates[v * R + ri];
    s.descriptors = growDescriptors(m, in.positions, est, s.radius, o.descriptors);
    s.features = extractFeatures(m, s.descriptors, est, area, s.radius, o.features);
    for (size_t f = 0; f < s.features.size(); ++f)
      if (s.features[f].salient) s.salient.push_back(uint32_t(f));
    // Spin images about each salient feature's seed vertex, its normal at this radius.
    const size_t S = s.salient.size();
    std::vector<std::vector<double>> images(S);
    tbb::parallel_for(size_t(0), S, [&](size_t i) {
      const Feature& f = s.features[s.salient[i]];
      const uint32_t c = s.descriptors[f.descriptors.front()].centre;
      const std::array<double, 3> p = {in.positions[3 * c], in.positions[3 * c + 1], in.positions[3 * c + 2]};
      double support = 0;
      std::vector<double> w(f.vertices.size());
      for (size_t k = 0; k < f.vertices.size(); ++k) {
        const double* x = &in.positions[3 * size_t(f.vertices[k])];
        support = std::max(support, std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]));
        w[k] = area[f.vertices[k]];
      }
      if (!(support > 0)) support = s.radius;  // a one-vertex feature
      images[i] = spinImage(in.positions, f.vertices, w, p, est[c].normal, support * (1 + 1e-9), o.spin);
    });
    s.distance.assign(S * S, 0.0);
    for (size_t i = 0; i < S; ++i)
      for (size_t j = i + 1; j < S; ++j) s.distance[i * S + j] = s.distance[j * S + i] = 1 - spinCorrelation(images[i], images[j]);
    s.embedding = classicalMds(s.distance, S);
    s.classes = kMeansPham(s.embedding, o.kMax);
    s.saliency = vertexSaliency(V, s.features);
    s.views = rankViewpoints(visibility, s.saliency);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.scales.push_back(std::move(s));
  }
  return run;
}

namespace {
const uint8_t kPalette[10][3] = {{228, 26, 28},  {55, 126, 184}, {77, 175, 74},  {152, 78, 163}, {255, 127, 0},
                                 {255, 215, 0},  {166, 86, 40},  {247, 129, 191}, {0, 206, 209}, {128, 128, 0}};

void writeText(const std::string& path, const std::string& text) {
  io::AtomicFile f(path);
  std::ofstream out(f.tempPath(), std::ios::binary);
  out << text;
  out.close();
  if (!out) throw IoError(path, "cannot write");
  f.commit();
}

void writePly(const std::string& path, const PointSet& p, const std::vector<std::string>& comments) {
  io::ScanLayout layout;
  layout.points = p.size();
  layout.faces = p.faces.size();
  layout.comments = comments;
  for (const auto& a : p.attributes) layout.attributes.emplace_back(a.name, a.type);
  io::AtomicFile atomic(path);
  auto w = io::createPlyWriter(atomic.tempPath(), layout);
  w->write(p);
  if (!p.faces.empty()) w->writeFaces(p.faces);
  w->close();
  atomic.commit();
}

/// A scatter plot of the embedding, one colour per class, feature index as a label.
std::string scatterSvg(const ScaleResult& s) {
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  for (const auto& x : s.embedding)
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], x[size_t(k)]), hi[k] = std::max(hi[k], x[size_t(k)]);
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-12});
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"520\" height=\"560\" font-family=\"sans-serif\">\n"
                    "<rect width=\"520\" height=\"560\" fill=\"white\"/>\n";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<text x=\"10\" y=\"20\" font-size=\"14\">salient features, r = %.4g: classical MDS of 1 - R(spin images), %zu "
                "classes</text>\n",
                s.radius, s.classes.k);
  svg += buf;
  for (size_t i = 0; i < s.embedding.size(); ++i) {
    const double x = 30 + 460 * (s.embedding[i][0] - lo[0]) / span, y = 530 - 460 * (s.embedding[i][1] - lo[1]) / span;
    const auto* c = kPalette[s.classes.label[i] % 10];
    std::snprintf(buf, sizeof buf,
                  "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6\" fill=\"rgb(%d,%d,%d)\"/><text x=\"%.1f\" y=\"%.1f\" "
                  "font-size=\"10\">%zu</text>\n",
                  x, y, c[0], c[1], c[2], x + 7, y - 7, size_t(s.salient[i]));
    svg += buf;
  }
  return svg + "</svg>\n";
}
}  // namespace

void writeSalientOutputs(const std::string& dir, const io::StoreInfo& info, const PointSet& mesh, const SalientRun& run,
                         const SalientOptions& o) {
  std::filesystem::create_directories(dir);
  volume::writeCurvatureStore(dir + "/curvature.h5", info, mesh, run.curvature);
  const size_t V = mesh.size();
  const auto [centre, radius] = boundingBall(mesh);
  JsonWriter summary;
  summary.beginObject().key("input").value(info.input).key("vertices").value(V);
  summary.key("visibility_seconds").value(run.visibilitySeconds).key("scales").beginArray();
  for (size_t si = 0; si < run.scales.size(); ++si) {
    const ScaleResult& s = run.scales[si];
    const std::string tag = "_s" + std::to_string(si);
    std::vector<int64_t> classOf(s.features.size(), -1);
    for (size_t i = 0; i < s.salient.size(); ++i) classOf[s.salient[i]] = int64_t(s.classes.label[i]);
    // Per-vertex class: that of the best-graded salient feature holding the vertex.
    std::vector<double> vertexClass(V, -1.0);
    for (size_t f = 0; f < s.features.size(); ++f)
      if (s.features[f].salient)
        for (uint32_t v : s.features[f].vertices)
          if (vertexClass[v] < 0) vertexClass[v] = double(classOf[f]);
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
    writeText(dir + "/features" + tag + ".json", j.str() + "\n");
    writeText(dir + "/embedding" + tag + ".svg", scatterSvg(s));

    PointSet cls;
    cls.positions = mesh.positions;
    cls.faces = mesh.faces;
    cls.attributes.push_back({"class", ScalarType::Int32, vertexClass});
    cls.attributes.push_back({"saliency", ScalarType::Float32, s.saliency});
    char radiusNote[128];
    std::snprintf(radiusNote, sizeof radiusNote, "radius: %.9g (input units), radius index %zu of %zu", s.radius, si,
                  run.scales.size());
    writePly(dir + "/classes" + tag + ".ply", cls,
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
    writeText(dir + "/viewpoints" + tag + ".json", vj.str() + "\n");
    sphere.attributes.push_back({"score", ScalarType::Float32, score});
    writePly(dir + "/viewpoints" + tag + ".ply", sphere,
             {"mscale salient: viewpoints with their visible saliency", "command: " + info.command, radiusNote});

    std::vector<uint8_t> rgb(3 * V, 190);
    for (size_t v = 0; v < V; ++v)
      if (vertexClass[v] >= 0)
        for (int k = 0; k < 3; ++k) rgb[3 * v + size_t(k)] = kPalette[size_t(vertexClass[v]) % 10][k];
    const Camera cam(centre, radius, s.views.directions[s.views.order.front()], o.renderResolution);
    io::writePng(dir + "/view" + tag + ".png", o.renderResolution, o.renderResolution, renderView(mesh, rgb, cam));

    summary.beginObject().key("radius").value(s.radius).key("descriptors").value(s.descriptors.size());
    summary.key("features").value(s.features.size()).key("salient").value(s.salient.size()).key("classes").value(s.classes.k);
    summary.key("best_view").value(s.views.order.front()).key("seconds").value(s.seconds).key("curvature_seconds");
    summary.value(run.curvature.seconds[si]).endObject();
  }
  summary.endArray().endObject();
  writeText(dir + "/salient.json", summary.str() + "\n");
}

}  // namespace mscale::salient
