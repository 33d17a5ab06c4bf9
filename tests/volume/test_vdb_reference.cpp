// The column solid against a second implementation: OpenVDB's level set of the same mesh
// (tools::meshToLevelSet), ball moments summed voxel by voxel. First the reference itself on a
// sphere, then both on a real closed mesh (gargoyle_10k), vertex by vertex.
#include <gtest/gtest.h>

#include <cmath>

#include "lathe.h"
#include "mscale/io/scan_reader.h"
#include "mscale/volume/curvature.h"
#include "mscale/volume/vdb_solid.h"
#include "support/test_support.h"

using namespace mscale;

TEST(VdbReference, SphereCurvatureFromVoxels) {
  const PointSet s = lathe::sphere(1.0, 256);
  const double r = 0.2;
  const volume::VdbSolid solid(s.positions, s.faces, r / 24);
  double worst = 0;
  for (size_t v = 0; v < s.size(); v += 101) {
    const auto e = volume::curvatureFromMoments(
        solid.ballMoments({s.positions[3 * v], s.positions[3 * v + 1], s.positions[3 * v + 2]}, r), r);
    worst = std::max({worst, std::fabs(e.k1 - 1), std::fabs(e.k2 - 1), std::fabs(e.mean - 1)});
  }
  std::printf("OpenVDB voxels at r = R/5, h = r/24: largest error of k1, k2, H %.4f\n", worst);
  // Measured 8.9%: voxel centres alias both the ball and the surface in 3-D (the columns are
  // exact along one axis: 2% at h = r/32, tests/volume/test_integral_invariants.cpp).
  EXPECT_LT(worst, 0.1);
}

TEST(VdbReference, ColumnsAgreeWithVoxelsOnGargoyle) {
  MSCALE_REQUIRE_DATA(path, "meshes/gargoyle_10k.off");
  const PointSet g = io::readScan(path);
  volume::CurvatureOptions o;
  o.radii = {0.05};
  const auto f = volume::integralInvariantCurvature(RunContext(), g, path, o);
  const double r = f.radii[0];
  // The same centred frame as the columns (the bounding-box centre at the origin).
  const auto c = g.bounds().center();
  std::vector<double> P(g.positions.size());
  for (size_t i = 0; i < P.size(); ++i) P[i] = g.positions[i] - c[i % 3];
  const volume::VdbSolid solid(P, g.faces, r / 24);
  double dV = 0, dH = 0, dK = 0, scale = 0;
  size_t n = 0;
  for (size_t v = 0; v < g.size(); v += 97, ++n) {
    const auto m = solid.ballMoments({P[3 * v], P[3 * v + 1], P[3 * v + 2]}, r);
    const auto e = volume::curvatureFromMoments(m, r);
    const auto& c = f.estimates[v];
    dV += std::fabs(m.volume / (4 * M_PI * r * r * r / 3) - (8 / (3 * r) - c.mean) * M_PI * std::pow(r, 4) / 4 / (4 * M_PI * r * r * r / 3));
    dH += std::fabs(e.mean - c.mean);
    dK += std::fabs(e.k1 - c.k1) + std::fabs(e.k2 - c.k2);
    scale += std::fabs(c.k1) + std::fabs(c.k2);
  }
  dV /= double(n), dH /= double(n), dK /= scale;
  std::printf("gargoyle, r = 0.05 (unit box), %zu vertices: mean |dV| %.5f of the ball, mean |dH| %.4f (1/r = %.4f), "
              "sum|dk| / sum|k| %.4f\n", n, dV, dH, 1 / r, dK);
  // Measured once (this test's output, every 37th vertex): dV 0.0004 of the ball, dH 0.126
  // (0.2% of 1/r), sum|dk| / sum|k| 0.0081; bounds 3x.
  EXPECT_LT(dV, 0.0012);
  EXPECT_LT(dH, 0.0065 / r);
  EXPECT_LT(dK, 0.025);
}
