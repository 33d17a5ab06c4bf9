// Synthetic shapes: deterministic, on their analytic surfaces, with exact normals.
#include <gtest/gtest.h>

#include <cmath>

#include "mscale/core/error.h"
#include "mscale/io/scan_reader.h"
#include "mscale/synth/shapes.h"
#include "support/test_support.h"

using namespace mscale;
using synth::ShapeParams;

namespace {
ShapeParams shape(const std::string& s, uint64_t n) {
  ShapeParams p;
  p.shape = s;
  p.points = n;
  return p;
}

}  // namespace

TEST(Synth, SphereAndTorusLieOnTheirSurfaces) {
  ShapeParams s = shape("sphere", 10000);
  s.radius = 2;
  for (uint64_t i = 0; i < s.points; i += 7) {
    const auto x = synth::sampleAt(s, i);
    EXPECT_NEAR(std::hypot(x.p[0], x.p[1], x.p[2]), 2.0, 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x.n[k], x.p[k] / 2, 1e-6);
  }
  ShapeParams t = shape("torus", 10000);
  t.sampling = synth::Sampling::Jittered;
  for (uint64_t i = 0; i < t.points; i += 7) {
    const auto x = synth::sampleAt(t, i);
    const double q = std::hypot(x.p[0], x.p[1]) - t.radius;
    EXPECT_NEAR(std::hypot(q, x.p[2]), t.minorRadius, 1e-12);
  }
}

TEST(Synth, PlaneWavesHeightAndNormals) {
  ShapeParams p = shape("plane-waves", 40000);
  for (uint64_t i = 0; i < p.points; i += 13) {
    const auto x = synth::sampleAt(p, i);
    double z = 0, dz = 0;
    for (size_t j = 0; j < 2; ++j) {
      z += p.amplitudes[j] * std::sin(2 * M_PI * x.p[0] / p.wavelengths[j]);
      dz += p.amplitudes[j] * 2 * M_PI / p.wavelengths[j] * std::cos(2 * M_PI * x.p[0] / p.wavelengths[j]);
    }
    EXPECT_NEAR(x.p[2], z, 1e-15);
    EXPECT_NEAR(x.n[0] / x.n[2], -dz, 1e-5);
  }
}

TEST(Synth, RadialShapesNormalsAreOrthogonalToCentralDifferences) {
  // Tangent vectors by central differences of the surface map w -> r(w) w along two
  // directions orthogonal to w; the exact normal must be orthogonal to both.
  for (const char* s : {"golfball", "bumpy-sphere", "sphere"}) {
    ShapeParams p = shape(s, 1000);
    double worst = 0;
    for (uint64_t i = 0; i < 4000; ++i) {
      const auto base = synth::sampleAt(shape(s, 4000), i);
      std::array<double, 3> w{base.p[0], base.p[1], base.p[2]};
      const double len = std::hypot(w[0], w[1], w[2]);
      for (double& c : w) c /= len;
      const std::array<double, 3> a0 = std::fabs(w[2]) < 0.9 ? std::array<double, 3>{0, 0, 1} : std::array<double, 3>{1, 0, 0};
      std::array<double, 3> t1{w[1] * a0[2] - w[2] * a0[1], w[2] * a0[0] - w[0] * a0[2], w[0] * a0[1] - w[1] * a0[0]};
      const double l1 = std::hypot(t1[0], t1[1], t1[2]);
      for (double& c : t1) c /= l1;
      const std::array<double, 3> t2{w[1] * t1[2] - w[2] * t1[1], w[2] * t1[0] - w[0] * t1[2], w[0] * t1[1] - w[1] * t1[0]};
      const synth::Sample exact = synth::radialSampleAt(p, w);
      const float* n = exact.n;
      for (const auto& t : {t1, t2}) {
        const double h = 1e-6;
        std::array<double, 3> wp, wm;
        for (int k = 0; k < 3; ++k) wp[size_t(k)] = w[size_t(k)] + h * t[size_t(k)], wm[size_t(k)] = w[size_t(k)] - h * t[size_t(k)];
        const double lp = std::hypot(wp[0], wp[1], wp[2]), lm = std::hypot(wm[0], wm[1], wm[2]);
        for (int k = 0; k < 3; ++k) wp[size_t(k)] /= lp, wm[size_t(k)] /= lm;
        const auto sp = synth::radialSampleAt(p, wp), sm = synth::radialSampleAt(p, wm);
        double d[3], dl = 0, dot = 0;
        for (int k = 0; k < 3; ++k) d[k] = sp.p[k] - sm.p[k], dl += d[k] * d[k];
        dl = std::sqrt(dl);
        for (int k = 0; k < 3; ++k) dot += n[k] * d[k] / dl;
        worst = std::max(worst, std::fabs(dot));
      }
    }
    // Measured worst 2026-12-12: 1.2e-6 (golfball, at dimple rims), below 1e-6 elsewhere.
    EXPECT_LT(worst, 1e-5) << s;
  }
}

