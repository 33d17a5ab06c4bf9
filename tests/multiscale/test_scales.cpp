// Pertinent scales (seed 002 §4.3) and equalizer editing (§5): clustering against analytic
// cases, regions against brute force, the Equalizer against Eq. 3 summed directly, and end to
// end on plane waves and a golf ball with known feature sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>

#include "mscale/app/analysis_file.h"
#include "mscale/core/error.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "mscale/multiscale/edit.h"
#include "mscale/multiscale/equalizer.h"
#include "mscale/fit/gls.h"
#include "mscale/fit/local_points.h"
#include "mscale/multiscale/pertinent_scales.h"
#include "mscale/multiscale/projection.h"
#include "mscale/multiscale/region.h"
#include "mscale/multiscale/scale_clusters.h"
#include "mscale/plot/figure.h"
#include "mscale/spatial/kd_tree.h"
#include "mscale/synth/shapes.h"
#include "support/figure_check.h"
#include "support/test_support.h"

using namespace mscale;
using namespace mscale::multiscale;
using mscale::app::editSurface;
using mscale::app::medianVariation;
using mscale::app::openAnalysis;
using mscale::app::regionScales;

namespace {

std::vector<double> levels30() {
  std::vector<double> t(30);
  for (size_t l = 0; l < 30; ++l) t[l] = 0.3 * std::pow(0.01 / 0.3, double(l) / 29.0);
  return t;
}

/// Jittered plane waves analysed from 2x the spacing to 0.3 (30 scales): the lattice sampling
/// makes nu zig-zag from level to level, random sampling is what scans look like.
std::string analyzedWaves(const std::string& dir, const std::string& name, std::vector<double> lambda,
                          std::vector<double> amplitude, uint64_t n) {
  synth::ShapeParams p;
  p.shape = "plane-waves";
  p.points = n;
  p.wavelengths = std::move(lambda);
  p.amplitudes = std::move(amplitude);
  p.sampling = synth::Sampling::Jittered;
  const std::string in = dir + "/" + name + ".ply", out = dir + "/" + name + ".h5";
  synth::writeSynthetic(RunContext(), p, in);
  const auto r = test::runMscale("analyze '" + in + "' -o '" + out + "' --scale-max 0.3 --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return out;
}

const Region kInterior = Region::parse("box:0.25,0.25,-1,0.75,0.75,1");

}  // namespace

TEST(ScaleClusters, TwoSeparatedGroupsGiveTwoCentresAtTheirWeightedMeans) {
  const auto t = levels30();
  std::vector<double> beta(30, 0.0);
  const double wc[4] = {1, 3, 2, 1}, wf[4] = {2, 1, 1, 3};
  for (int j = 0; j < 4; ++j) beta[size_t(4 + j)] = wc[j], beta[size_t(20 + j)] = wf[j];
  const auto r = findPertinentScales(t, beta);
  ASSERT_EQ(r.k, 2);
  // Weighted geometric means (log axis).
  double lc = 0, lf = 0;
  for (int j = 0; j < 4; ++j) lc += wc[j] * std::log(t[size_t(4 + j)]) / 7, lf += wf[j] * std::log(t[size_t(20 + j)]) / 7;
  EXPECT_NEAR(r.centres[0], std::exp(lc), 1e-12);
  EXPECT_NEAR(r.centres[1], std::exp(lf), 1e-12);
  EXPECT_LT(r.alpha[1], 0.05);
  // Bands (Eq. 8): b0 = t >= c1, b1 = c2 <= t < c1, b2 = t < c2.
  ASSERT_EQ(r.bands.size(), 3u);
  const auto expect = bandsOf(t, r.centres);
  for (size_t b = 0; b < 3; ++b) EXPECT_TRUE(r.bands[b].first == expect[b].first && r.bands[b].last == expect[b].last);
  EXPECT_EQ(r.bands[0].first, 0);
  EXPECT_EQ(r.bands[2].last, 29);
  for (int l = 0; l < 30; ++l) {
    const int band = t[size_t(l)] >= r.centres[0] ? 0 : t[size_t(l)] >= r.centres[1] ? 1 : 2;
    EXPECT_TRUE(r.bands[size_t(band)].contains(l)) << l;
  }
}

TEST(ScaleClusters, DeterministicForASeedAndSNeverIncreases) {
  const auto t = levels30();
  std::vector<double> beta(30);
  for (size_t l = 0; l < 30; ++l) beta[l] = 1 + std::sin(0.9 * double(l)) + (l % 7 == 0 ? 5 : 0);
  for (uint64_t seed : {1u, 7u, 12345u}) {
    ScaleClusterParams p;
    p.seed = seed;
    const auto a = findPertinentScales(t, beta, p), b = findPertinentScales(t, beta, p);
    EXPECT_EQ(a.k, b.k);
    EXPECT_EQ(a.centres, b.centres);
    EXPECT_EQ(a.s, b.s);
    ASSERT_EQ(a.s.size(), 7u);
    for (size_t k = 1; k < a.s.size(); ++k) EXPECT_LE(a.s[k], a.s[k - 1]) << "k = " << k + 1;
    // With one restart the (k-1)-based run alone still keeps s_k from increasing.
    p.restarts = 1;
    const auto c = findPertinentScales(t, beta, p);
    for (size_t k = 1; k < c.s.size(); ++k) EXPECT_LE(c.s[k], c.s[k - 1]) << "k = " << k + 1;
  }
}

TEST(ScaleClusters, StructurelessWeightsGiveOneScaleAndNoWeightGivesNone) {
  const auto t = levels30();
  // Uniform weights on the (log) axis: alpha_k follows ((k-1)/k)^2, Pham's f(k) ~ 1: k = 1,
  // the centre at the geometric mean of the range.
  const auto r = findPertinentScales(t, std::vector<double>(30, 1.0));
  EXPECT_EQ(r.k, 1);
  EXPECT_NEAR(r.alpha[1], 0.25, 0.02);
  EXPECT_NEAR(r.centres[0], std::sqrt(0.3 * 0.01), 1e-9);
  EXPECT_EQ(r.bands.size(), 2u);
  const auto none = findPertinentScales(t, std::vector<double>(30, 0.0));
  EXPECT_EQ(none.k, 0);
  ASSERT_EQ(none.bands.size(), 1u);
  EXPECT_EQ(none.bands[0].first, 0);
  EXPECT_EQ(none.bands[0].last, 29);
}

TEST(Region, SphereAndBoxAgainstBruteForce) {
  std::vector<double> xyz;
  for (int i = 0; i < 2000; ++i) xyz.insert(xyz.end(), {std::sin(i * 1.3), std::cos(i * 0.7), std::sin(i * 0.11)});
  const Region s = Region::parse("sphere:0.1,0.2,0.0,0.5"), b = Region::parse("box:-0.5,-0.5,-0.5,0.2,0.5,0.1");
  const auto rs = s.resolve(xyz.data(), 2000, true), rb = b.resolve(xyz.data(), 2000, true);
  size_t inS = 0, inB = 0;
  for (size_t i = 0; i < 2000; ++i) {
    const double* p = &xyz[3 * i];
    const double d = std::sqrt((p[0] - 0.1) * (p[0] - 0.1) + (p[1] - 0.2) * (p[1] - 0.2) + p[2] * p[2]);
    inS += d <= 0.5;
    EXPECT_NEAR(rs.distance[i], std::max(0.0, d - 0.5), 1e-12);
    const bool box = p[0] >= -0.5 && p[0] <= 0.2 && p[1] >= -0.5 && p[1] <= 0.5 && p[2] >= -0.5 && p[2] <= 0.1;
    inB += box;
    EXPECT_EQ(rb.distance[i] == 0, box);
  }
  EXPECT_EQ(rs.members.size(), inS);
  EXPECT_EQ(rb.members.size(), inB);
  EXPECT_THROW(Region::parse("sphere:1,2,3"), UsageError);
  EXPECT_THROW(Region::parse("box:1,1,1,0,0,0"), UsageError);
  EXPECT_THROW(Region::parse("cube:1"), UsageError);
}

TEST(Region, IdsAndSelectionFiles) {
  const auto dir = test::tempDir("region");
  std::vector<double> xyz;
  for (int i = 0; i < 100; ++i) xyz.insert(xyz.end(), {double(i), 0.0, 0.0});
  {
    std::ofstream f(dir + "/ids.txt");
    f << "# selection\n3\n7\n\n7\n42  \n";
  }
  const auto r = Region::parse("ids:" + dir + "/ids.txt").resolve(xyz.data(), 100, true, 5.0);
  EXPECT_EQ(r.members, (std::vector<uint32_t>{3, 7, 42}));
  EXPECT_EQ(r.distance[5], 2.0);
  EXPECT_EQ(r.distance[0], 3.0);
  EXPECT_TRUE(std::isinf(r.distance[90]));  // beyond the reach
  {
    std::ofstream f(dir + "/bad.txt");
    f << "1\n2\nthree\n";
  }
  try {
    Region::parse("ids:" + dir + "/bad.txt").resolve(xyz.data(), 100);
    FAIL() << "a bad id list must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(dir + "/far.txt");
    f << "100\n";
  }
  EXPECT_THROW(Region::parse("ids:" + dir + "/far.txt").resolve(xyz.data(), 100), InputError);
  // Found by tests/fuzz/fuzz_option_parsers: an index past 2^64 threw std::out_of_range (exit 1,
  // "stoull") instead of naming the file and line.
  test::writeText(dir + "/zeros.txt", "0000000000000000000000005\n");  // leading zeros are not digits of size
  EXPECT_EQ(Region::parse("ids:" + dir + "/zeros.txt").resolve(xyz.data(), 100).members, (std::vector<uint32_t>{5}));
  test::writeText(dir + "/huge.txt", "5\n184467440737095516160\n");
  try {
    Region::parse("ids:" + dir + "/huge.txt").resolve(xyz.data(), 100);
    FAIL() << "an index past 2^64 must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: index 184467440737095516160 is out of range"), std::string::npos) << e.what();
  }
  // A PLY selection (as CloudCompare saves it): points near input points 10 and 11.
  PointSet sel;
  sel.positions = {10.01, 0.0, 0.0, 10.8, 0.1, 0.0};
  io::writeScan(dir + "/sel.ply", sel);
  const auto p = Region::parse("ply:" + dir + "/sel.ply").resolve(xyz.data(), 100);
  EXPECT_EQ(p.members, (std::vector<uint32_t>{10, 11}));
  EXPECT_NEAR(p.maxMatchDistance, std::hypot(0.2, 0.1), 1e-12);
}

