// The power-centre Jacobian dK/du against finite differences, its symmetry, zero row sums and
// semi-definiteness; the implicit and explicit schemes against each other; the partitioned
// solver against the sequential one.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include <tbb/global_control.h>

#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "mscale/ricci/circle_packing.h"
#include "mscale/ricci/curvature_jacobian.h"
#include "mscale/ricci/partitioned_flow.h"
#include "mscale/ricci/ricci_flow.h"
#include "support/test_support.h"

using namespace mscale;
using namespace mscale::ricci;
using mesh::SurfaceMesh;

namespace {
/// Angles of a face from radii exp(u) and inversive distances I (I[c]: the edge opposite c).
std::array<double, 3> angles(const std::array<double, 3>& u, const std::array<double, 3>& I) {
  std::array<double, 3> g, a, th;
  for (int c = 0; c < 3; ++c) g[size_t(c)] = std::exp(u[size_t(c)]);
  for (int c = 0; c < 3; ++c) {
    const double gi = g[size_t((c + 1) % 3)], gj = g[size_t((c + 2) % 3)];
    a[size_t(c)] = std::sqrt(gi * gi + gj * gj + 2 * gi * gj * I[size_t(c)]);
  }
  for (int c = 0; c < 3; ++c) {
    const double x = a[size_t(c)], y = a[size_t((c + 1) % 3)], z = a[size_t((c + 2) % 3)];
    th[size_t(c)] = std::acos((y * y + z * z - x * x) / (2 * y * z));
  }
  return th;
}

bool valid(const std::array<double, 3>& u, const std::array<double, 3>& I) {
  for (double t : angles(u, I))
    if (!std::isfinite(t)) return false;
  return true;
}
}  // namespace

TEST(CurvatureJacobian, PowerCentreWeightsMatchFiniteDifferencesOfTheAngles) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1, 1), Irange(0, 2);
  int tested = 0;
  for (int trial = 0; trial < 2000 && tested < 300; ++trial) {
    const std::array<double, 3> u = {U(rng), U(rng), U(rng)}, I = {Irange(rng), Irange(rng), Irange(rng)};
    if (!valid(u, I)) continue;
    std::array<double, 3> g, a;
    for (int c = 0; c < 3; ++c) g[size_t(c)] = std::exp(u[size_t(c)]);
    for (int c = 0; c < 3; ++c) {
      const double gi = g[size_t((c + 1) % 3)], gj = g[size_t((c + 2) % 3)];
      a[size_t(c)] = std::sqrt(gi * gi + gj * gj + 2 * gi * gj * I[size_t(c)]);
    }
    const auto w = powerCentreWeights(a, g);  // w[c] = h/l of the edge opposite c
    const double h = 1e-6;
    bool ok = true;
    for (int j = 0; j < 3 && ok; ++j) {
      auto up = u, dn = u;
      up[size_t(j)] += h, dn[size_t(j)] -= h;
      if (!valid(up, I) || !valid(dn, I)) ok = false;
    }
    if (!ok) continue;
    ++tested;
    for (int j = 0; j < 3; ++j) {
      auto up = u, dn = u;
      up[size_t(j)] += h, dn[size_t(j)] -= h;
      const auto tp = angles(up, I), tm = angles(dn, I);
      double rowSum = 0;
      for (int i = 0; i < 3; ++i) {
        const double fd = (tp[size_t(i)] - tm[size_t(i)]) / (2 * h);
        // d theta_i / d u_j = h_ij / l_ij (the edge ij is opposite the third corner k);
        // d theta_j / d u_j = -(sum of the two edges at j).
        const int k = 3 - i - j;
        const double expected = i == j ? -(w[size_t((j + 1) % 3)] + w[size_t((j + 2) % 3)]) : w[size_t(k)];
        EXPECT_NEAR(fd, expected, 1e-6 * std::max(1.0, std::fabs(expected))) << "trial " << trial << " i " << i << " j " << j;
        rowSum += fd;
      }
      EXPECT_NEAR(rowSum, 0.0, 1e-7);  // angles sum to pi whatever u
    }
    // -d theta / d u is positive semi-definite for I >= 0 (on sums-to-zero vectors; it is
    // symmetric with zero row sums, so on all vectors).
    std::array<std::array<double, 3>, 3> M;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int k = 3 - i - j;
        M[size_t(i)][size_t(j)] = i == j ? (w[size_t((i + 1) % 3)] + w[size_t((i + 2) % 3)]) : -w[size_t(k)];
      }
    for (int r = 0; r < 10; ++r) {
      const double x[3] = {U(rng), U(rng), U(rng)};
      double q = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) q += x[i] * M[size_t(i)][size_t(j)] * x[j];
      EXPECT_GE(q, -1e-12);
    }
  }
  EXPECT_GE(tested, 300);
}

