// GLS fits: analytic answers on spheres and planes, analytic t-derivatives against central
// finite differences, and the one-pass scale sweep against independent per-scale fits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <random>

#include "mscale/fit/gls.h"
#include "mscale/spatial/kd_tree.h"
#include "mscale/synth/shapes.h"

using namespace mscale;
using fit::GlsSample;

namespace {

struct Cloud {
  std::vector<double> xyz;
  std::vector<float> n;
  size_t size() const { return xyz.size() / 3; }
};

Cloud fromShape(const synth::ShapeParams& p) {
  Cloud c;
  for (uint64_t i = 0; i < p.points; ++i) {
    const auto s = synth::sampleAt(p, i);
    c.xyz.insert(c.xyz.end(), s.p, s.p + 3);
    c.n.insert(c.n.end(), s.n, s.n + 3);
  }
  return c;
}

/// A noisy, bumpy height-field patch around the origin with exact normals of the noiseless
/// field, then noise on positions.
Cloud bumpyPatch(size_t n, double noise) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g(0, noise);
  Cloud c;
  for (size_t i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng);
    const double z = 0.1 * std::sin(3 * x) * std::cos(2 * y) + 0.05 * x * x;
    const double zx = 0.3 * std::cos(3 * x) * std::cos(2 * y) + 0.1 * x, zy = -0.2 * std::sin(3 * x) * std::sin(2 * y);
    const double len = std::sqrt(1 + zx * zx + zy * zy);
    c.xyz.insert(c.xyz.end(), {x, y, z + g(rng)});
    c.n.insert(c.n.end(), {float(-zx / len), float(-zy / len), float(1 / len)});
  }
  return c;
}

std::vector<spatial::Neighbor> within(const Cloud& c, const double* q, double r) {
  spatial::KdTree tree(c.xyz.data(), nullptr, c.size());
  std::vector<spatial::Neighbor> nb;
  tree.radius(q, r, nb);
  return nb;
}

}  // namespace

TEST(Gls, SphereGivesOneOverRZeroOffsetAndTheNormal) {
  synth::ShapeParams p;
  p.shape = "sphere";
  p.points = 40000;
  p.radius = 2.0;
  const Cloud c = fromShape(p);
  const auto scales = fit::logScales(0.05, 1.0, 12);
  const fit::ScaleSweep sweep(scales);
  std::vector<GlsSample> out;
  for (size_t qi = 0; qi < c.size(); qi += 4001) {
    const double* q = &c.xyz[3 * qi];
    sweep.compute(c.xyz.data(), c.n.data(), q, within(c, q, scales[0]), out);
    for (size_t l = 0; l < scales.size(); ++l) {
      ASSERT_EQ(out[l].status, fit::FitStatus::Stable) << l;
      EXPECT_NEAR(out[l].kappa, 0.5, 5e-6) << "scale " << scales[l];
      EXPECT_NEAR(out[l].tau, 0.0, 1e-6 * scales[l]);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[l].eta[size_t(k)], q[k] / 2, 1e-6);
      EXPECT_LT(out[l].nu, 1e-8) << "scale " << scales[l];
    }
  }
}

TEST(Gls, PlaneHasZeroCurvature) {
  Cloud c;
  for (int y = -40; y <= 40; ++y)
    for (int x = -40; x <= 40; ++x) {
      c.xyz.insert(c.xyz.end(), {x * 0.025 + 0.003 * std::sin(7.0 * y), y * 0.025, 5.0});
      c.n.insert(c.n.end(), {0, 0, 1});
    }
  const double q[3] = {0.01, -0.02, 5.0};
  for (double t : {0.1, 0.3, 0.9}) {
    const GlsSample g = fit::glsFit(c.xyz.data(), c.n.data(), q, within(c, q, t), t);
    EXPECT_EQ(g.status, fit::FitStatus::Stable);
    EXPECT_EQ(g.kappa, 0.0);
    EXPECT_NEAR(g.tau, 0.0, 1e-15);
    EXPECT_NEAR(g.eta[2], 1.0, 1e-15);
    EXPECT_NEAR(g.nu, 0.0, 1e-20);
  }
}