TEST(Equalizer, GainsAgainstEquation3AndUnitGainsGiveTheInputBack) {
  const size_t n = 500, L = 12;
  std::vector<double> input(3 * n);
  std::vector<float> disp(n * L * 3);
  for (size_t i = 0; i < input.size(); ++i) input[i] = 1e5 + std::sin(double(i));  // UTM-like offsets
  for (size_t i = 0; i < disp.size(); ++i) disp[i] = float(1e-3 * std::cos(0.37 * double(i)));
  const std::vector<LevelRange> bands = {{0, 3}, {4, 8}, {9, 11}};
  const Equalizer eq(input, disp, L, bands);
  std::vector<double> out;
  eq.apply({1, 1, 1}, nullptr, out);
  EXPECT_EQ(0, std::memcmp(out.data(), input.data(), 8 * input.size()));
  const std::vector<double> g = {0.5, 0.0, 2.0};
  eq.apply(g, nullptr, out);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      // Eq. 3 directly: P^0 + sum a_l D^l with P^0 = P^L - sum D^l.
      double base = input[3 * i + size_t(k)], edited = 0;
      for (size_t l = 0; l < L; ++l) {
        const double d = disp[(i * L + l) * 3 + size_t(k)];
        base -= d;
        edited += (l <= 3 ? g[0] : l <= 8 ? g[1] : g[2]) * d;
      }
      EXPECT_NEAR(out[3 * i + size_t(k)], base + edited, 1e-9) << i;
    }
  // Weight 0: bitwise the input; weight 1: bitwise the global edit.
  std::vector<float> w(n, 0.0f);
  for (size_t i = 0; i < n / 2; ++i) w[i] = 1.0f;
  std::vector<double> local;
  eq.apply(g, w.data(), local);
  EXPECT_EQ(0, std::memcmp(local.data(), out.data(), 8 * 3 * (n / 2)));
  EXPECT_EQ(0, std::memcmp(local.data() + 3 * (n / 2), input.data() + 3 * (n / 2), 8 * 3 * (n - n / 2)));
  EXPECT_THROW(Equalizer(input, disp, L, {{0, 5}, {5, 6}}), mscale::UsageError);
}

