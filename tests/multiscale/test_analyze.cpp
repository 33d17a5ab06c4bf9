// mscale analyze end to end: sphere levels, plane-waves decomposition, reconstruction, and
// bitwise independence of tiles and threads.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <cstring>

#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/synth/shapes.h"
#include "support/test_support.h"

using namespace mscale;

namespace {

std::string makeScan(const std::string& dir, const std::string& name, const synth::ShapeParams& p) {
  synth::writeSynthetic(RunContext(), p, dir + "/" + name);
  return dir + "/" + name;
}

struct Analysis {
  std::vector<double> pos, base, t;
  std::vector<float> disp, kappa, tau, nu, beta;
  std::vector<uint8_t> status;
  size_t n = 0, L = 0;
  /// P^l = P^0 + sum_{m < l} D^m (seed 002 Eq. 3 with a_m = 1 below l, 0 above).
  std::array<double, 3> level(size_t i, size_t l) const {
    std::array<double, 3> p{base[3 * i], base[3 * i + 1], base[3 * i + 2]};
    for (size_t m = 0; m < l; ++m)
      for (int k = 0; k < 3; ++k) p[size_t(k)] += disp[(i * L + m) * 3 + size_t(k)];
    return p;
  }
};

Analysis load(const std::string& h5) {
  io::StoreReader r(h5);
  EXPECT_EQ(r.intAttribute("/", "complete"), 1);
  Analysis a;
  a.pos = r.readDouble("/points/position");
  a.base = r.readDouble("/multiscale/base");
  a.t = r.readDouble("/scales/t");
  a.disp = r.readFloat("/multiscale/displacement");
  a.kappa = r.readFloat("/gls/kappa");
  a.tau = r.readFloat("/gls/tau");
  a.nu = r.readFloat("/gls/variation");
  a.beta = r.readFloat("/pertinence/beta");
  a.status = r.readUInt8("/gls/status");
  a.n = a.pos.size() / 3;
  a.L = a.t.size();
  return a;
}

/// The two-wave height field the decomposition tests use: lambda1 = 0.06, lambda2 = 0.4 on a
/// 120 x 120 lattice of the unit square.
synth::ShapeParams twoWaves(synth::Sampling sampling = synth::Sampling::Uniform) {
  synth::ShapeParams p;
  p.shape = "plane-waves";
  p.points = 14400;
  p.wavelengths = {0.06, 0.4};
  p.amplitudes = {0.004, 0.02};
  p.sampling = sampling;
  return p;
}

}  // namespace

