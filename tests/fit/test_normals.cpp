// Normals: accuracy against exact normals, consistent outward orientation across tiles,
// bitwise equality of streamed and in-core runs, resume after SIGKILL, UTM precision.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "mscale/fit/normals.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/spatial/spacing.h"
#include "mscale/synth/shapes.h"
#include "support/test_support.h"

using namespace mscale;

namespace {

std::string makeScan(const std::string& dir, const std::string& name, const synth::ShapeParams& p) {
  const std::string path = dir + "/" + name;
  synth::writeSynthetic(RunContext(), p, path);
  return path;
}

synth::ShapeParams shape(const std::string& s, uint64_t n) {
  synth::ShapeParams p;
  p.shape = s;
  p.points = n;
  return p;
}

struct Normals {
  std::vector<float> n;
  std::vector<uint8_t> status;
};

Normals readNormals(const std::string& h5) {
  io::StoreReader r(h5);
  EXPECT_EQ(r.intAttribute("/", "complete"), 1);
  return {r.readFloat("/points/normal"), r.readUInt8("/points/normal_status")};
}

/// Angle between two unit vectors by atan2(|a x b|, a . b): acos of a dot product of float
/// vectors near 1 would turn their 1e-7 length error into 3e-4 rad.
double angleRad(const float* a, const float* b) {
  const double c[3] = {double(a[1]) * b[2] - double(a[2]) * b[1], double(a[2]) * b[0] - double(a[0]) * b[2],
                       double(a[0]) * b[1] - double(a[1]) * b[0]};
  const double d = double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2];
  return std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), d);
}
/// Unoriented angle in degrees.
double angleDeg(const float* a, const float* b) {
  const double r = angleRad(a, b);
  return std::min(r, M_PI - r) * 180 / M_PI;
}

}  // namespace

TEST(Normals, SphereWithinOneDegreeAndAllOutwardAcrossTiles) {
  const auto dir = test::tempDir("normals");
  const std::string in = makeScan(dir, "s.ply", shape("sphere", 60000));
  const auto r = test::runMscale("normals '" + in + "' -o '" + dir + "/o.h5' --recompute --tile-points 3000 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const PointSet truth = io::readScan(in);
  const Normals got = readNormals(dir + "/o.h5");
  double worst = 0;
  size_t inward = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, angleDeg(&got.n[3 * i], truth.normal(i)));
    const double* p = truth.position(i);
    if (p[0] * got.n[3 * i] + p[1] * got.n[3 * i + 1] + p[2] * got.n[3 * i + 2] <= 0) ++inward;
    EXPECT_EQ(got.status[i], 0);
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_EQ(inward, 0u);
}

TEST(Normals, TorusOutwardAndNoisySphereAccuracy) {
  const auto dir = test::tempDir("normals");
  synth::ShapeParams t = shape("torus", 80000);
  const std::string in = makeScan(dir, "t.ply", t);
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/t.h5' --recompute --tile-points 5000 --quiet").exitCode, 0);
  const PointSet truth = io::readScan(in);
  const Normals got = readNormals(dir + "/t.h5");
  size_t flipped = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += double(got.n[3 * i + size_t(k)]) * truth.normal(i)[k];
    if (d <= 0) ++flipped;
  }
  EXPECT_EQ(flipped, 0u);
  // Noise of 0.2% of the radius: mean error stays small.
  synth::ShapeParams s = shape("sphere", 50000);
  s.noise = 0.002;
  s.sampling = synth::Sampling::Jittered;
  const std::string ns = makeScan(dir, "n.ply", s);
  ASSERT_EQ(test::runMscale("normals '" + ns + "' -o '" + dir + "/n.h5' --recompute --k 24 --quiet").exitCode, 0);
  const PointSet nt = io::readScan(ns);
  const Normals ng = readNormals(dir + "/n.h5");
  double sum = 0;
  for (size_t i = 0; i < nt.size(); ++i) sum += angleDeg(&ng.n[3 * i], nt.normal(i));
  EXPECT_LT(sum / double(nt.size()), 5.0);
}