TEST(Gls, AnalyticDerivativesMatchCentralDifferences) {
  const Cloud c = bumpyPatch(20000, 0.002);
  const double q[3] = {0.05, -0.1, 0.01};
  const auto nb = within(c, q, 1.0);
  for (double t : {0.2, 0.35, 0.6}) {
    const double h = 1e-5 * t;
    const GlsSample g = fit::glsFit(c.xyz.data(), c.n.data(), q, nb, t);
    const GlsSample a = fit::glsFit(c.xyz.data(), c.n.data(), q, nb, t + h);
    const GlsSample b = fit::glsFit(c.xyz.data(), c.n.data(), q, nb, t - h);
    ASSERT_EQ(g.status, fit::FitStatus::Stable);
    // 5 significant digits, against the scale of each quantity's derivative.
    const double fdTau = (a.tau - b.tau) / (2 * h), fdKappa = (a.kappa - b.kappa) / (2 * h);
    EXPECT_NEAR(g.dtau, fdTau, 1e-5 * std::max(std::fabs(fdTau), 1e-3)) << t;
    EXPECT_NEAR(g.dkappa, fdKappa, 1e-5 * std::max(std::fabs(fdKappa), 1e-3)) << t;
    double etaScale = 0;
    for (int k = 0; k < 3; ++k) etaScale = std::max(etaScale, std::fabs((a.eta[size_t(k)] - b.eta[size_t(k)]) / (2 * h)));
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(g.deta[size_t(k)], (a.eta[size_t(k)] - b.eta[size_t(k)]) / (2 * h), 1e-5 * std::max(etaScale, 1e-3)) << t;
  }
}

TEST(Gls, SweepEqualsIndependentFitsAndIgnoresNeighbourOrder) {
  const Cloud c = bumpyPatch(30000, 0.003);
  const auto scales = fit::logScales(0.04, 0.8, 30);
  const fit::ScaleSweep sweep(scales);
  std::vector<GlsSample> out, shuffledOut;
  std::mt19937 rng(3);
  for (const double* q : {&c.xyz[0], &c.xyz[3 * 777], &c.xyz[3 * 12345]}) {
    auto nb = within(c, q, scales[0]);
    sweep.compute(c.xyz.data(), c.n.data(), q, nb, out);
    std::shuffle(nb.begin(), nb.end(), rng);
    sweep.compute(c.xyz.data(), c.n.data(), q, nb, shuffledOut);
    for (size_t l = 0; l < scales.size(); ++l) {
      const GlsSample ref = fit::glsFit(c.xyz.data(), c.n.data(), q, nb, scales[l]);
      const GlsSample& s = out[l];
      ASSERT_EQ(s.status, ref.status) << l;
      ASSERT_EQ(s.neighbours, ref.neighbours) << l;
      auto rel = [](double a, double b, double scale) { return std::fabs(a - b) / std::max(std::fabs(b), scale); };
      EXPECT_LT(rel(s.kappa, ref.kappa, 1e-3), 1e-10) << l;
      EXPECT_LT(rel(s.tau, ref.tau, 1e-6), 1e-10) << l;
      EXPECT_LT(rel(s.dtau, ref.dtau, 1e-6), 1e-10) << l;
      EXPECT_LT(rel(s.dkappa, ref.dkappa, 1e-3), 1e-10) << l;
      EXPECT_LT(rel(s.nu, ref.nu, 1e-9), 1e-10) << l;
      for (int k = 0; k < 3; ++k) EXPECT_LT(rel(s.eta[size_t(k)], ref.eta[size_t(k)], 1e-3), 1e-10) << l;
      // Neighbour order never changes a bit.
      EXPECT_EQ(std::memcmp(&s, &shuffledOut[l], offsetof(GlsSample, neighbours)), 0) << l;
    }
  }
}

TEST(Gls, ProjectionOntoTheFittedSphere) {
  fit::AlgebraicSphere s;  // sphere of radius 2 centred at (1, 0, 0), Pratt-normalised
  s.uq = 1.0 / 4;
  s.ul = {-2 * s.uq * 1.0, 0, 0};
  s.uc = s.uq * (1.0 - 4.0);
  EXPECT_NEAR(s.prattNorm2(), 1.0, 1e-15);
  fit::Vec3 x{4.0, 1.0, -0.5};
  ASSERT_TRUE(s.project(x));
  EXPECT_NEAR(std::hypot(x[0] - 1, x[1], x[2]), 2.0, 1e-14);
  fit::AlgebraicSphere plane;  // z = 0.5
  plane.ul = {0, 0, 1};
  plane.uc = -0.5;
  fit::Vec3 y{3, 4, 7};
  ASSERT_TRUE(plane.project(y));
  EXPECT_EQ(y[2], 0.5);
  EXPECT_EQ(y[0], 3.0);
}