TEST(Analyze, SphereLevelsStayOnTheSphereAndReconstructTheInput) {
  const auto dir = test::tempDir("analyze");
  synth::ShapeParams p;
  p.shape = "sphere";
  p.points = 6000;
  const std::string in = makeScan(dir, "s.ply", p);
  const auto r = test::runMscale("analyze '" + in + "' -o '" + dir + "/a.h5' --scales 6 --scale-max 8x --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Analysis a = load(dir + "/a.h5");
  ASSERT_EQ(a.L, 6u);
  for (size_t l = 1; l < a.L; ++l) EXPECT_LT(a.t[l], a.t[l - 1]);
  double worstLevel = 0, worstRec = 0, worstKappa = 0;
  for (size_t i = 0; i < a.n; ++i) {
    for (size_t l = 0; l <= a.L; ++l) {
      const auto q = a.level(i, l);
      worstLevel = std::max(worstLevel, std::fabs(std::hypot(q[0], q[1], q[2]) - 1.0));
    }
    const auto back = a.level(i, a.L);  // all gains 1
    for (int k = 0; k < 3; ++k) worstRec = std::max(worstRec, std::fabs(back[size_t(k)] - a.pos[3 * i + size_t(k)]));
    for (size_t l = 0; l < a.L; ++l) {
      ASSERT_EQ(a.status[i * a.L + l] & 3, 0) << i << " " << l;
      worstKappa = std::max(worstKappa, std::fabs(a.kappa[i * a.L + l] - 1.0));
      EXPECT_LT(a.nu[i * a.L + l], 1e-6);
    }
  }
  EXPECT_LT(worstLevel, 1e-5);
  EXPECT_LT(worstRec, 1e-12);
  EXPECT_LT(worstKappa, 1e-4);
}

TEST(Analyze, PlaneWavesFineWaveLeavesCoarseLevels) {
  const auto dir = test::tempDir("analyze");
  const synth::ShapeParams p = twoWaves();
  const std::string in = makeScan(dir, "w.ply", p);
  const auto r = test::runMscale("analyze '" + in + "' -o '" + dir + "/w.h5' --scales 10 --scale-min 2x --scale-max 20x --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Analysis a = load(dir + "/w.h5");
  // Least-squares amplitudes of both waves on the interior (a border of 0.2 avoids the
  // patch's edges), level by level.
  auto amplitudes = [&](size_t l) {
    std::vector<double> level(3 * a.n);
    for (size_t i = 0; i < a.n; ++i) {
      const auto q = a.level(i, l);
      std::copy(q.begin(), q.end(), &level[3 * i]);
    }
    return test::waveAmplitudes(level, 0.06, 0.4, 0.2, 0.8);
  };
  const auto input = amplitudes(a.L);
  EXPECT_NEAR(input[0], 0.004, 2e-4);
  EXPECT_NEAR(input[1], 0.02, 1e-3);
  size_t coarser = 0;
  for (size_t l = 0; l < a.L; ++l) {
    const auto amp = amplitudes(l);
    // Measured 2026-12-12 (lambda1 = 0.06, lambda2 = 0.4): the fine wave keeps 20% of its
    // amplitude at t = 1.03 lambda1, 7.5% at 1.33 lambda1, 1.8% at 1.7 lambda1; the coarse one
    // keeps 92% at t = 0.43 lambda2. The relation tested: the fine wave is gone (< 10%) from
    // the levels with t >= 1.3 lambda1, and the coarse wave survives (> 80%) up to
    // t = 0.45 lambda2.
    if (a.t[l] >= 1.3 * 0.06) {
      ++coarser;
      EXPECT_LT(amp[0], 0.1 * input[0]) << "level " << l;
    }
    if (a.t[l] <= 0.45 * 0.4) {
      EXPECT_GT(amp[1], 0.8 * input[1]) << "level " << l;
    }
    if (a.t[l] <= 0.5 * 0.06) {
      EXPECT_GT(amp[0], 0.85 * input[0]) << "fine levels keep the fine wave, level " << l;
    }
  }
  EXPECT_GE(coarser, 2u);
}

TEST(Analyze, TilesAndThreadsDoNotChangeABit) {
  const auto dir = test::tempDir("analyze");
  synth::ShapeParams p;
  p.shape = "bumpy-sphere";
  p.points = 5000;
  p.sampling = synth::Sampling::Jittered;
  p.noise = 0.002;
  const std::string in = makeScan(dir, "b.ply", p);
  const std::string args = " --scales 5 --scale-max 6x --quiet";
  ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + dir + "/ref.h5'" + args + " --threads 1").exitCode, 0);
  const Analysis ref = load(dir + "/ref.h5");
  for (const char* tiles : {"300", "1200", "4000"})
    for (const char* threads : {"1", "2"}) {
      const std::string out = dir + "/t" + tiles + "_" + threads + ".h5";
      const auto r = test::runMscale("analyze '" + in + "' -o '" + out + "'" + args + " --tile-points " + tiles + " --threads " + threads);
      ASSERT_EQ(r.exitCode, 0) << r.err;
      const Analysis a = load(out);
      EXPECT_EQ(a.base, ref.base) << tiles << " " << threads;
      EXPECT_EQ(0, std::memcmp(a.disp.data(), ref.disp.data(), 4 * a.disp.size())) << tiles << " " << threads;
      EXPECT_EQ(0, std::memcmp(a.kappa.data(), ref.kappa.data(), 4 * a.kappa.size()));
      EXPECT_EQ(0, std::memcmp(a.nu.data(), ref.nu.data(), 4 * a.nu.size()));
      EXPECT_EQ(0, std::memcmp(a.beta.data(), ref.beta.data(), 4 * a.beta.size()));
      EXPECT_EQ(a.status, ref.status);
    }
}

