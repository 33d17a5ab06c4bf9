// QSlim (REFERENCE.md §h) and its saliency weighting (seed 000 §4.1): the face budget, a
// manifold result, and salient regions kept closer to the original than by plain QSlim.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "mscale/igss/saliency.h"
#include "mscale/igss/pipeline.h"
#include "mscale/io/scan_reader.h"
#include "mscale/simplify/quadric_simplify.h"
#include "support/test_support.h"

using namespace mscale;
using mesh::SurfaceMesh;

TEST(QuadricSimplify, ReachesTheBudgetAndStaysManifold) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");  // open, with boundary loops
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  simplify::SimplifyOptions o;
  o.targetFaces = 1000;
  const auto r = simplify::simplifyByQuadrics(p.positions, m, o);
  EXPECT_LE(r.faces.size(), 1000u);
  EXPECT_GE(r.faces.size(), 990u);  // a collapse removes one or two faces
  const SurfaceMesh out(r.positions.size() / 3, r.faces, "simplified");  // throws if not manifold
  EXPECT_EQ(out.isolatedCount(), 0u);
  EXPECT_EQ(out.eulerCharacteristic(), m.eulerCharacteristic());  // topology kept
  EXPECT_EQ(out.boundaryLoops().size(), m.boundaryLoops().size());
  // Plain QSlim keeps the surface: mean distance of the input vertices to the result, in
  // units of the input's mean edge length (measured 2026-12-12: 0.041).
  double meanEdge = 0;
  for (size_t e = 0; e < m.edgeCount(); ++e) {
    const double* a = &p.positions[3 * m.edge(e)[0]];
    const double* b = &p.positions[3 * m.edge(e)[1]];
    meanEdge += std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  }
  meanEdge /= double(m.edgeCount());
  std::vector<double> sample;
  for (size_t v = 0; v < p.size(); v += 10) sample.insert(sample.end(), &p.positions[3 * v], &p.positions[3 * v] + 3);
  const double d = simplify::meanDistanceToMesh(sample, r.positions, r.faces);
  std::printf("neutral.ply to 1000 faces: mean distance %.4g mean edges\n", d / meanEdge);
  EXPECT_LT(d, 0.5 * meanEdge);
}

namespace {
/// Mean distance to the simplified mesh over the most salient 10% of the vertices, with plain
/// and with saliency-weighted quadrics.
std::pair<double, double> salientDistances(const std::string& path, size_t faces) {
  const PointSet p = io::readScan(path);
  igss::IgssOptions o;
  const auto run = igss::runIgss(RunContext(), p, path, o);
  const SurfaceMesh m(p.size(), p.faces, path, SurfaceMesh::Isolated::Ignore);
  std::vector<double> sorted = run.saliency;
  std::sort(sorted.begin(), sorted.end());
  const double cut = sorted[size_t(0.9 * double(sorted.size()))];
  std::vector<double> salient;
  for (size_t v = 0; v < p.size(); ++v)
    if (run.saliency[v] >= cut && run.saliency[v] > 0 && !m.isIsolated(v))
      salient.insert(salient.end(), &p.positions[3 * v], &p.positions[3 * v] + 3);
  simplify::SimplifyOptions plain, weighted;
  plain.targetFaces = weighted.targetFaces = faces;
  weighted.vertexWeights = igss::simplificationWeights(run.saliency);
  const auto a = simplify::simplifyByQuadrics(p.positions, m, plain);
  const auto b = simplify::simplifyByQuadrics(p.positions, m, weighted);
  EXPECT_LE(a.faces.size(), faces);
  EXPECT_LE(b.faces.size(), faces);
  return {simplify::meanDistanceToMesh(salient, a.positions, a.faces), simplify::meanDistanceToMesh(salient, b.positions, b.faces)};
}
}  // namespace

TEST(QuadricSimplify, SaliencyWeightingKeepsSalientRegionsCloser) {
  for (const char* name : {"meshes/bun_zipper.ply", "meshes/armadillo_50k.obj"}) {
    MSCALE_REQUIRE_DATA(path, name);
    const auto [plain, weighted] = salientDistances(path, 2000);
    std::printf("%s to 2000 faces, mean distance over the 10%% most salient vertices: plain %.4g, weighted %.4g (%.2fx)\n",
                name, plain, weighted, plain / weighted);
    // Measured 2026-12-12: bun_zipper 1.10x closer, armadillo_50k 1.22x.
    EXPECT_LT(weighted, 0.95 * plain) << name;
  }
}
