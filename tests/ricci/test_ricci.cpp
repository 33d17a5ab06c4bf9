// Circle-packing metric and discrete Ricci flow (seed 000 §2.2): the metric reproduces the
// input lengths, Gauss-Bonnet holds at every step, a flat disk stays flat, and a closed genus-0
// mesh flows to its uniform-curvature target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "mscale/mesh/surface_mesh.h"
#include "mscale/ricci/circle_packing.h"
#include "mscale/ricci/ricci_flow.h"
#include "support/test_support.h"

using namespace mscale;
using namespace mscale::ricci;
using mesh::SurfaceMesh;

namespace {
/// An icosahedron subdivided `levels` times, projected to the unit sphere, radii perturbed.
void bumpySphere(int levels, double bump, std::vector<double>& xyz, std::vector<Triangle>& faces) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  xyz = {-1, p, 0, 1, p, 0, -1, -p, 0, 1, -p, 0, 0, -1, p, 0, 1, p, 0, -1, -p, 0, 1, -p, p, 0, -1, p, 0, 1, -p, 0, -1, -p, 0, 1};
  faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
           {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
           {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < levels; ++s) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto middle = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const uint32_t id = uint32_t(xyz.size() / 3);
      for (int k = 0; k < 3; ++k) xyz.push_back(0.5 * (xyz[3 * a + uint32_t(k)] + xyz[3 * b + uint32_t(k)]));
      mid[key] = id;
      return id;
    };
    std::vector<Triangle> next;
    for (const auto& t : faces) {
      const uint32_t ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces.swap(next);
  }
  for (size_t v = 0; v < xyz.size() / 3; ++v) {
    double* q = &xyz[3 * v];
    const double r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    const double s = (1 + bump * std::sin(3 * q[0] + 2 * q[1]) * std::cos(2 * q[2])) / r;
    for (int k = 0; k < 3; ++k) q[k] *= s;
  }
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}
}  // namespace

TEST(CirclePacking, BoundedRadiiReproduceTheInputLengthsWithNonNegativeInversiveDistances) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  const auto l = mesh::edgeLengths(m, p.positions);
  for (RadiusInit init : {RadiusInit::BoundedLeastSquares, RadiusInit::Tangent}) {
    const auto metric = initialMetric(m, l, init);
    std::vector<double> u(m.vertexCount());
    for (size_t v = 0; v < u.size(); ++v) u[v] = std::log(metric.gamma[v]);
    const auto back = metric.lengths(m, u);
    double worst = 0;
    for (size_t e = 0; e < l.size(); ++e) worst = std::max(worst, std::fabs(back[e] - l[e]) / l[e]);
    EXPECT_LT(worst, 1e-12);
    for (double g : metric.gamma) EXPECT_GT(g, 0);
    const double lowest = init == RadiusInit::Tangent ? 1.0 : 0.0;  // tangent radii: disjoint circles
    for (double I : metric.inversive) EXPECT_GE(I, lowest - 1e-9);
  }
}

TEST(CirclePacking, BoundedLeastSquaresIsTheUnboundedSolutionWhenNoBoundIsActive) {
  // A regular triangulated strip: every edge has length 1, so gamma = 1/2 solves
  // gamma_i + gamma_j = l_ij exactly and lies inside the bounds [1/(20 sqrt 2), 1/sqrt 2].
  std::vector<double> xyz;
  std::vector<Triangle> f;
  for (int y = 0; y <= 4; ++y)
    for (int x = 0; x <= 6; ++x) xyz.insert(xyz.end(), {x + 0.5 * (y % 2), y * std::sqrt(3.0) / 2, 0.0});
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) {
      const uint32_t a = uint32_t(y * 7 + x), b = a + 1, c = a + 7, d = c + 1;
      if (y % 2 == 0) f.push_back({a, b, c}), f.push_back({b, d, c});
      else f.push_back({a, d, c}), f.push_back({a, b, d});
    }
  const SurfaceMesh m(xyz.size() / 3, f, "strip");
  const auto metric = initialMetric(m, mesh::edgeLengths(m, xyz));
  for (double g : metric.gamma) EXPECT_NEAR(g, 0.5, 1e-9);
  for (double I : metric.inversive) EXPECT_NEAR(I, 1.0, 1e-8);
  EXPECT_EQ(metric.radiiAtBound, 0u);
}