TEST(Equalizer, EditWeightFallsSmoothlyToZero) {
  EXPECT_EQ(editWeight(0, 1), 1.0f);
  EXPECT_EQ(editWeight(1, 1), 0.0f);
  EXPECT_EQ(editWeight(5, 1), 0.0f);
  EXPECT_NEAR(editWeight(0.5, 1), 0.5f, 1e-7);
  // C1: slopes vanish at both ends, and no step anywhere exceeds the largest slope 1.5 / W.
  EXPECT_NEAR((1 - editWeight(1e-4, 1)) / 1e-4, 0.0, 1e-3);
  EXPECT_NEAR(editWeight(1 - 1e-4, 1) / 1e-4, 0.0, 1e-3);
  for (double d = 0; d < 1; d += 0.01) EXPECT_LE(std::fabs(editWeight(d, 1) - editWeight(d + 0.01, 1)), 0.0151);
}

TEST(PertinentScales, TwoWavesGiveAFineScaleBelowTheFineWaveAndACoarseOneBeyondIt) {
  // Two jittered waves, lambda1 = 0.08 and lambda2 = 0.6 (amplitude 0.08 lambda each), spacing
  // 0.01, analysed over the fair range 0.02 .. 0.72 (issue 13; the 5 x 5 square with
  // 250k points, ROI 1.5 .. 3.5, gives the same: k = 2 at 0.0289 and 0.177).
  // What seed 002 Eq. 5 gives, reasoned rather than fitted: pertinence sits at minima of nu
  // and the third factor favours the last minimum before each transition, so the fine scale
  // lies below the fine wave's transition (t_min .. 0.6 lambda1) and the coarse one between the
  // fine wave's first null (~1.2 lambda1) and the coarse wave's transition (0.6 lambda2). Their
  // ratio is not the wavelength ratio 7.5, but within 0.6 .. 1.1 of it; the transitions (maxima
  // of the median nu) are what stand in the wavelength ratio.
  const double l1 = 0.08, l2 = 0.6;
  const auto dir = test::tempDir("scales");
  synth::ShapeParams p;
  p.shape = "plane-waves";
  p.size = 3.2;
  p.points = 102400;
  p.wavelengths = {l1, l2};
  p.amplitudes = {0.08 * l1, 0.08 * l2};
  p.sampling = synth::Sampling::Jittered;
  synth::writeSynthetic(RunContext(), p, dir + "/w.ply");
  const auto run = test::runMscale("analyze '" + dir + "/w.ply' -o '" + dir + "/w.h5' --scale-min 0.02 --scale-max 0.72 --quiet");
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const auto a = openAnalysis(dir + "/w.h5");
  const auto r = regionScales(a, Region::parse("box:1.1,1.1,-1,2.1,2.1,1"), {});
  ASSERT_EQ(r.clusters.k, 2);
  const double coarse = r.clusters.centres[0], fine = r.clusters.centres[1];
  std::printf("two waves: k = 2 at %.4g and %.4g, ratio %.3g (lambda2 / lambda1 = %.3g)\n", coarse, fine, coarse / fine, l2 / l1);
  EXPECT_GE(fine, a.t.back());
  EXPECT_LE(fine, 0.6 * l1);
  EXPECT_GE(coarse, 1.2 * l1);
  EXPECT_LE(coarse, 0.6 * l2);
  EXPECT_GE(coarse / fine, 0.6 * l2 / l1);
  EXPECT_LE(coarse / fine, 1.1 * l2 / l1);

  // Removing the levels finer than 2 lambda1 removes the fine wave and keeps the coarse one.
  EditRequest q;
  q.bands = levelBands(a.t.size());
  for (double t : a.t) q.gains.push_back(t < 2 * l1 ? 0.0 : 1.0);
  q.normals = false;
  const auto before = test::waveAmplitudes(a.positions, l1, l2, 1.1, 2.1);
  const auto after = test::waveAmplitudes(editSurface(RunContext(), a, q).positions, l1, l2, 1.1, 2.1);
  std::printf("two waves, levels below 2 lambda1 removed: fine %.3g -> %.3g, coarse %.3g -> %.3g\n", before[0], after[0],
              before[1], after[1]);
  EXPECT_LE(after[0], 0.1 * before[0]);
  EXPECT_NEAR(after[1], before[1], 0.1 * before[1]);
}

