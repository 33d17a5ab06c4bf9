// The IGSS pipeline (seed 000 §3-§4.1): keypoints invariant under rigid motion and uniform
// scaling, the saliency map against independent bounds, what the discrete flow guarantees
// (monotone curvature residual) and what it does not (causality, measured), the store and CLI.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "mscale/igss/keypoints.h"
#include "mscale/igss/saliency.h"
#include "mscale/igss/scale_space.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/mesh/embedding.h"
#include "support/test_support.h"

using namespace mscale;
using mesh::SurfaceMesh;

namespace {
igss::ScaleSpaceOptions shortFlow() {
  igss::ScaleSpaceOptions o;
  o.steps = 40;
  o.dt = 0.01;
  o.saveEvery = 4;
  return o;
}

std::set<std::pair<uint32_t, uint32_t>> keypointSet(const std::vector<igss::Keypoint>& k) {
  std::set<std::pair<uint32_t, uint32_t>> s;
  for (const auto& p : k) s.insert({p.vertex, p.scaleIndex});
  return s;
}
}  // namespace

TEST(Keypoints, InvariantUnderRigidMotionAndUniformScaling) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  // A rotation about (1, 2, 2)/3 by 0.7 rad, a scale of 3.7 and a UTM-sized translation.
  const double ax[3] = {1 / 3.0, 2 / 3.0, 2 / 3.0}, c = std::cos(0.7), s = std::sin(0.7), k = 3.7;
  double R[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double cross = (i == j) ? 0 : ((j == (i + 1) % 3) ? -ax[3 - i - j] : ax[3 - i - j]);
      R[i][j] = (i == j ? c : 0) + (1 - c) * ax[i] * ax[j] + s * cross;
    }
  std::vector<double> moved(p.positions.size());
  for (size_t v = 0; v < p.size(); ++v)
    for (int i = 0; i < 3; ++i) {
      double x = 0;
      for (int j = 0; j < 3; ++j) x += R[i][j] * p.positions[3 * v + size_t(j)];
      moved[3 * v + size_t(i)] = k * x + (i == 0 ? 5e5 : i == 1 ? 5e6 : 100);
    }
  const auto a = igss::buildScaleSpace(m, mesh::edgeLengths(m, p.positions), shortFlow(), Interrupter());
  const auto b = igss::buildScaleSpace(m, mesh::edgeLengths(m, moved), shortFlow(), Interrupter());
  const auto ka = igss::detectKeypoints(m, a), kb = igss::detectKeypoints(m, b);
  ASSERT_GT(ka.size(), 50u);
  const auto sa = keypointSet(ka), sb = keypointSet(kb);
  size_t common = 0;
  for (const auto& x : sa) common += sb.count(x);
  // Lengths differ by rounding only (at 5e6 a double keeps ~1e-9 of a coordinate, so edge
  // lengths agree to ~1e-10 relative); only near-ties could flip a keypoint: none may.
  EXPECT_EQ(sa, sb) << common << " common of " << sa.size() << " / " << sb.size();
  // Radii scale with the mesh, t and responses do not.
  for (size_t i = 0; i < std::min(ka.size(), kb.size()); ++i) {
    if (ka[i].vertex != kb[i].vertex) continue;
    EXPECT_NEAR(kb[i].radius, k * ka[i].radius, 1e-9 * kb[i].radius);
    EXPECT_NEAR(kb[i].response, ka[i].response, 1e-6 * std::fabs(ka[i].response) + 1e-12);
  }
}

