#include "mscale/salient/pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <tbb/parallel_for.h>

#include "mscale/core/error.h"
#include "mscale/core/progress.h"
#include "mscale/mesh/surface_mesh.h"

namespace mscale::salient {

static SalientRun runSalientInArena(const RunContext& context, const PointSet& in, const std::string& name,
                                    const SalientOptions& o) {
  // Before the curvature: descriptors grow along mesh edges, so a cloud would give no feature.
  if (in.faces.empty())
    throw InputError(name, "no faces: salient features need a triangle mesh (descriptors grow along its edges); "
                           "`mscale curvature` takes oriented point clouds");
  SalientRun run;
  if (o.up) {
    run.up = *o.up;
    run.upRule = "--up";
  } else {
    const AutoUp a = autoUpAxis(in);
    run.up = a.up;
    run.upRule = a.convention ? "auto: the +y convention" : "auto: the side it stands on";
  }
  Progress progress(context, "salient curvature", o.curvature.radii.size(), "radii");
  size_t reported = 0;
  run.curvature = volume::integralInvariantCurvature(context, in, name, o.curvature, [&](size_t done) {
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
    context.checkInterrupt();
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

SalientRun runSalient(const RunContext& context, const PointSet& in, const std::string& name, const SalientOptions& o) {
  return context.run([&] { return runSalientInArena(context, in, name, o); });
}

std::vector<int64_t> featureClasses(const ScaleResult& s) {
  std::vector<int64_t> classOf(s.features.size(), -1);
  for (size_t i = 0; i < s.salient.size(); ++i) classOf[s.salient[i]] = int64_t(s.classes.label[i]);
  return classOf;
}

std::vector<int32_t> vertexClasses(const ScaleResult& s, size_t vertices) {
  const std::vector<int64_t> classOf = featureClasses(s);
  std::vector<int32_t> out(vertices, -1);
  for (size_t f = 0; f < s.features.size(); ++f)  // by decreasing grade: the best one claims a vertex
    if (s.features[f].salient)
      for (uint32_t v : s.features[f].vertices)
        if (out[v] < 0) out[v] = int32_t(classOf[f]);
  return out;
}

}  // namespace mscale::salient