TEST(CurvatureJacobian, MeshJacobianMatchesFiniteDifferencesOfTheCurvature) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  const auto metric = initialMetric(m, mesh::edgeLengths(m, p.positions));
  RicciFlow flow(m, metric);
  const EdgeMatrix L = flow.jacobian();
  auto curvatureAt = [&](const std::vector<double>& u) {
    const mesh::IntrinsicGeometry g(m, metric.lengths(m, u));
    std::vector<double> K(m.vertexCount());
    for (size_t v = 0; v < K.size(); ++v) K[v] = g.angleDeficit(v);
    return K;
  };
  const double h = 1e-6;
  size_t checked = 0;
  for (size_t j = 100; j < m.vertexCount() && checked < 20; j += 331) {
    if (!flow.freeVertices()[j]) continue;
    ++checked;
    auto up = flow.u(), dn = flow.u();
    up[j] += h, dn[j] -= h;
    const auto Kp = curvatureAt(up), Km = curvatureAt(dn);
    EXPECT_NEAR((Kp[j] - Km[j]) / (2 * h), L.diagonal[j], 1e-5 * std::max(1.0, std::fabs(L.diagonal[j])));
    for (size_t e = 0; e < m.edgeCount(); ++e) {
      const auto& ij = m.edge(e);
      if (ij[0] != j && ij[1] != j) continue;
      const size_t i = ij[0] == j ? ij[1] : ij[0];
      EXPECT_NEAR((Kp[i] - Km[i]) / (2 * h), L.offDiagonal[e], 1e-5 * std::max(1.0, std::fabs(L.offDiagonal[e])));
    }
  }
  EXPECT_EQ(checked, 20u);
}

TEST(RicciFlow, ImplicitAndExplicitSchemesAgreeToFirstOrderInTheStep) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path);
  const auto metric = initialMetric(m, mesh::edgeLengths(m, p.positions));
  // Both schemes to t = 0.02 with steps dt and dt / 2: their gap must halve with the step
  // (both are first-order accurate, with opposite leading errors).
  auto run = [&](TimeScheme s, double dt) {
    RicciFlow f(m, metric, s);
    while (f.time() < 0.02 - 1e-15) f.step(std::min(dt, 0.02 - f.time()));
    return f.u();
  };
  auto gap = [&](double dt) {
    const auto a = run(TimeScheme::LinearlyImplicit, dt), b = run(TimeScheme::Explicit, dt);
    double g = 0;
    for (size_t v = 0; v < a.size(); ++v) g = std::max(g, std::fabs(a[v] - b[v]));
    return g;
  };
  const double g1 = gap(0.002), g2 = gap(0.001);
  EXPECT_GT(g1, 0.0);
  EXPECT_LT(g2, 0.65 * g1) << g1 << " " << g2;
  EXPECT_LT(g1, 1e-3);
}

TEST(PartitionedFlow, EqualsTheSequentialFlowAndDoesNotDependOnThreads) {
  MSCALE_REQUIRE_DATA(path, "meshes/bun_zipper.ply");
  const PointSet p = io::readScan(path);
  const SurfaceMesh m(p.size(), p.faces, path, SurfaceMesh::Isolated::Ignore);
  const auto metric = initialMetric(m, mesh::edgeLengths(m, p.positions));
  auto run = [&](size_t parts, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    RicciFlow f(m, metric);
    std::unique_ptr<PartitionedSolver> solver;
    if (parts > 1) {
      solver = std::make_unique<PartitionedSolver>(m, parts);
      f.setSolver(solver.get());
      EXPECT_EQ(solver->partCount(), parts);
    }
    for (int s = 0; s < 10; ++s) EXPECT_GT(f.step(0.02).dt, 0.0);
    return f.u();
  };
  const auto sequential = run(1, 1), four = run(4, 2), fourOneThread = run(4, 1), sequentialTwoThreads = run(1, 2);
  EXPECT_EQ(sequential, sequentialTwoThreads);  // bitwise: CG sums its dot products by fixed blocks
  double worst = 0;
  for (size_t v = 0; v < sequential.size(); ++v) worst = std::max(worst, std::fabs(sequential[v] - four[v]));
  // Both solve each step's system to a relative residual of 1e-12; measured 2026-12-12: 2e-13.
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(four, fourOneThread);  // bitwise
}