TEST(PertinentScales, OneWaveGivesTheWaveAndTheCarrierPlane) {
  // One wave (0.08) over 2x spacing .. 0.3: the wave's scale below its transition and the
  // carrier plane's once the wave is smoothed away (beyond lambda).
  const auto dir = test::tempDir("scales");
  const auto a = openAnalysis(analyzedWaves(dir, "one", {0.08}, {0.005}, 40000));
  const auto r = regionScales(a, kInterior, {});
  std::printf("one wave: k = %d, centres", r.clusters.k);
  for (double c : r.clusters.centres) std::printf(" %.4g", c);
  std::printf("\n");
  ASSERT_GE(r.clusters.k, 2);
  EXPECT_GT(r.clusters.centres.front(), 1.2 * 0.08);
  EXPECT_LT(r.clusters.centres.back(), 0.6 * 0.08);
}

TEST(ScaleClusters, NoiselessSphereHasNoPertinentStructure) {
  // A noiseless sphere has constant curvature: nu is rounding noise and so is beta (about 4e-17
  // per point). Before the negligible-mass and degenerate-distortion rules, 2,000 points at 8
  // levels gave k = 6 with alpha_6 = 4e-33.
  const auto dir = test::tempDir("scales");
  synth::ShapeParams p;
  p.shape = "sphere";
  p.points = 2000;
  synth::writeSynthetic(RunContext(), p, dir + "/s.ply");
  ASSERT_EQ(test::runMscale("analyze '" + dir + "/s.ply' -o '" + dir + "/s.h5' --scales 8 --quiet").exitCode, 0);
  const auto r = regionScales(openAnalysis(dir + "/s.h5"), Region::parse(""), {});
  EXPECT_LE(r.clusters.k, 1);
}

TEST(ScaleClusters, SearchStopsBeforeADegenerateDistortion) {
  // Five weighted levels in two tight groups: k = 5 puts every level in a cluster of its own
  // (s_5 = 0, alpha_5 = 0), which says nothing about structure; the two groups are the answer.
  const auto t = levels30();
  std::vector<double> beta(30, 0.0);
  beta[3] = 1, beta[4] = 2, beta[5] = 1, beta[20] = 2, beta[21] = 1;
  const auto r = findPertinentScales(t, beta);
  ASSERT_GE(r.s.size(), 5u);
  EXPECT_LE(r.s[4], 1e-20);
  EXPECT_EQ(r.k, 2);
  // All the weight on one level: nothing to split.
  std::vector<double> one(30, 0.0);
  one[12] = 3;
  EXPECT_EQ(findPertinentScales(t, one).k, 1);
  // A mass at or below negligibleMass is no structure at all.
  ScaleClusterParams q;
  q.negligibleMass = 10;
  EXPECT_EQ(findPertinentScales(t, beta, q).k, 0);
}