TEST(Normals, StreamedRunsEqualTheInCoreRunBitwise) {
  const auto dir = test::tempDir("normals");
  synth::ShapeParams p = shape("bumpy-sphere", 40000);
  p.sampling = synth::Sampling::Jittered;
  p.noise = 0.001;
  const std::string in = makeScan(dir, "b.ply", p);
  // In core: the library call on the whole cloud.
  PointSet pts = io::readScan(in);
  spatial::SpacingSampler sampler;
  sampler.add(pts.positions.data(), pts.size());
  fit::NormalParams np;
  const auto ref = fit::estimateNormals(RunContext(), pts, np, sampler.spacing(), pts.bounds());
  for (const char* tiles : {"1500", "6000", "25000"})
    for (const char* threads : {"1", "2"}) {
      const std::string out = dir + "/o_" + tiles + "_" + threads + ".h5";
      const auto r = test::runMscale("normals '" + in + "' -o '" + out + "' --recompute --quiet --tile-points " + tiles +
                                     " --threads " + threads);
      ASSERT_EQ(r.exitCode, 0) << r.err;
      const Normals got = readNormals(out);
      ASSERT_EQ(got.n.size(), ref.normals.size());
      EXPECT_EQ(0, std::memcmp(got.n.data(), ref.normals.data(), 4 * got.n.size())) << tiles << " " << threads;
      EXPECT_EQ(got.status, ref.status);
    }
}

TEST(Normals, ResumeAfterSigkillEqualsAnUninterruptedRun) {
  const auto dir = test::tempDir("normals");
  const std::string in = makeScan(dir, "s.ply", shape("sphere", 400000));
  const std::string args = " --recompute --quiet --tile-points 4000 --threads 1";
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/full.h5'" + args).exitCode, 0);
  const std::string out = dir + "/part.h5";
  // Kill it once a few tiles are journaled.
  const auto run = test::signalOnceJournaled({"normals", in, "-o", out, "--recompute", "--quiet", "--tile-points", "4000",
                                              "--threads", "1"},
                                             out + ".work/journal", 5, SIGKILL);
  ASSERT_TRUE(run.sent) << "the run finished before it could be killed";
  ASSERT_TRUE(WIFSIGNALED(run.status));
  EXPECT_FALSE(test::fileExists(out)) << "a killed run must not leave a complete-looking output";
  const auto r = test::runMscale("normals '" + in + "' -o '" + out + "'" + " --recompute --tile-points 4000 --threads 1 --resume");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("resumed"), std::string::npos) << r.err;
  const Normals a = readNormals(dir + "/full.h5"), b = readNormals(out);
  ASSERT_EQ(a.n.size(), b.n.size());
  EXPECT_EQ(0, std::memcmp(a.n.data(), b.n.data(), 4 * a.n.size()));
  EXPECT_EQ(a.status, b.status);
  EXPECT_FALSE(test::fileExists(out + ".work"));
}

