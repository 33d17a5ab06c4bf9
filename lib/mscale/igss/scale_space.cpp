#include "mscale/igss/scale_space.h"

#include <chrono>

#include <tbb/parallel_for.h>

#include "mscale/ricci/partitioned_flow.h"

namespace mscale::igss {

std::vector<double> curvatureLaplacian(const mesh::IntrinsicGeometry& geo, const std::vector<double>& K) {
  const mesh::SurfaceMesh& m = geo.mesh();
  std::vector<double> w(m.edgeCount()), out(m.vertexCount(), 0.0);
  tbb::parallel_for(size_t(0), w.size(), [&](size_t e) { w[e] = geo.cotanWeight(e); });
  // Per vertex over its edges in ascending id: each entry from one task, a fixed order.
  tbb::parallel_for(size_t(0), out.size(), [&](size_t v) {
    if (m.isBoundaryVertex(v) || m.isIsolated(v)) return;
    double s = 0;
    for (uint32_t e : m.vertexEdges(v)) s += w[e] * (K[v] - K[m.opposite(e, v)]);
    out[v] = s;
  });
  return out;
}

ScaleSpace buildScaleSpace(const mesh::SurfaceMesh& mesh, const std::vector<double>& lengths,
                           const ScaleSpaceOptions& o, const Interrupter& interrupter,
                           const std::function<void(size_t)>& onStep) {
  const auto start = std::chrono::steady_clock::now();
  ScaleSpace s;
  ricci::CirclePackingMetric metric = ricci::initialMetric(mesh, lengths);
  s.initialisation = metric.initialisation;
  ricci::RicciFlow flow(mesh, std::move(metric), o.scheme);
  flow.setDegeneration(o.degeneration);
  flow.setLocalErrorTolerance(o.stepTolerance);
  std::unique_ptr<ricci::PartitionedSolver> partitioned;
  if (o.partitions > 1) {
    partitioned = std::make_unique<ricci::PartitionedSolver>(mesh, o.partitions);
    flow.setSolver(partitioned.get());
  }
  size_t area = 0;
  for (size_t v = 0; v < mesh.vertexCount(); ++v)
    if (!mesh.isIsolated(v)) s.meanVertexArea += flow.geometry().mixedArea(v), ++area;
  s.meanVertexArea /= double(std::max<size_t>(area, 1));
  auto save = [&] {
    s.t.push_back(flow.time());
    s.curvature.push_back(flow.curvature());
    std::vector<double> r = curvatureLaplacian(flow.geometry(), flow.curvature());
    for (double& x : r) x *= flow.time();
    s.response.push_back(std::move(r));
  };
  save();
  for (size_t k = 1; k <= o.steps; ++k) {
    interrupter.check();
    // Each step aims at the scheduled time k dt; a step shortened by the step control is
    // made up by the next ones, so saved times stay on the schedule when the flow allows.
    const double goal = double(k) * o.dt;
    while (flow.time() < goal * (1 - 1e-12)) {
      interrupter.check();  // the step control may take many steps to reach the goal
      const ricci::StepReport r = flow.step(goal - flow.time());
      if (r.dt == 0) throw std::runtime_error("Ricci flow: no valid step at t = " + std::to_string(flow.time()));
      ++s.stepsTaken;
      s.halvings += r.halvings;
      s.degenerateFaces = r.degenerateFaces;
    }
    if (k % o.saveEvery == 0) save();
    if (onStep) onStep(k);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace mscale::igss