TEST(PertinentScales, MedianVariationIsTheMedianOfTheMembersRows) {
  // 150000 rows cross two 65536-row blocks. Level 0: spread values with ties; 1: a NaN every
  // third row and negatives; 2: NaN only; 3: two values far apart, so that for an even count
  // the middle ranks fall in different histogram bins.
  const auto dir = test::tempDir("median");
  const uint64_t n = 150000, L = 4;
  std::vector<float> nu(n * L);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> U(0, 1000);
  for (uint64_t i = 0; i < n; ++i) {
    nu[i * L + 0] = i % 5 == 0 ? 7.0f : U(rng);
    nu[i * L + 1] = i % 3 == 0 ? NAN : U(rng) - 300;
    nu[i * L + 2] = NAN;
    nu[i * L + 3] = (i * 7919) % 2 == 0 ? 1.0f : 1000.0f;
  }
  {
    io::StoreWriter w(dir + "/v.h5", io::StoreInfo{"test", "", "", n});
    w.createDataset("/gls/variation", io::H5Type::Float32, {n, L}, "nu");
    w.writeRows("/gls/variation", 0, n, nu.data());
    w.commit();
  }
  auto brute = [&](const std::vector<uint32_t>& m, size_t l) {
    std::vector<double> v;
    for (uint32_t i : m)
      if (std::isfinite(nu[i * L + l])) v.push_back(nu[i * L + l]);
    if (v.empty()) return double(NAN);
    std::sort(v.begin(), v.end());
    return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
  };
  std::vector<uint32_t> all(n), sevenths, one = {70001}, secondBlock;
  for (uint32_t i = 0; i < n; ++i) all[i] = i;
  for (uint32_t i = 3; i < n; i += 7) sevenths.push_back(i);
  for (uint32_t i = 65536; i < 131072; i += 2) secondBlock.push_back(i);
  for (const auto* m : {&all, &sevenths, &one, &secondBlock}) {
    const auto med = medianVariation(dir + "/v.h5", *m, L);
    ASSERT_EQ(med.size(), L);
    for (size_t l = 0; l < L; ++l) {
      const double want = brute(*m, l);
      if (std::isnan(want)) EXPECT_TRUE(std::isnan(med[l])) << m->size() << " level " << l;
      else EXPECT_EQ(med[l], want) << m->size() << " members, level " << l;
    }
  }
  EXPECT_EQ(medianVariation(dir + "/v.h5", all, L)[3], 500.5);  // 75000 ones, 75000 thousands
  {
    io::StoreWriter w(dir + "/none.h5", io::StoreInfo{"test", "", "", n});
    w.commit();
  }
  EXPECT_THROW(medianVariation(dir + "/none.h5", all, L), InputError);
}