TEST(Saliency, WithinIndependentBoundsOfTheKeypointSupports) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  const auto l = mesh::edgeLengths(m, p.positions);
  const auto space = igss::buildScaleSpace(m, l, shortFlow(), Interrupter());
  const auto kp = igss::detectKeypoints(m, space);
  const mesh::IntrinsicGeometry g(m, l);
  const auto S = igss::saliencyMap(g, kp);
  // A geodesic distance is at least the Euclidean one: a vertex farther (in space) than R from
  // every keypoint whose strength exceeds its saliency must not have been reached by it; and
  // every keypoint's own vertex carries at least its strength.
  size_t checked = 0;
  for (const auto& k : kp) EXPECT_GE(S[k.vertex], std::fabs(k.response));
  for (size_t v = 0; v < m.vertexCount(); v += 7) {
    double bound = 0;  // the largest strength of a keypoint within Euclidean distance R
    for (const auto& k : kp) {
      const double* a = &p.positions[3 * v];
      const double* b = &p.positions[3 * k.vertex];
      if (std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) <= k.radius * (1 + 1e-12)) bound = std::max(bound, std::fabs(k.response));
    }
    EXPECT_LE(S[v], bound) << v;
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
  size_t reached = 0;
  for (double x : S) reached += x > 0;
  EXPECT_GT(reached, m.vertexCount() / 10);
}

TEST(RicciFlow, CurvatureResidualNeverGrowsAndCausalityIsMeasured) {
  // What the discrete flow guarantees: it is the gradient flow of a convex energy, so the
  // gradient |K_hat - K| over the free vertices cannot grow (for the implicit step:
  // (I + dt L)^-1 with L positive semi-definite is a contraction to first order). What it
  // does not: Theorem 1's causality (no new extrema, max K never grows) holds for the smooth
  // flow; the discrete L is not an M-matrix (negative power-centre weights), so new extrema may
  // appear. Measured and printed here; reported in the issue note.
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  ricci::RicciFlow flow(m, ricci::initialMetric(m, mesh::edgeLengths(m, p.positions)));
  auto residual = [&] {
    double r = 0;
    for (size_t v = 0; v < m.vertexCount(); ++v)
      if (flow.freeVertices()[v]) r += (flow.target()[v] - flow.curvature()[v]) * (flow.target()[v] - flow.curvature()[v]);
    return r;
  };
  auto extremes = [&] {
    double hi = -1e300, lo = 1e300;
    for (size_t v = 0; v < m.vertexCount(); ++v)
      if (flow.freeVertices()[v]) hi = std::max(hi, flow.curvature()[v]), lo = std::min(lo, flow.curvature()[v]);
    return std::make_pair(hi, lo);
  };
  double last = residual();
  auto [hi0, lo0] = extremes();
  size_t maxGrew = 0, minFell = 0, grew = 0;
  for (int s = 0; s < 100; ++s) {
    const auto [hiBefore, loBefore] = extremes();
    ASSERT_GT(flow.step(0.02).dt, 0.0);
    const double r = residual();
    if (r > last * (1 + 1e-9)) ++grew;
    last = r;
    const auto [hi, lo] = extremes();
    maxGrew += hi > hiBefore;
    minFell += lo < loBefore;
  }
  const auto [hi1, lo1] = extremes();
  std::printf("causality on neutral.ply, 100 implicit steps of 0.02: max K %.4g -> %.4g (grew in %zu steps), "
              "min K %.4g -> %.4g (fell in %zu steps)\n", hi0, hi1, maxGrew, lo0, lo1, minFell);
  EXPECT_EQ(grew, 0u);
  EXPECT_LT(hi1, hi0);
  EXPECT_GT(lo1, lo0);
}