TEST(Normals, UtmTranslationGivesTheSameNormals) {
  const auto dir = test::tempDir("normals");
  synth::ShapeParams p = shape("plane-waves", 40000);
  p.sampling = synth::Sampling::Jittered;
  // Coordinates on a 2^-24 grid stay exact when translated by (5e6, 5e6, 100) (the ulp of
  // 5e6 is 2^-30), so the differences p - q the kernels work on are the same numbers: the
  // normals must be the same bits, which only holds if no step uses global coordinates.
  PointSet a, b;
  for (uint64_t i = 0; i < p.points; ++i) {
    const auto s = synth::sampleAt(p, i);
    for (int k = 0; k < 3; ++k) {
      const double q = std::ldexp(std::nearbyint(std::ldexp(s.p[k], 24)), -24);
      a.positions.push_back(q);
      b.positions.push_back(q + (k == 2 ? 100.0 : 5e6));
    }
  }
  io::writeScan(dir + "/a.ply", a);
  io::writeScan(dir + "/b.ply", b);
  ASSERT_EQ(test::runMscale("normals '" + dir + "/a.ply' -o '" + dir + "/a.h5' --tile-points 7000 --quiet").exitCode, 0);
  ASSERT_EQ(test::runMscale("normals '" + dir + "/b.ply' -o '" + dir + "/b.h5' --tile-points 7000 --quiet").exitCode, 0);
  const Normals na = readNormals(dir + "/a.h5"), nb = readNormals(dir + "/b.h5");
  ASSERT_EQ(na.n.size(), nb.n.size());
  EXPECT_EQ(0, std::memcmp(na.n.data(), nb.n.data(), 4 * na.n.size()));
  EXPECT_EQ(na.status, nb.status);
  // Unquantized, the translation itself rounds coordinates by up to 4.7e-10 (1e-7 of the
  // spacing); in double the normals then move by about 6e-9 rad (measured 2026-12-12), and
  // the float normals agree to their rounding.
  const std::string c = makeScan(dir, "c.ply", p);
  p.offset = {5e6, 5e6, 100};
  const std::string d = makeScan(dir, "d.ply", p);
  ASSERT_EQ(test::runMscale("normals '" + c + "' -o '" + dir + "/c.h5' --recompute --quiet").exitCode, 0);
  ASSERT_EQ(test::runMscale("normals '" + d + "' -o '" + dir + "/d.h5' --recompute --quiet").exitCode, 0);
  const Normals nc = readNormals(dir + "/c.h5"), nd = readNormals(dir + "/d.h5");
  double worst = 0, sum = 0;
  for (size_t i = 0; i < nc.n.size() / 3; ++i) {
    const double ang = angleRad(&nc.n[3 * i], &nd.n[3 * i]);  // orientation must agree too
    worst = std::max(worst, ang);
    sum += ang;
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(sum / double(nc.n.size() / 3), 1e-7);
}

TEST(Normals, ViewpointKeepAndStatus) {
  const auto dir = test::tempDir("normals");
  const std::string in = makeScan(dir, "p.ply", shape("plane-waves", 10000));
  // Toward a viewpoint below the plane: every normal points down.
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/v.h5' --recompute --viewpoint 0.5,0.5,-10 --quiet").exitCode, 0);
  const Normals v = readNormals(dir + "/v.h5");
  for (size_t i = 0; i < v.n.size() / 3; ++i) ASSERT_LT(v.n[3 * i + 2], 0) << i;
  // Without --recompute the input's exact normals are kept bit for bit.
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/k.h5' --quiet").exitCode, 0);
  const Normals k = readNormals(dir + "/k.h5");
  const PointSet truth = io::readScan(in);
  EXPECT_EQ(k.n, truth.normals);
  // Isolated points far from the rest: fewer than 3 neighbours within the support.
  test::writeText(dir + "/iso.xyz", "0 0 0\n0.01 0 0\n0 0.01 0\n0.01 0.01 0.001\n0.005 0.005 0\n0.02 0 0\n0 0.02 0\n0.02 0.02 0\n100 100 100\n");
  const auto r = test::runMscale("normals '" + dir + "/iso.xyz' -o '" + dir + "/i.ply' --k 6 --max-radius 0.1 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const PointSet ip = io::readScan(dir + "/i.ply");
  ASSERT_EQ(ip.size(), 9u);
  const Attribute* st = ip.attribute("normal_status");
  ASSERT_NE(st, nullptr);
  EXPECT_EQ(st->values[8], 2.0);  // undefined
  EXPECT_EQ(st->values[0], 0.0);  // 6 neighbours found
  EXPECT_NEAR(std::fabs(ip.normals[2]), 1.0, 0.05);
}

// Points on a line have no normal, also when float storage moved them off it by an ulp (a
// newcomer's collinear.ply: 39 of 100 normals were "stable", pointing anywhere).
TEST(Normals, CollinearPointsInFloatHaveNoNormal) {
  const auto dir = test::tempDir("normals");
  std::string text = "ply\nformat ascii 1.0\nelement vertex 100\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (int i = 0; i < 100; ++i) text += std::to_string(0.01 * i) + " " + std::to_string(0.02 * i) + " " + std::to_string(0.03 * i) + "\n";
  test::writeText(dir + "/line.ply", text);
  const auto r = test::runMscale("normals '" + dir + "/line.ply' -o '" + dir + "/line.h5' --recompute");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("0 stable, 0 unstable, 100 undefined"), std::string::npos) << r.err;
}

TEST(Normals, RealScansRunWithoutNan) {
  MSCALE_REQUIRE_DATA(las, "scans/lone-star.las");
  const auto dir = test::tempDir("normals");
  const auto r = test::runMscale("normals '" + las + "' -o '" + dir + "/l.h5' --threads 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Normals n = readNormals(dir + "/l.h5");
  ASSERT_EQ(n.status.size(), 518862u);
  size_t undefined = 0;
  for (size_t i = 0; i < n.status.size(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(n.n[3 * i + size_t(k)]));
    if (n.status[i] == 2) ++undefined;
  }
  // Measured 2026-12-12: a terrestrial scan's far, sparse points lack neighbours within
  // 10 x spacing; keep the count within a generous bound of what was measured.
  EXPECT_LT(undefined, n.status.size() / 20);
  MSCALE_REQUIRE_DATA(kinect, "scans/office1_kinect.pcd");
  const auto k = test::runMscale("normals '" + kinect + "' -o '" + dir + "/k.h5' --threads 2");
  ASSERT_EQ(k.exitCode, 0) << k.err;
  EXPECT_NE(k.err.find("orientation viewpoint"), std::string::npos) << k.err;
  const Normals kn = readNormals(dir + "/k.h5");
  const PointSet kp = io::readScan(kinect);
  size_t away = 0;
  for (size_t i = 0; i < kp.size(); ++i) {
    const double* p = kp.position(i);
    if (p[0] * kn.n[3 * i] + p[1] * kn.n[3 * i + 1] + p[2] * kn.n[3 * i + 2] > 0) ++away;
  }
  EXPECT_EQ(away, 0u) << "Kinect normals face the sensor at the origin";
}

TEST(Normals, ConfigFileFlagsOverrideAndEffectiveConfigIsStored) {
  const auto dir = test::tempDir("normals");
  const std::string in = makeScan(dir, "p.ply", shape("sphere", 5000));
  test::writeText(dir + "/c.toml", "[normals]\nk = 8\norient_cell = 0\n");
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/a.h5' --recompute --quiet --config '" + dir + "/c.toml'").exitCode, 0);
  io::StoreReader a(dir + "/a.h5");
  EXPECT_NE(a.stringAttribute("/", "config").find("k = 8\n"), std::string::npos);
  EXPECT_NE(a.stringAttribute("/", "command").find("--config"), std::string::npos);
  EXPECT_EQ(a.stringAttribute("/", "format"), "mscale");
  EXPECT_EQ(a.intAttribute("/", "point_count"), 5000);
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/b.h5' --recompute --quiet --k 12 --config '" + dir + "/c.toml'").exitCode, 0);
  EXPECT_NE(io::StoreReader(dir + "/b.h5").stringAttribute("/", "config").find("k = 12\n"), std::string::npos);
  // The shipped defaults file is valid and gives the same result as no file.
  const std::string shipped = std::string(MSCALE_SOURCE_DIR) + "/configs/normals.toml";
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/d.h5' --recompute --quiet --config '" + shipped + "'").exitCode, 0);
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/e.h5' --recompute --quiet").exitCode, 0);
  EXPECT_EQ(readNormals(dir + "/d.h5").n, readNormals(dir + "/e.h5").n);
  // The stored effective configuration is itself a valid --config.
  test::writeText(dir + "/eff.toml", io::StoreReader(dir + "/a.h5").stringAttribute("/", "config"));
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/f.h5' --recompute --quiet --config '" + dir + "/eff.toml'").exitCode, 0);
  EXPECT_EQ(readNormals(dir + "/f.h5").n, readNormals(dir + "/a.h5").n);
  test::writeText(dir + "/bad.toml", "[normals]\nkk = 3\n");
  const auto r = test::runMscale("normals '" + in + "' -o '" + dir + "/x.h5' --config '" + dir + "/bad.toml'");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("unknown key 'kk'"), std::string::npos) << r.err;
}

TEST(Normals, ExportToPlyAndInfoJson) {
  const auto dir = test::tempDir("normals");
  const std::string in = makeScan(dir, "s.ply", shape("torus", 3000));
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/n.h5' --recompute --quiet").exitCode, 0);
  auto r = test::runMscale("export '" + dir + "/n.h5' -o '" + dir + "/e.ply' --field normal,normal_status");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const PointSet e = io::readScan(dir + "/e.ply");
  const Normals n = readNormals(dir + "/n.h5");
  EXPECT_EQ(e.normals, n.n);
  ASSERT_NE(e.attribute("normal_status"), nullptr);
  EXPECT_EQ(e.positions, io::readScan(in).positions);
  r = test::runMscale("export '" + dir + "/n.h5' -o '" + dir + "/x.ply' --field bogus");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(dir + "/n.h5"), std::string::npos) << r.err;
  EXPECT_FALSE(test::fileExists(dir + "/x.ply"));
  r = test::runMscale("info --json '" + dir + "/e.ply'");
  ASSERT_EQ(r.exitCode, 0);
  for (const char* key : {"\"format\": \"ply\"", "\"points\": 3000", "\"faces\": 0", "\"bounds\": [[", "\"attributes\": [\"normal_status\"]",
                          "\"has_normals\": true", "\"nan_dropped\": 0", "\"spacing\": "})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
}

