#include "mscale/igss/pipeline.h"

#include <memory>

#include "mscale/core/error.h"
#include "mscale/core/progress.h"
#include "mscale/igss/saliency.h"
#include "mscale/mesh/embedding.h"

namespace mscale::igss {

static IgssRun runIgssInArena(const RunContext& context, const PointSet& points, const std::string& source,
                              const IgssOptions& o) {
  if (points.faces.empty()) throw InputError(source, "no faces: `mscale igss` needs a triangle mesh");
  const mesh::SurfaceMesh m(points.size(), points.faces, source, mesh::SurfaceMesh::Isolated::Ignore);
  const std::vector<double> lengths = mesh::edgeLengths(m, points.positions);
  for (size_t e = 0; e < lengths.size(); ++e)
    if (!(lengths[e] > 0))
      throw InputError(source, "edge " + std::to_string(m.edge(e)[0]) + "-" + std::to_string(m.edge(e)[1]) +
                                   " has length 0 (coincident vertices)");
  std::unique_ptr<mesh::IntrinsicGeometry> inputMetric;
  try {
    inputMetric = std::make_unique<mesh::IntrinsicGeometry>(m, lengths);
  } catch (const mesh::DegenerateFace& e) {  // collinear vertices (zero lengths were refused above)
    throw InputError(source, "face " + std::to_string(e.face) + " " + e.reason + " (degenerate face: collinear vertices)");
  }
  const mesh::IntrinsicGeometry& input = *inputMetric;
  IgssRun run;
  run.scheme = o.flow.scheme == ricci::TimeScheme::LinearlyImplicit ? "implicit" : "explicit";
  run.partitions = o.flow.partitions;
  {
    Progress progress(context, "igss flow", o.flow.steps, "steps");
    size_t last = 0;
    run.space = buildScaleSpace(m, lengths, o.flow, context.interrupter(),
                                [&](size_t done) { progress.add(done - last), last = done; });
    progress.finish();
  }
  run.keypoints = detectKeypoints(m, run.space, o.keypoints);
  run.saliency = saliencyMap(input, run.keypoints);
  return run;
}

IgssRun runIgss(const RunContext& context, const PointSet& points, const std::string& source, const IgssOptions& o) {
  return context.run([&] { return runIgssInArena(context, points, source, o); });
}

}  // namespace mscale::igss