TEST(Synth, GolfballDimplesHaveTheirDepth) {
  ShapeParams p = shape("golfball", 400000);
  const auto centres = synth::dimpleCentres(p);
  ASSERT_EQ(centres.size(), 300u);
  double deepest = 0;
  for (uint64_t i = 0; i < p.points; ++i) {
    const auto x = synth::sampleAt(p, i);
    deepest = std::max(deepest, p.radius - std::hypot(x.p[0], x.p[1], x.p[2]));
  }
  EXPECT_NEAR(deepest, p.dimpleDepth, 0.1 * p.dimpleDepth);
}

TEST(Synth, DeterministicFilesNoiseAndErrors) {
  const auto dir = test::tempDir("synth");
  ShapeParams p = shape("bumpy-sphere", 5000);
  p.noise = 0.01;
  p.sampling = synth::Sampling::Jittered;
  synth::writeSynthetic(RunContext(), p, dir + "/a.ply");
  synth::writeSynthetic(RunContext(), p, dir + "/b.ply");
  EXPECT_EQ(test::readText(dir + "/a.ply"), test::readText(dir + "/b.ply"));
  EXPECT_NE(test::readText(dir + "/a.ply.json").find("\"bump_frequency\""), std::string::npos);
  p.seed = 2;
  synth::writeSynthetic(RunContext(), p, dir + "/c.ply");
  EXPECT_NE(test::readText(dir + "/a.ply"), test::readText(dir + "/c.ply"));
  // Noise: offsets along the exact normal with the requested standard deviation.
  ShapeParams s = shape("sphere", 20000);
  s.noise = 0.01;
  double sum2 = 0;
  for (uint64_t i = 0; i < s.points; ++i) {
    const auto x = synth::sampleAt(s, i);
    const double e = std::hypot(x.p[0], x.p[1], x.p[2]) - 1;
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / double(s.points)), 0.01, 0.0005);
  // Formats: LAS and XYZ round trip through the readers.
  ShapeParams t = shape("torus", 1000);
  synth::writeSynthetic(RunContext(), t, dir + "/t.las");
  synth::writeSynthetic(RunContext(), t, dir + "/t.xyz");
  synth::writeSynthetic(RunContext(), t, dir + "/t.pcd");
  EXPECT_EQ(io::readScan(dir + "/t.las").size(), 1000u);
  EXPECT_EQ(io::readScan(dir + "/t.xyz").size(), 1000u);
  EXPECT_EQ(io::readScan(dir + "/t.pcd").size(), 1000u);
  ShapeParams bad = shape("cube", 10);
  EXPECT_THROW(synth::validate(bad), UsageError);
  const auto r = test::runMscale("synth cube -n 10 -o '" + dir + "/x.ply'");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("unknown shape 'cube'"), std::string::npos) << r.err;
  EXPECT_FALSE(test::fileExists(dir + "/x.ply"));
}