namespace {
/// The number after "KEY = " in a TOML text; NaN when absent.
double tomlNumber(const std::string& text, const std::string& key) {
  const size_t at = text.find(key + " = ");
  return at == std::string::npos ? NAN : std::strtod(text.c_str() + at + key.size() + 3, nullptr);
}
}  // namespace

TEST(Normals, KeepTheInputsAttributesAndFacesInPlyAndHdf5) {
  const auto dir = test::tempDir("normals");
  PointSet in = test::attributedSheet(40, 0.01);
  // An input attribute named like the one normals writes is replaced, not doubled.
  in.attributes.push_back({"normal_status", ScalarType::UInt16, std::vector<double>(in.size(), 9.0)});
  io::writeScan(dir + "/m.ply", in);
  auto r = test::runMscale("normals '" + dir + "/m.ply' -o '" + dir + "/n.ply' --tile-points 500 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::ScanHeader h;
  const PointSet out = io::readScan(dir + "/n.ply", &h);
  EXPECT_EQ(out.positions, in.positions);
  EXPECT_EQ(out.faces, in.faces);
  ASSERT_EQ(out.attributes.size(), in.attributes.size());
  EXPECT_EQ(out.attributes[0].name, "normal_status");
  EXPECT_EQ(out.attributes[0].type, ScalarType::UInt8);
  for (double s : out.attributes[0].values) EXPECT_LE(s, 2.0);
  for (size_t a = 0; a + 1 < in.attributes.size(); ++a) {
    const Attribute& got = out.attributes[a + 1];
    EXPECT_EQ(got.name, in.attributes[a].name);
    EXPECT_EQ(got.type, in.attributes[a].type) << got.name;
    EXPECT_EQ(got.values, in.attributes[a].values) << got.name;
  }
  bool command = false;
  for (const auto& c : h.comments) command = command || c.rfind("command: mscale normals ", 0) == 0;
  EXPECT_TRUE(command) << "the PLY header records the command";

  r = test::runMscale("normals '" + dir + "/m.ply' -o '" + dir + "/n.h5' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::StoreReader s(dir + "/n.h5");
  EXPECT_FALSE(s.has("/points/attributes/normal_status"));
  EXPECT_EQ(s.members("/points/attributes"),
            (std::vector<std::string>{"red", "green", "blue", "intensity", "classification", "confidence"}));
  EXPECT_EQ(s.type("/points/attributes/red"), io::H5Type::UInt8);
  EXPECT_EQ(s.type("/points/attributes/intensity"), io::H5Type::UInt16);
  EXPECT_EQ(s.type("/points/attributes/confidence"), io::H5Type::Float32);
  for (size_t a = 0; a + 1 < in.attributes.size(); ++a)
    EXPECT_EQ(s.readDouble("/points/attributes/" + in.attributes[a].name), in.attributes[a].values) << in.attributes[a].name;
  const auto f = s.readDouble("/mesh/faces");
  ASSERT_EQ(f.size(), 3 * in.faces.size());
  for (size_t i = 0; i < in.faces.size(); ++i)
    for (size_t k = 0; k < 3; ++k) EXPECT_EQ(f[3 * i + k], double(in.faces[i][k]));
}

TEST(Normals, TheConfigEchoGivesTheMaxRadiusActuallyUsed) {
  const auto dir = test::tempDir("normals");
  const std::string in = makeScan(dir, "p.ply", shape("sphere", 4000));
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/a.h5' --recompute --quiet").exitCode, 0);
  const std::string config = io::StoreReader(dir + "/a.h5").stringAttribute("/", "config");
  const double used = tomlNumber(config, "max_radius"), spacing = tomlNumber(config, "# spacing (estimated)");
  ASSERT_TRUE(spacing > 0) << config;
  EXPECT_NEAR(used, 10 * spacing, 1e-12 * used) << "0 = 10 x spacing, echoed as the value used:\n" << config;
  // Rerun with the echo and with that radius given: the same normals.
  test::writeText(dir + "/eff.toml", config);
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/b.h5' --recompute --quiet --config '" + dir + "/eff.toml'").exitCode, 0);
  EXPECT_EQ(readNormals(dir + "/b.h5").n, readNormals(dir + "/a.h5").n);
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/c.h5' --recompute --quiet --max-radius 0.05").exitCode, 0);
  EXPECT_EQ(tomlNumber(io::StoreReader(dir + "/c.h5").stringAttribute("/", "config"), "max_radius"), 0.05);
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + dir + "/d.h5' --recompute --quiet --radius 0.1").exitCode, 0);
  const std::string radius = io::StoreReader(dir + "/d.h5").stringAttribute("/", "config");
  EXPECT_EQ(tomlNumber(radius, "max_radius"), 0.0) << "radius mode uses no max_radius:\n" << radius;
  EXPECT_EQ(tomlNumber(radius, "radius"), 0.1);
}