TEST(PertinentScales, GolfBallHasAScaleAtTheDimpleRadius) {
  const auto dir = test::tempDir("scales");
  synth::ShapeParams p;
  p.shape = "golfball";
  p.points = 100000;
  p.sampling = synth::Sampling::Jittered;
  synth::writeSynthetic(RunContext(), p, dir + "/g.ply");
  const auto run = test::runMscale("analyze '" + dir + "/g.ply' -o '" + dir + "/g.h5' --quiet");
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const auto a = openAnalysis(dir + "/g.h5");
  const auto r = regionScales(a, Region::parse(""), {});
  // The dimples' transition is where the support spans a whole dimple: the median nu peaks
  // near the dimple diameter 2 r_d (measured 0.155 .. 0.171 for r_d = 0.08). Eq. 5 puts the
  // pertinence at the minima below it, spread over the dimple's stable range (measured
  // 2026-12-14 with the third factor over minima: k = 1 at 0.057 = 0.71 r_d).
  io::StoreReader h5(dir + "/g.h5");
  const auto nu = h5.readFloat("/gls/variation");
  const size_t L = a.t.size(), n = a.points();
  size_t peak = 0;
  double peakValue = -1;
  for (size_t l = 0; l < L; ++l) {
    std::vector<float> col;
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(nu[i * L + l])) col.push_back(nu[i * L + l]);
    std::nth_element(col.begin(), col.begin() + long(col.size() / 2), col.end());
    if (col[col.size() / 2] > peakValue) peakValue = col[col.size() / 2], peak = l;
  }
  EXPECT_NEAR(a.t[peak] / (2 * p.dimpleRadius), 1.0, 0.2);
  bool dimple = false;
  for (double c : r.clusters.centres) dimple = dimple || (c > 0.5 * p.dimpleRadius && c < 2 * p.dimpleRadius);
  EXPECT_TRUE(dimple) << r.clusters.k;
  // The CLI writes the JSON, the figure and the same result.
  const auto cli = test::runMscale("scales '" + dir + "/g.h5' --json '" + dir + "/g.json' --plot '" + dir +
                                   "/g.svg' --quiet");
  ASSERT_EQ(cli.exitCode, 0) << cli.err;
  std::ifstream js(dir + "/g.json");
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"k\"", "\"scales\"", "\"scales_in_spacing\"", "\"bands\"", "\"beta\"", "\"s\"", "\"alpha\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  EXPECT_NE(text.find("\"k\": " + std::to_string(r.clusters.k)), std::string::npos);
  EXPECT_EQ(readBandsJson(dir + "/g.json").size(), r.clusters.bands.size());
  // The figure (880 x 690): the SVG parses as XML; its title names the region and k; the
  // labels of the scales (as this test prints them), the bands, the axes and the chosen k are
  // among the texts it draws, each drawn (one glyph per character), none in a missing glyph.
  const auto svg = test::readSvg(dir + "/g.svg");
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  EXPECT_EQ(svg.root, "svg");
  EXPECT_EQ(svg.width, 880);
  EXPECT_EQ(svg.height, 690);
  const std::string title = "Pertinent scales of the whole cloud in g.h5: k = " + std::to_string(r.clusters.k);
  EXPECT_EQ(svg.title, title);
  char top[128];
  std::snprintf(top, sizeof top, "t / spacing (spacing s = %.3g input units)", a.spacing);
  std::vector<std::string> expected = {title, "scale t (input units, log axis)", top, "pertinence βₗ", "median ν",
                                       "median ν (right axis)", "number of scales k", "αₖ = sₖ / sₖ₋₁",
                                       "chosen k = " + std::to_string(r.clusters.k)};
  for (size_t j = 0; j < r.clusters.centres.size(); ++j) {
    char c[64];
    std::snprintf(c, sizeof c, "c%zu = %.3g", j + 1, r.clusters.centres[j]);
    expected.push_back(c);
  }
  for (size_t b = 0; b < r.clusters.bands.size(); ++b)
    if (!r.clusters.bands[b].empty()) expected.push_back("b" + std::to_string(b));
  test::expectLabelsDrawn(svg, expected);
  // The same drawing as PNG and PDF: the size, and a PNG that is not one colour.
  EXPECT_EQ(test::runMscale("scales '" + dir + "/g.h5' --plot '" + dir + "/g.png' --quiet").exitCode, 0);
  const auto png = test::readPng(dir + "/g.png");
  ASSERT_TRUE(png.error.empty()) << png.error;
  EXPECT_EQ(png.width, 880);
  EXPECT_EQ(png.height, 690);
  EXPECT_FALSE(png.uniform());
  EXPECT_EQ(test::runMscale("scales '" + dir + "/g.h5' --plot '" + dir + "/g.pdf' --quiet").exitCode, 0);
  const auto pdf = test::readPdf(dir + "/g.pdf");
  ASSERT_TRUE(pdf.error.empty()) << pdf.error;
  EXPECT_EQ(pdf.width, 880);
  EXPECT_EQ(pdf.height, 690);
  test::expectRefused("scales '" + dir + "/g.h5' --plot '" + dir + "/g.gif' --quiet", "--plot " + dir + "/g.gif: a figure is written as .png, .svg or .pdf");
  EXPECT_FALSE(test::fileExists(dir + "/g.gif"));
  EXPECT_EQ(test::runMscale("scales '" + dir + "/g.h5' --roi sphere:9,9,9,0.1 --quiet").exitCode, 2);
}

TEST(Edit, PlaneWaveGainsRemoveAndDoubleTheFineWave) {
  const auto dir = test::tempDir("edit");
  const auto file = analyzedWaves(dir, "w", {0.05, 0.25}, {0.003, 0.015}, 40000);
  const auto a = openAnalysis(file);
  const auto sc = regionScales(a, kInterior, {});
  ASSERT_EQ(sc.clusters.k, 2);
  auto amplitudes = [](const std::vector<double>& pos) { return test::waveAmplitudes(pos, 0.05, 0.25, 0.25, 0.75); };
  const auto in = amplitudes(a.positions);
  EditRequest q;
  q.bands = sc.clusters.bands;
  q.normals = false;
  // The fine wave lives in the bands finer than the coarse pertinent scale: b_1 and b_2.
  q.gains = {1, 0, 0};
  const auto removed = amplitudes(editSurface(RunContext(), a, q).positions);
  EXPECT_LT(removed[0], 0.1 * in[0]);
  EXPECT_NEAR(removed[1], in[1], 0.1 * in[1]);
  q.gains = {1, 2, 2};
  const auto doubled = amplitudes(editSurface(RunContext(), a, q).positions);
  EXPECT_NEAR(doubled[0], 2 * in[0], 0.15 * 2 * in[0]);
  q.gains = {1, 1, 1};
  const auto same = editSurface(RunContext(), a, q);
  EXPECT_EQ(0, std::memcmp(same.positions.data(), a.positions.data(), 8 * a.positions.size()));
}