TEST(Gls, RingSortPutsThePointsWithinEachRadiusFirst) {
  const Cloud c = bumpyPatch(30000, 0.003);
  const auto scales = fit::logScales(0.04, 0.8, 30);
  const double* q = &c.xyz[3 * 4321];
  const auto nb = within(c, q, 1.1);  // some beyond the coarsest scale
  std::vector<GlsSample> plain;
  for (const auto& [outer, subdivisions] : std::vector<std::pair<double, int>>{{0, 1}, {1.05, 4}, {0.9, 3}}) {
    const fit::ScaleSweep sweep(scales, outer, subdivisions);
    const auto& radii = sweep.prefixRadii();
    // Beyond t_0, radii t_0 s^k (s the S-th root of t_0 / t_1) up to the first at or past `outer`.
    const double s = std::pow(scales[0] / scales[1], 1.0 / subdivisions);
    const size_t beyond = outer > scales[0] ? size_t(std::ceil(std::log(outer / scales[0]) / std::log(s))) : 0;
    ASSERT_EQ(radii.size(), (scales.size() - 1) * size_t(subdivisions) + 1 + beyond) << subdivisions;
    for (double t : scales) EXPECT_NE(std::find(radii.begin(), radii.end(), t), radii.end()) << "every scale is a radius";
    EXPECT_GE(radii[0], std::max(outer, scales[0]));
    fit::LocalPoints rings;
    std::vector<uint32_t> ringEnd;
    sweep.ringSort(c.xyz.data(), c.n.data(), q, nb, rings, ringEnd);
    ASSERT_EQ(rings.size(), nb.size());
    ASSERT_EQ(ringEnd.size(), radii.size());
    for (size_t m = 0; m < radii.size(); ++m) {
      if (m) {
        ASSERT_LT(radii[m], radii[m - 1]);
      }
      size_t inside = 0;  // brute force: points strictly within the radius
      for (const auto& n : nb) inside += n.d2 < radii[m] * radii[m];
      ASSERT_EQ(ringEnd[m], inside) << m;
      for (size_t i = 0; i < rings.size(); ++i) {
        const double d2 = rings.x[i] * rings.x[i] + rings.y[i] * rings.y[i] + rings.z[i] * rings.z[i];
        EXPECT_EQ(i < ringEnd[m], d2 < radii[m] * radii[m]) << m << " " << i;
      }
    }
    // The finer rings change no sample's bits.
    std::vector<GlsSample> out;
    sweep.compute(rings, ringEnd, out);
    if (plain.empty()) plain = out;
    for (size_t l = 0; l < scales.size(); ++l) {
      EXPECT_EQ(out[l].tau, plain[l].tau) << l;
      EXPECT_EQ(out[l].nu, plain[l].nu) << l;
      EXPECT_EQ(out[l].neighbours, plain[l].neighbours) << l;
    }
  }
}

TEST(Gls, NormalsOfAnyLengthAreMadeUnitAndZeroNormalsCarryNoOrientation) {
  Cloud c = bumpyPatch(20000, 0.001);
  Cloud scaled = c;
  for (size_t i = 0; i < scaled.n.size(); ++i) scaled.n[i] *= 7.5f;  // files may store any length
  const double* q = &c.xyz[3 * 99];
  const auto nb = within(c, q, 0.3);
  const GlsSample a = fit::glsFit(c.xyz.data(), c.n.data(), q, nb, 0.3);
  const GlsSample b = fit::glsFit(scaled.xyz.data(), scaled.n.data(), q, nb, 0.3);
  EXPECT_NEAR(a.kappa, b.kappa, 1e-6 * std::fabs(a.kappa) + 1e-9);
  EXPECT_NEAR(a.tau, b.tau, 1e-9);
  double u[3];
  const float zero[3] = {0, 0, 0}, nan[3] = {NAN, 0, 1};
  fit::unitNormal(zero, u);
  EXPECT_EQ(u[0] * u[0] + u[1] * u[1] + u[2] * u[2], 0.0);
  fit::unitNormal(nan, u);
  EXPECT_EQ(u[0] * u[0] + u[1] * u[1] + u[2] * u[2], 0.0);
}

TEST(Gls, RingSortedAndGatheredNormalsAreUnitNormalsBitForBit) {
  // ringSort and gatherLocal store raw normals and make them unit in one pass
  // (LocalPoints::unitNormals): every entry must hold unitNormal's bits, odd normals included.
  Cloud c = bumpyPatch(20000, 0.001);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> len(1e-3f, 1e3f);
  for (size_t i = 0; i < c.n.size() / 3; ++i)
    for (int k = 0; k < 3; ++k) c.n[3 * i + size_t(k)] *= len(rng);
  const float odd[][3] = {{0, 0, 0}, {NAN, 0, 1}, {INFINITY, 0, 0}, {3e38f, 3e38f, 0}, {1e-30f, 0, 1e-30f}, {-0.0f, 0, 0}};
  for (size_t i = 0; i < 6; ++i) std::copy(odd[i], odd[i] + 3, &c.n[3 * (100 + 7 * i)]);
  const double* q = &c.xyz[3 * 100];
  const auto nb = within(c, q, 0.3);
  fit::LocalPoints rings, gathered;
  std::vector<uint32_t> ringEnd;
  fit::ScaleSweep(fit::logScales(0.02, 0.3, 30), 0, 4).ringSort(c.xyz.data(), c.n.data(), q, nb, rings, ringEnd);
  fit::gatherLocal(c.xyz.data(), c.n.data(), q, nb, gathered);
  size_t oddSeen = 0;
  for (const fit::LocalPoints* pts : {&rings, &gathered}) {
    ASSERT_EQ(pts->size(), nb.size());
    for (size_t j = 0; j < pts->size(); ++j) {
      double u[3];
      fit::unitNormal(&c.n[3 * size_t(pts->index[j])], u);
      const double got[3] = {pts->nx[j], pts->ny[j], pts->nz[j]};
      EXPECT_EQ(std::memcmp(got, u, sizeof u), 0) << "point " << pts->index[j];
      oddSeen += pts->index[j] >= 100 && pts->index[j] < 142 && (pts->index[j] - 100) % 7 == 0;
    }
  }
  EXPECT_GE(oddSeen, 2u);  // some of the odd normals lie within the query (point 100 itself does)
}