TEST(RicciFlow, GaussBonnetHoldsAndBoundaryRadiiStayFixedOnTheFaceMesh) {
  // The face scan has a boundary sliver (margin 0.6% of its perimeter) that the flow collapses
  // at t = 0.0616 whatever the step (measured 2026-12-12). Degeneration::HalveFirst halves, then
  // takes the step on the degenerate-angle extension; Extend takes it there at once, with no
  // halving. Gauss-Bonnet must hold throughout.
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  const auto metric = initialMetric(m, mesh::edgeLengths(m, p.positions));
  // The last case runs the local error control through the collapse.
  for (auto [scheme, degeneration, tolerance] : {std::tuple{TimeScheme::LinearlyImplicit, Degeneration::HalveFirst, 0.0},
                                                 std::tuple{TimeScheme::LinearlyImplicit, Degeneration::Extend, 0.0},
                                                 std::tuple{TimeScheme::Explicit, Degeneration::HalveFirst, 0.0},
                                                 std::tuple{TimeScheme::LinearlyImplicit, Degeneration::Extend, 3e-5}}) {
    RicciFlow flow(m, metric, scheme);
    flow.setDegeneration(degeneration);
    flow.setLocalErrorTolerance(tolerance);
    size_t degenerate = 0;
    while (flow.time() < 0.3) {
      const StepReport r = flow.step(0.05);
      ASSERT_GT(r.dt, 0.0) << flow.time();
      degenerate = std::max(degenerate, r.degenerateFaces);
      ASSERT_NEAR(sum(flow.curvature()), 2 * M_PI * double(m.eulerCharacteristic()), 1e-8) << flow.time();
    }
    for (size_t v = 0; v < m.vertexCount(); ++v)  // boundary radii stay fixed (adiabatic boundary)
      if (m.isBoundaryVertex(v)) { ASSERT_EQ(flow.u()[v], std::log(metric.gamma[v])) << v; }
    if (degeneration == Degeneration::HalveFirst) {
      EXPECT_GT(flow.halvings(), 0u);
    } else if (tolerance == 0) {
      EXPECT_EQ(flow.halvings(), 0u);
    }
    EXPECT_GE(degenerate, 1u);
    // The flow diffuses curvature: its largest magnitude on the interior falls.
    double k0 = 0, k1 = 0;
    RicciFlow start(m, metric, scheme);
    for (size_t v = 0; v < m.vertexCount(); ++v)
      if (flow.freeVertices()[v]) k0 = std::max(k0, std::fabs(start.curvature()[v])), k1 = std::max(k1, std::fabs(flow.curvature()[v]));
    EXPECT_LT(k1, 0.7 * k0);
  }
}

TEST(RicciFlow, FlatDiskStaysFlat) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  const int n = 12;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) xyz.insert(xyz.end(), {x + 0.3 * std::sin(x * y), y + 0.2 * std::cos(x + y), 0.0});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint32_t a = uint32_t(y * (n + 1) + x);
      f.push_back({a, a + 1, a + uint32_t(n) + 2});
      f.push_back({a, a + uint32_t(n) + 2, a + uint32_t(n) + 1});
    }
  const SurfaceMesh m(xyz.size() / 3, f, "disk");
  const auto l0 = mesh::edgeLengths(m, xyz);
  RicciFlow flow(m, initialMetric(m, l0));
  for (int s = 0; s < 20; ++s) flow.step(0.1);
  double worst = 0;
  for (size_t e = 0; e < l0.size(); ++e) worst = std::max(worst, std::fabs(flow.lengths()[e] - l0[e]) / l0[e]);
  EXPECT_LT(worst, 1e-10);
  for (size_t v = 0; v < m.vertexCount(); ++v)
    if (!m.isBoundaryVertex(v)) { EXPECT_NEAR(flow.curvature()[v], 0.0, 1e-10); }
}

TEST(RicciFlow, ClosedGenusZeroMeshReachesItsTarget) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  bumpySphere(2, 0.25, xyz, f);  // 162 vertices
  const SurfaceMesh m(xyz.size() / 3, f, "sphere");
  ASSERT_EQ(m.eulerCharacteristic(), 2);
  RicciFlow flow(m, initialMetric(m, mesh::edgeLengths(m, xyz)));
  EXPECT_NEAR(sum(flow.target()), 4 * M_PI, 1e-9);
  auto gap = [&] {
    double g = 0;
    for (size_t v = 0; v < m.vertexCount(); ++v) g = std::max(g, std::fabs(flow.curvature()[v] - flow.target()[v]));
    return g;
  };
  const double start = gap();
  ASSERT_GT(start, 1e-2);  // the bumps make the initial curvature far from uniform
  for (int s = 0; s < 3000 && gap() > 1e-8; ++s) {
    ASSERT_GT(flow.step(0.1).dt, 0.0);
    ASSERT_NEAR(sum(flow.curvature()), 4 * M_PI, 1e-9);
  }
  EXPECT_LT(gap(), 1e-6 * std::max(1.0, start)) << "from " << start;
}