TEST(IgssCli, WritesTheStoreAndExportsSaliencyAndKeypoints) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const std::string dir = test::tempDir("igss");
  const auto r = test::runMscale("igss " + path + " -o " + dir + "/n.h5 --steps 40 --save-every 4 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::StoreReader s(dir + "/n.h5");
  EXPECT_EQ(s.dims("/mesh/vertices"), (std::vector<uint64_t>{7118, 3}));
  EXPECT_EQ(s.dims("/mesh/faces"), (std::vector<uint64_t>{14037, 3}));
  EXPECT_EQ(s.dims("/igss/t"), (std::vector<uint64_t>{11}));
  EXPECT_EQ(s.dims("/igss/curvature"), (std::vector<uint64_t>{11, 7118}));
  const auto t = s.readDouble("/igss/t");
  EXPECT_NEAR(t.back(), 0.4, 1e-12);
  const size_t K = s.dims("/igss/keypoints/vertex")[0];
  ASSERT_GT(K, 0u);
  for (const char* c : {"scale_index", "t", "response", "radius"}) EXPECT_EQ(s.dims(std::string("/igss/keypoints/") + c)[0], K);
  // Gauss-Bonnet in the stored curvature (a disk with holes: chi = 0 for this face mesh).
  const auto K0 = s.readDouble("/igss/curvature", 10, 1);
  double sum = 0;
  for (double k : K0) sum += k;
  EXPECT_NEAR(sum, 0.0, 1e-8);
  ASSERT_EQ(test::runMscale("export " + dir + "/n.h5 -o " + dir + "/s.ply --field saliency").exitCode, 0);
  const PointSet sp = io::readScan(dir + "/s.ply");
  EXPECT_EQ(sp.size(), 7118u);
  EXPECT_EQ(sp.faces.size(), 14037u);
  ASSERT_NE(sp.attribute("saliency"), nullptr);
  ASSERT_EQ(test::runMscale("export " + dir + "/n.h5 -o " + dir + "/k.ply --field keypoints").exitCode, 0);
  const PointSet kp = io::readScan(dir + "/k.ply");
  EXPECT_EQ(kp.size(), K);
  ASSERT_NE(kp.attribute("radius"), nullptr);
  for (const char* index : {"vertex", "scale_index"}) {  // indices are integers
    ASSERT_NE(kp.attribute(index), nullptr) << index;
    EXPECT_EQ(kp.attribute(index)->type, ScalarType::Int32) << index;
  }
  EXPECT_EQ(kp.attribute("vertex")->values, s.readDouble("/igss/keypoints/vertex"));
  ASSERT_EQ(test::runMscale("export " + dir + "/n.h5 -o " + dir + "/c.ply --field curvature --scale 3").exitCode, 0);
  char name[64];  // named by the saved step's flow time
  std::snprintf(name, sizeof name, "curvature_t%.4g", s.readDouble("/igss/t")[3]);
  const PointSet cp = io::readScan(dir + "/c.ply");
  ASSERT_NE(cp.attribute(name), nullptr) << name;
  EXPECT_EQ(cp.attribute(name)->values.size(), 7118u);
}

TEST(IgssCli, MinResponseDropsWeakKeypoints) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const std::string dir = test::tempDir("igss-minresponse");
  ASSERT_EQ(test::runMscale("igss " + path + " -o " + dir + "/a.h5 --steps 40 --save-every 4 --quiet").exitCode, 0);
  // --min-t 1e-7 is below every saved t: it drops nothing, and its echo keeps its digits.
  ASSERT_EQ(test::runMscale("igss " + path + " -o " + dir + "/b.h5 --steps 40 --save-every 4 --min-response 0.01 --min-t 1e-7 --quiet").exitCode, 0);
  io::StoreReader a(dir + "/a.h5"), b(dir + "/b.h5");
  const std::string config = b.stringAttribute("/", "config");
  EXPECT_NE(config.find("\nmin_t = 9.9999999999999995e-08\n"), std::string::npos) << config;
  const auto ra = a.readDouble("/igss/keypoints/response"), rb = b.readDouble("/igss/keypoints/response");
  size_t strong = 0;
  for (double x : ra) strong += std::fabs(x) > 0.01;
  EXPECT_EQ(rb.size(), strong);  // exactly the keypoints of the first run that pass
  EXPECT_LT(rb.size(), ra.size());
  for (double x : rb) EXPECT_GT(std::fabs(x), 0.01);
  EXPECT_EQ(test::runMscale("igss " + path + " -o " + dir + "/c.h5 --min-response -1").exitCode, 2);
}