TEST(Analyze, ExportLevelsAndFieldsConfigAndErrors) {
  const auto dir = test::tempDir("analyze");
  synth::ShapeParams p;
  p.shape = "sphere";
  p.points = 3000;
  const std::string in = makeScan(dir, "s.ply", p);
  // The shipped configuration, with a flag overriding the number of scales.
  const std::string cfg = std::string(MSCALE_SOURCE_DIR) + "/configs/analyze.toml";
  auto r = test::runMscale("analyze '" + in + "' -o '" + dir + "/a.h5' --config '" + cfg + "' --scales 4 --scale-max 6x --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Analysis a = load(dir + "/a.h5");
  EXPECT_EQ(a.L, 4u);
  EXPECT_NE(io::StoreReader(dir + "/a.h5").stringAttribute("/", "config").find("h_v = 0.2"), std::string::npos);
  // The stored effective configuration is itself a valid --config, giving the same scales.
  test::writeText(dir + "/effective.toml", io::StoreReader(dir + "/a.h5").stringAttribute("/", "config"));
  r = test::runMscale("analyze '" + in + "' -o '" + dir + "/again.h5' --config '" + dir + "/effective.toml' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(load(dir + "/again.h5").t, a.t);
  r = test::runMscale("export '" + dir + "/a.h5' -o '" + dir + "/l0.ply' --field level,kappa,beta --scale 0");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = test::runMscale("info --json '" + dir + "/l0.ply'");
  char t0[32];  // fields are named by their scale's value (t_0), not its index
  std::snprintf(t0, sizeof t0, "%.4g", a.t[0]);
  EXPECT_NE(r.out.find("\"attributes\": [\"kappa_t" + std::string(t0) + "\", \"beta_t" + t0 + "\"]"), std::string::npos)
      << r.out;
  r = test::runMscale("export '" + dir + "/a.h5' -o '" + dir + "/x.ply' --field kappa");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("give --scale"), std::string::npos) << r.err;
  r = test::runMscale("analyze '" + in + "' -o '" + dir + "/b.h5' --scale-min 10x --scale-max 5x");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_FALSE(test::fileExists(dir + "/b.h5"));
  r = test::runMscale("analyze '" + in + "' -o '" + dir + "/b.ply'");
  EXPECT_EQ(r.exitCode, 2);
}

TEST(Analyze, InputsWithoutNormalsGetThemFirst) {
  const auto dir = test::tempDir("analyze");
  test::writeText(dir + "/g.xyz", [] {
    std::string s;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) s += std::to_string(x * 0.025) + " " + std::to_string(y * 0.025) + " 0.5\n";
    return s;
  }());
  const auto r = test::runMscale("analyze '" + dir + "/g.xyz' -o '" + dir + "/g.h5' --scales 3 --scale-max 5x");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("normals estimated first"), std::string::npos) << r.err;
  const Analysis a = load(dir + "/g.h5");
  for (float k : a.kappa) EXPECT_NEAR(k, 0.0f, 1e-4f);
  EXPECT_FALSE(test::fileExists(dir + "/g.h5.normals.ply"));
}