TEST(Edit, LocalEditsLeaveFarPointsAndMatchTheGlobalEditDeepInside) {
  const auto dir = test::tempDir("edit");
  const auto file = analyzedWaves(dir, "w", {0.05, 0.25}, {0.003, 0.015}, 20000);
  const auto a = openAnalysis(file);
  EditRequest q;
  q.bands = {{0, 9}, {10, 19}, {20, 29}};
  q.gains = {1, 0, 3};
  q.normals = false;
  const auto global = editSurface(RunContext(), a, q);
  q.region = Region::parse("sphere:0.5,0.5,0,0.15");
  q.falloff = 0.1;
  const auto local = editSurface(RunContext(), a, q);
  size_t far = 0, inside = 0;
  double worstJump = 0;
  for (size_t i = 0; i < a.points(); ++i) {
    const double* p = &a.positions[3 * i];
    const double r = std::hypot(p[0] - 0.5, p[1] - 0.5, p[2]);
    if (r > 0.15 + 0.1 + 1e-9) {
      ++far;
      ASSERT_EQ(0, std::memcmp(&local.positions[3 * i], p, 24)) << i;
    } else if (r <= 0.15) {
      ++inside;
      ASSERT_EQ(0, std::memcmp(&local.positions[3 * i], &global.positions[3 * i], 24)) << i;
    }
    worstJump = std::max(worstJump, double(local.weight[i]));
  }
  EXPECT_GT(far, 1000u);
  EXPECT_GT(inside, 500u);
  // Across the boundary the displacement is continuous: between a point and its 6 nearest
  // neighbours, local = w * global, so |local_i - local_j| <= |w_i - w_j| |global_i| + |global_i -
  // global_j| with |w_i - w_j| <= 1.5 |p_i - p_j| / W (the falloff's largest slope).
  spatial::KdTree tree(a.positions.data(), nullptr, a.points());
  std::vector<spatial::Neighbor> nb;
  double worstExcess = -1;
  size_t checked = 0;
  for (size_t i = 0; i < a.points(); ++i) {
    const double* p = &a.positions[3 * i];
    const double r = std::hypot(p[0] - 0.5, p[1] - 0.5, p[2]);
    if (r < 0.13 || r > 0.27) continue;  // the falloff ring and a margin on both sides
    tree.knn(p, 7, 0.05, nb);
    for (const auto& n : nb) {
      if (n.index == i) continue;
      const size_t j = n.index;
      double dl = 0, dg = 0, gi = 0;
      for (int k = 0; k < 3; ++k) {
        const double li = local.positions[3 * i + size_t(k)] - p[k], lj = local.positions[3 * j + size_t(k)] - a.positions[3 * j + size_t(k)];
        const double ggi = global.positions[3 * i + size_t(k)] - p[k], ggj = global.positions[3 * j + size_t(k)] - a.positions[3 * j + size_t(k)];
        dl += (li - lj) * (li - lj), dg += (ggi - ggj) * (ggi - ggj), gi += ggi * ggi;
      }
      const double bound = 1.5 * std::sqrt(n.d2) / 0.1 * std::sqrt(gi) + std::sqrt(dg);
      worstExcess = std::max(worstExcess, std::sqrt(dl) - bound);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_LE(worstExcess, 1e-9);
  EXPECT_EQ(worstJump, 1.0);
}

namespace {
/// A noisy height field of n points (noise about 1 x spacing), where the plain iteration
/// y_{k+1} = P(y_k) is slow: positions, unit normals and their tree.
struct NoisyWaves {
  std::vector<double> xyz, unit;
  std::unique_ptr<spatial::KdTree> tree;
};
NoisyWaves noisyWaves(uint64_t n) {
  synth::ShapeParams p;
  p.shape = "plane-waves";
  p.points = n;
  p.wavelengths = {0.05, 0.25};
  p.amplitudes = {0.003, 0.015};
  p.sampling = synth::Sampling::Jittered;
  p.noise = 0.005;
  NoisyWaves w;
  std::vector<float> normals;
  for (uint64_t i = 0; i < n; ++i) {
    const auto s = synth::sampleAt(p, i);
    w.xyz.insert(w.xyz.end(), s.p, s.p + 3);
    normals.insert(normals.end(), s.n, s.n + 3);
  }
  w.unit = fit::unitNormals(normals.data(), n);
  w.tree = std::make_unique<spatial::KdTree>(w.xyz.data(), nullptr, n);
  return w;
}
}  // namespace

TEST(Projection, AcceleratedIterationReachesThePlainIterationsFixedPoint) {
  // Reference: the plain iteration run to a tight tolerance with a high cap.
  const NoisyWaves w = noisyWaves(40000);
  const std::vector<double>& xyz = w.xyz;
  const std::vector<double>& unit = w.unit;
  const spatial::KdTree& tree = *w.tree;
  const uint64_t points = xyz.size() / 3;
  ProjectionParams plain, tight, fast;
  plain.accelerate = false;
  tight.accelerate = false, tight.tolerance = 1e-9, tight.maxIterations = 500;
  size_t plainCapped = 0, fastCapped = 0, compared = 0, far = 0;
  double worst = 0;
  for (uint64_t i = 0; i < points; i += 10) {
    const double* x = &xyz[3 * i];
    if (x[0] < 0.2 || x[0] > 0.8 || x[1] < 0.2 || x[1] > 0.8) continue;
    for (double t : {0.012, 0.03}) {
      double yr[3], yp[3], yf[3];
      const uint8_t fr = projectOntoSurface(tree, xyz.data(), unit.data(), x, t, tight, yr);
      plainCapped += projectOntoSurface(tree, xyz.data(), unit.data(), x, t, plain, yp) == kNotConverged;
      const uint8_t ff = projectOntoSurface(tree, xyz.data(), unit.data(), x, t, fast, yf);
      fastCapped += ff == kNotConverged;
      if (fr != 0 || ff != 0) continue;
      const double e = std::hypot(yf[0] - yr[0], yf[1] - yr[1], yf[2] - yr[2]) / t;
      worst = std::max(worst, e);
      far += e > 2e-3;  // a stop at step < 1e-4 t with ratio r is within 1e-4 t r / (1 - r) of the limit
      ++compared;
    }
  }
  // Measured 2026-12-12: 2773 compared, worst 8.6e-4 t; at the 10-step cap: plain 651,
  // accelerated 89. On lone-star.las: 9.1% of projections at the cap before, 2.0% after, and
  // 23% less compute; against a 30-step plain run, mean 1.6e-5 t, 99th percentile 2.4e-4 t,
  // 5e-7 of the level positions at another fixed point (> 0.01 t away).
  EXPECT_GT(compared, 2000u);
  EXPECT_EQ(far, 0u) << "worst " << worst;
  EXPECT_LT(fastCapped, plainCapped / 2 + 1) << plainCapped;
  std::printf("projection: %zu compared, worst %.3g t; at the cap: plain %zu, accelerated %zu\n", compared, worst,
              plainCapped, fastCapped);
}

TEST(Projection, EveryFitGetsTheSameBitsFromTheLocalRingsAndFromTheTree) {
  // The decomposition's chain of projections (fine to coarse, each from the last one's
  // result) served three ways: from a ring-sorted local set around q that holds everything,
  // from the tree alone with its gathered points kept across iterates and scales, and from the
  // tree with a fresh source for every scale. The fits depend on the point sets only, so the
  // three agree bit for bit.
  const NoisyWaves w = noisyWaves(30000);
  const std::vector<double>& xyz = w.xyz;
  const std::vector<double>& unit = w.unit;
  const spatial::KdTree& tree = *w.tree;
  const auto scales = fit::logScales(0.008, 0.06, 12);
  const double gathered = 1.3 * scales[0];
  const fit::ScaleSweep sweep(scales, gathered, 4);
  ProjectionParams params;
  size_t compared = 0, moved = 0;
  for (uint64_t i = 0; i < xyz.size() / 3; i += 97) {
    const double* q = &xyz[3 * i];
    if (q[0] < 0.15 || q[0] > 0.85 || q[1] < 0.15 || q[1] > 0.85) continue;
    std::vector<spatial::Neighbor> nb;
    tree.radiusUnsorted(q, gathered, nb);
    fit::LocalPoints local;
    std::vector<uint32_t> ringEnd;
    sweep.ringSort(xyz.data(), unit.data(), q, nb, local, ringEnd);
    FitSource rings, kept;
    rings.local = &local, rings.ringScales = &sweep.prefixRadii(), rings.ringEnd = &ringEnd, rings.gathered = gathered;
    for (FitSource* s : {&rings, &kept}) {
      s->tree = &tree, s->xyz = xyz.data(), s->unitNormals = unit.data();
      s->setCentre(q);
    }
    double xr[3] = {0, 0, 0}, xk[3] = {0, 0, 0}, xf[3] = {0, 0, 0};
    for (size_t l = scales.size(); l-- > 0;) {
      FitSource fresh = kept;
      fresh.setCentre(q);
      double yr[3], yk[3], yf[3];
      const uint8_t fr = projectOntoSurface(rings, xr, scales[l], params, yr);
      const uint8_t fk = projectOntoSurface(kept, xk, scales[l], params, yk);
      const uint8_t ff = projectOntoSurface(fresh, xf, scales[l], params, yf);
      ASSERT_EQ(fr, fk) << i << " " << l;
      ASSERT_EQ(fr, ff) << i << " " << l;
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(yr[k], yk[k]) << i << " " << l;
        ASSERT_EQ(yr[k], yf[k]) << i << " " << l;
      }
      moved += yr[2] != xr[2];
      std::copy_n(yr, 3, xr), std::copy_n(yk, 3, xk), std::copy_n(yf, 3, xf);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1500u);
  EXPECT_GT(moved, compared / 2) << "the projections move the points";
}