TEST(IgssCli, BadMeshesGetClearErrors) {
  const std::string dir = test::tempDir("igss-bad");
  // A point cloud (no faces).
  test::writeText(dir + "/pts.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  test::expectRefused("igss " + dir + "/pts.xyz -o " + dir + "/o.h5", "no faces");
  // An edge shared by three faces.
  test::writeText(dir + "/nm.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  test::expectRefused("igss " + dir + "/nm.off -o " + dir + "/o.h5", "nm.off");
  // Collinear vertices: a face of zero area.
  test::writeText(dir + "/flat.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n3 0 1 3\n3 1 2 3\n3 0 2 1\n");
  test::expectRefused("igss " + dir + "/flat.off -o " + dir + "/o.h5",
                      "flat.off: face 2 violates the triangle inequality (degenerate face: collinear vertices)");
  EXPECT_FALSE(test::fileExists(dir + "/o.h5"));
  // Impossible options are refused up front.
  test::expectRefused("igss " + dir + "/flat.off -o " + dir + "/o.h5 --steps 10 --save-every 6", "save-every");
}

TEST(ScaleSpace, StepControlComesCloserToTheConvergedFlowThanTheFixedSteps) {
  // The converged flow: 2 K(dt / 16) - K(dt / 8), the Richardson extrapolation that cancels
  // the first-order error of the two fine flows. Measured 2026-12-22 to t = 0.5, as
  // |K - K_ref|_2 / |K_ref - K_0|_2 at the worst saved time: steps of dt / 16 0.0066, the
  // round-2 flow (steps of 0.01, halved before a face degenerates) 0.077, the default step
  // control (tolerance 3e-5) 0.025.
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  const auto l = mesh::edgeLengths(m, p.positions);
  auto flow = [&](int refine, double tolerance, ricci::Degeneration d) {
    igss::ScaleSpaceOptions o;
    o.dt = 0.01 / refine, o.steps = size_t(50 * refine), o.saveEvery = size_t(5 * refine);
    o.stepTolerance = tolerance, o.degeneration = d;
    return igss::buildScaleSpace(m, l, o, Interrupter());
  };
  igss::ScaleSpace converged = flow(16, 0, ricci::Degeneration::Extend);
  const igss::ScaleSpace twice = flow(8, 0, ricci::Degeneration::Extend);
  for (size_t k = 0; k < converged.curvature.size(); ++k)
    for (size_t v = 0; v < m.vertexCount(); ++v) converged.curvature[k][v] = 2 * converged.curvature[k][v] - twice.curvature[k][v];
  auto gap = [&](const igss::ScaleSpace& s) {
    EXPECT_EQ(s.t, converged.t);  // saved on the same schedule
    double worst = 0;
    for (size_t k = 1; k < s.curvature.size(); ++k) {
      double d = 0, n = 0;
      for (size_t v = 0; v < m.vertexCount(); ++v) {
        d += std::pow(s.curvature[k][v] - converged.curvature[k][v], 2);
        n += std::pow(converged.curvature[k][v] - converged.curvature[0][v], 2);
      }
      worst = std::max(worst, std::sqrt(d / n));
    }
    return worst;
  };
  const double fixedSteps = gap(flow(1, 0, ricci::Degeneration::HalveFirst));
  const igss::ScaleSpace controlled = flow(1, igss::ScaleSpaceOptions().stepTolerance, ricci::Degeneration::Extend);
  const double control = gap(controlled);
  std::printf("neutral.ply to t = 0.5 against the converged flow: fixed steps %.3g, step control %.3g (%zu steps)\n",
              fixedSteps, control, controlled.stepsTaken);
  EXPECT_NEAR(fixedSteps, 0.077, 0.01);
  EXPECT_LT(control, 0.4 * fixedSteps);
}