TEST(Analyze, RealTerrestrialScanCropRunsWithoutNan) {
  MSCALE_REQUIRE_DATA(las, "scans/lone-star.las");
  const auto dir = test::tempDir("analyze");
  // A 2.5 m x 2.5 m crop around the scan's centre keeps the test fast (measured 2026-12-12:
  // 10,305 points, 238 of 82,440 fits undefined; the 4 m crop: 556 of 161,664, 0.34%).
  const PointSet all = io::readScan(las);
  const Bounds3 b = all.bounds();
  const auto c = b.center();
  PointSet crop;
  for (size_t i = 0; i < all.size(); ++i) {
    const double* p = all.position(i);
    if (std::fabs(p[0] - c[0]) < 1.25 && std::fabs(p[1] - c[1]) < 1.25) crop.positions.insert(crop.positions.end(), p, p + 3);
  }
  ASSERT_GT(crop.size(), 1000u);
  io::writeScan(dir + "/crop.ply", crop);
  const auto r = test::runMscale("analyze '" + dir + "/crop.ply' -o '" + dir + "/c.h5' --scales 8 --threads 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find(" 0 non-finite"), std::string::npos) << r.err;
  const Analysis a = load(dir + "/c.h5");
  size_t undefined = 0;
  for (size_t i = 0; i < a.n * a.L; ++i) {
    if ((a.status[i] & 3) == 2) {
      ++undefined;
      continue;
    }
    ASSERT_TRUE(std::isfinite(a.kappa[i]) && std::isfinite(a.nu[i]) && std::isfinite(a.beta[i])) << i;
  }
  for (double v : a.base) ASSERT_TRUE(std::isfinite(v));
  for (float v : a.disp) ASSERT_TRUE(std::isfinite(v));
  std::printf("lone-star crop: %zu points, %zu of %zu fits undefined\n", a.n, undefined, a.n * a.L);
  EXPECT_LT(undefined, a.n * a.L / 100);
}

TEST(Analyze, SubsampledProjectionsAgainstTheExactProcedure) {
  // The opt-in coarse-scale speed-up (projection_min_neighbours) changes results; this is its error.
  const auto dir = test::tempDir("analyze");
  const synth::ShapeParams p = twoWaves(synth::Sampling::Jittered);
  const std::string in = makeScan(dir, "w.ply", p);
  const std::string args = " --scales 8 --scale-min 2x --scale-max 30x --quiet";
  test::writeText(dir + "/fast.toml", "[analyze]\nprojection_min_neighbours = 256\n");
  ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + dir + "/sub.h5' --config '" + dir + "/fast.toml'" + args).exitCode, 0);
  ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + dir + "/exact.h5' --exact" + args).exitCode, 0);
  const Analysis s = load(dir + "/sub.h5"), e = load(dir + "/exact.h5");
  double worst = 0, mean = 0;
  size_t count = 0, interiorWorstLevel = 0;
  double interiorWorst = 0;
  for (size_t i = 0; i < s.n; ++i) {
    const bool interior = e.pos[3 * i] > 0.25 && e.pos[3 * i] < 0.75 && e.pos[3 * i + 1] > 0.25 && e.pos[3 * i + 1] < 0.75;
    for (size_t l = 0; l < s.L; ++l) {
      const auto a = s.level(i, l), b = e.level(i, l);
      const double d = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) / s.t[l];
      worst = std::max(worst, d);
      mean += d;
      ++count;
      if (interior && d > interiorWorst) interiorWorst = d, interiorWorstLevel = l;
    }
  }
  mean /= double(count);
  std::printf("subsampled vs exact: mean %.3g t, worst %.3g t, interior worst %.3g t (level %zu)\n", mean, worst,
              interiorWorst, interiorWorstLevel);
  // Measured 2026-12-12 (8 scales, 2x-30x, 14,400 jittered points): mean 7.0e-4 t, worst
  // 1.75e-2 t (at the patch border), interior worst 8.0e-3 t.
  EXPECT_LT(mean, 5e-3);
  EXPECT_LT(interiorWorst, 2e-2);
}

TEST(Analyze, SubsampledRunsAreBitwiseIndependentOfTiles) {
  const auto dir = test::tempDir("analyze");
  synth::ShapeParams p;
  p.shape = "bumpy-sphere";
  p.points = 6000;
  p.sampling = synth::Sampling::Jittered;
  const std::string in = makeScan(dir, "b.ply", p);
  test::writeText(dir + "/fast.toml", "[analyze]\nprojection_min_neighbours = 256\n");
  const std::string args = " --scales 4 --scale-max 30x --quiet --config '" + dir + "/fast.toml'";  // coarse scales use subsamples
  ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + dir + "/ref.h5'" + args + " --threads 1").exitCode, 0);
  ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + dir + "/t.h5'" + args + " --tile-points 700 --threads 2").exitCode, 0);
  const Analysis a = load(dir + "/ref.h5"), b = load(dir + "/t.h5");
  EXPECT_EQ(a.base, b.base);
  EXPECT_EQ(0, std::memcmp(a.disp.data(), b.disp.data(), 4 * a.disp.size()));
  EXPECT_EQ(a.status, b.status);
}