TEST(Gls, SphereFitDependsOnThePointSetOnly) {
  // The fit over a prefix with extra far points, over exactly the points within t, and over
  // them shuffled: the same bits (the projections rely on it to pick their source freely).
  const Cloud c = bumpyPatch(30000, 0.003);
  const double* q = &c.xyz[3 * 2024];
  const double t = 0.15, y[3] = {0.01, -0.02, 0.005};
  fit::LocalPoints wide, tight;
  const double yq[3] = {q[0] + y[0], q[1] + y[1], q[2] + y[2]};
  fit::gatherLocal(c.xyz.data(), c.n.data(), q, within(c, q, 0.4), wide);
  auto inner = within(c, yq, t);
  std::mt19937 rng(9);
  std::shuffle(inner.begin(), inner.end(), rng);
  fit::gatherLocal(c.xyz.data(), c.n.data(), q, inner, tight);
  const GlsSample a = fit::sphereFitLocal(wide, wide.size(), y, t);
  const GlsSample b = fit::sphereFitLocal(tight, tight.size(), y, t);
  ASSERT_EQ(a.status, fit::FitStatus::Stable);
  EXPECT_EQ(a.neighbours, b.neighbours);
  EXPECT_EQ(0, std::memcmp(&a.sphere, &b.sphere, sizeof a.sphere));
  // And it is the plain double-precision fit to rounding.
  const GlsSample ref = fit::glsFit(c.xyz.data(), c.n.data(), yq, inner, t);
  EXPECT_NEAR(a.kappa, ref.kappa, 1e-9 * std::fabs(ref.kappa) + 1e-9);
  EXPECT_NEAR(a.tau, ref.tau, 1e-12);
}

TEST(Gls, CoincidentPointsGiveAnUndefinedFit) {
  // Seven copies of one point: no spread, so no sphere (Ponca: UNDEFINED). The per-scale fit,
  // the sweep and the projection's fit all say so instead of a "stable" tau = kappa = nu = 0.
  Cloud c;
  for (int i = 0; i < 7; ++i) {
    c.xyz.insert(c.xyz.end(), {1.0, 2.0, 3.0});
    c.n.insert(c.n.end(), {0, 0, 1});
  }
  const double q[3] = {1.0, 2.0, 3.0}, nearby[3] = {1.01, 2.0, 3.0};
  for (const double* at : {q, nearby}) {
    const GlsSample g = fit::glsFit(c.xyz.data(), c.n.data(), at, within(c, at, 0.5), 0.5);
    EXPECT_EQ(g.neighbours, 7u);
    EXPECT_EQ(g.status, fit::FitStatus::Undefined);
  }
  const fit::ScaleSweep sweep(fit::logScales(0.05, 0.5, 4));
  std::vector<GlsSample> out;
  sweep.compute(c.xyz.data(), c.n.data(), q, within(c, q, 0.5), out);
  for (const auto& g : out) EXPECT_EQ(g.status, fit::FitStatus::Undefined);
  fit::LocalPoints local;
  fit::gatherLocal(c.xyz.data(), c.n.data(), q, within(c, q, 0.5), local);
  const double origin[3] = {0, 0, 0};
  EXPECT_EQ(fit::sphereFitLocal(local, local.size(), origin, 0.5).status, fit::FitStatus::Undefined);
  // One point off the copies gives spread again: 8 neighbours, a defined fit.
  c.xyz.insert(c.xyz.end(), {1.02, 2.0, 3.0});
  c.n.insert(c.n.end(), {0, 0, 1});
  EXPECT_NE(fit::glsFit(c.xyz.data(), c.n.data(), q, within(c, q, 0.5), 0.5).status, fit::FitStatus::Undefined);
}