TEST(RicciFlow, NewtonReachesTheTargetOfAClosedMeshInFewSteps) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  bumpySphere(3, 0.25, xyz, f);  // 642 vertices
  const SurfaceMesh m(xyz.size() / 3, f, "sphere");
  RicciFlow flow(m, initialMetric(m, mesh::edgeLengths(m, xyz)));
  ASSERT_GT(flow.targetGap(), 1e-2);
  const size_t steps = flow.solveToTarget(1e-9);
  EXPECT_LT(flow.targetGap(), 1e-9) << steps;
  EXPECT_LE(steps, 20u);  // quadratic convergence from a convex energy's nearby start
  EXPECT_NEAR(sum(flow.curvature()), 4 * M_PI, 1e-9);
}

namespace {
/// The flow from `metric` to time `end` in steps asked as `mscale igss` asks them (each aims at
/// the next multiple of dt; a step the control shortens is made up by the next ones), with the
/// local error estimate of every step taken.
struct Flowed {
  std::vector<double> u;
  size_t steps = 0, halvings = 0, degenerate = 0;
  std::vector<double> localErrors;
};
Flowed flowTo(const SurfaceMesh& m, const CirclePackingMetric& metric, double dt, double end, Degeneration d, double tol) {
  RicciFlow flow(m, metric);
  flow.setDegeneration(d);
  flow.setLocalErrorTolerance(tol);
  Flowed out;
  const size_t n = size_t(std::llround(end / dt));
  for (size_t k = 1; k <= n; ++k)
    while (flow.time() < double(k) * dt * (1 - 1e-12)) {
      const StepReport r = flow.step(double(k) * dt - flow.time());
      EXPECT_GT(r.dt, 0.0);
      if (r.dt == 0) return out;
      ++out.steps, out.halvings += r.halvings, out.localErrors.push_back(r.localError);
      out.degenerate = std::max(out.degenerate, r.degenerateFaces);
    }
  out.u = flow.u();
  return out;
}
double largestGap(const std::vector<double>& a, const std::vector<double>& b) {
  double g = 0;
  for (size_t i = 0; i < a.size(); ++i) g = std::max(g, std::fabs(a[i] - b[i]));
  return g;
}
/// bumpySphere(3) with every vertex moved radially by uniform noise of +-`level`.
SurfaceMesh noisySphere(double level, std::vector<double>& lengths) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  bumpySphere(3, 0.25, xyz, f);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-level, level);
  for (size_t v = 0; v < xyz.size() / 3; ++v) {
    const double s = 1 + U(rng);
    for (int k = 0; k < 3; ++k) xyz[3 * v + size_t(k)] *= s;
  }
  SurfaceMesh m(xyz.size() / 3, f, "noisy sphere");
  lengths = mesh::edgeLengths(m, xyz);
  return m;
}
}  // namespace

TEST(RicciFlow, FixedStepsApproachTheFineFlowAtFirstOrder) {
  // The reference for the step control below: linearly implicit Euler is a first-order
  // method, so halving dt halves the distance to the converged flow (here a flow of 3,200
  // steps). The noisy sphere is closed: its target is the uniform-curvature metric.
  std::vector<double> l;
  const SurfaceMesh m = noisySphere(0.2, l);
  const auto metric = initialMetric(m, l);
  const Flowed fine = flowTo(m, metric, 0.01 / 64, 0.5, Degeneration::Extend, 0);
  double previous = 0;
  for (double dt : {0.05, 0.025, 0.0125}) {
    const double gap = largestGap(flowTo(m, metric, dt, 0.5, Degeneration::Extend, 0).u, fine.u);
    if (previous > 0) {
      EXPECT_GT(previous / gap, 1.6) << dt;
      EXPECT_LT(previous / gap, 2.4) << dt;
    }
    previous = gap;
  }
}

TEST(RicciFlow, LocalErrorControlKeepsEveryStepWithinItsToleranceAndComesCloserToTheFineFlow) {
  std::vector<double> l;
  const SurfaceMesh m = noisySphere(0.2, l);
  const auto metric = initialMetric(m, l);
  const Flowed fine = flowTo(m, metric, 0.01 / 64, 0.5, Degeneration::Extend, 0);
  const Flowed fixed = flowTo(m, metric, 0.01, 0.5, Degeneration::Extend, 0);
  const double tol = 1e-4;
  const Flowed controlled = flowTo(m, metric, 0.01, 0.5, Degeneration::Extend, tol);
  for (double e : controlled.localErrors) ASSERT_LE(e, tol);
  EXPECT_GT(controlled.steps, fixed.steps);  // the early, fast part of the flow took shorter steps
  const double gapFixed = largestGap(fixed.u, fine.u), gapControlled = largestGap(controlled.u, fine.u);
  std::printf("noisy sphere to t = 0.5: %zu steps of 0.01 are %.3e from the fine flow; %zu controlled steps (tol %g) %.3e\n",
              fixed.steps, gapFixed, controlled.steps, tol, gapControlled);
  EXPECT_LT(gapControlled, 0.6 * gapFixed);
  EXPECT_EQ(fixed.steps, 50u);  // without the control the steps are those asked for
}