TEST(Analyze, PlaneWavesVariationTransitionsSitAtTheWavelengths) {
  const auto dir = test::tempDir("analyze");
  const synth::ShapeParams p = twoWaves();
  const std::string in = makeScan(dir, "w.ply", p);
  const auto r = test::runMscale("analyze '" + in + "' -o '" + dir + "/w.h5' --scales 20 --scale-min 2x --scale-max 0.3 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Analysis a = load(dir + "/w.h5");
  // Median nu over the interior, per scale (increasing t).
  std::vector<double> med(a.L), t(a.L);
  for (size_t l = 0; l < a.L; ++l) {
    std::vector<double> v;
    for (size_t i = 0; i < a.n; ++i) {
      const double x = a.pos[3 * i], y = a.pos[3 * i + 1];
      if (x > 0.3 && x < 0.7 && y > 0.3 && y < 0.7) v.push_back(a.nu[i * a.L + l]);
    }
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    med[a.L - 1 - l] = v[v.size() / 2];
    t[a.L - 1 - l] = a.t[l];
  }
  // Measured 2026-12-12 (median nu over the interior): it rises to a peak of 0.435 at
  // t = 0.82 lambda1 (0.404 at 0.95 lambda1), falls to 0.0084 at 2.0 lambda1 once the fine wave is
  // smoothed away, and rises again from t = 0.3 lambda2 (0.018) to 0.20 at 0.75 lambda2 as the
  // coarse wave starts to be smoothed. The relation tested: the fine transition peaks within
  // [0.7, 1.1] lambda1; nu drops more than 10x after it; the coarse transition starts below
  // lambda2 and is rising at 0.75 lambda2.
  size_t peak = 0, trough = 0;
  for (size_t i = 0; i < a.L; ++i) {
    if (t[i] >= 0.3 * 0.06 && t[i] <= 1.5 * 0.06 && med[i] > med[peak]) peak = i;
  }
  EXPECT_GE(t[peak], 0.7 * 0.06);
  EXPECT_LE(t[peak], 1.1 * 0.06);
  double lowAfter = INFINITY;
  for (size_t i = peak; i < a.L; ++i)
    if (t[i] >= 1.2 * 0.06 && t[i] <= 2.5 * 0.06 && med[i] < lowAfter) lowAfter = med[i], trough = i;
  EXPECT_LT(lowAfter, 0.1 * med[peak]);
  EXPECT_GT(med[a.L - 1], 10 * lowAfter) << "the coarse wave's transition is under way at 0.75 lambda2";
  EXPECT_GT(med[a.L - 1], med[a.L - 3]) << "and rising";
  EXPECT_GT(trough, peak);
}

TEST(Analyze, SigintAndSigtermStopWithinASecondAndResumeToTheSameBits) {
  // A signal stops a streamed run within one range of points: exit 128 + signal, the message
  // says how to continue, no output under the final name, and --resume completes to the bits
  // of an uninterrupted run.
  const auto dir = test::tempDir("analyze");
  synth::ShapeParams p;
  p.shape = "bumpy-sphere";
  p.points = 80000;
  p.sampling = synth::Sampling::Jittered;
  const std::string in = makeScan(dir, "b.ply", p);
  const std::string args = " --scales 10 --quiet --tile-points 2000 --threads 1";
  ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + dir + "/full.h5'" + args).exitCode, 0);
  const Analysis ref = load(dir + "/full.h5");
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = dir + "/part" + std::to_string(sig) + ".h5", err = out + ".err";
    const auto run = test::signalOnceJournaled({"analyze", in, "-o", out, "--scales", "10", "--quiet", "--tile-points",
                                                "2000", "--threads", "1"},
                                               out + ".work/journal", 1, sig, err);  // once a tile is journaled
    ASSERT_TRUE(run.sent) << "the run finished before the signal";
    ASSERT_TRUE(WIFEXITED(run.status)) << "the signal must be handled, not kill the process";
    EXPECT_EQ(WEXITSTATUS(run.status), 128 + sig);
    EXPECT_LT(run.secondsToExit, 1.0);
    const std::string message = test::readText(err);
    EXPECT_NE(message.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos) << message;
    EXPECT_NE(message.find("--resume"), std::string::npos) << message;
    EXPECT_FALSE(test::fileExists(out));
    const auto r = test::runMscale("analyze '" + in + "' -o '" + out + "'" + args + " --resume");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Analysis got = load(out);
    EXPECT_EQ(got.base, ref.base);
    ASSERT_EQ(got.disp.size(), ref.disp.size());
    EXPECT_EQ(0, std::memcmp(got.disp.data(), ref.disp.data(), 4 * got.disp.size()));
    EXPECT_EQ(got.status, ref.status);
  }
}
