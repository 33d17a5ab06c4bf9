// The analysis of points in memory (what Python and C++ callers get): the CLI's bits, with and
// without normals, any tile size; saveAnalysis writes the store loadAnalysis and the CLI read.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mscale/core/bit_round.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/app/analysis_store.h"
#include "mscale/multiscale/analyze.h"
#include "mscale/synth/shapes.h"
#include "support/test_support.h"

using namespace mscale;

namespace {

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), sizeof(T) * a.size()) == 0);
}

void expectSameArrays(const multiscale::AnalysisArrays& a, const multiscale::AnalysisArrays& b, const std::string& what) {
  EXPECT_TRUE(sameBits(a.t, b.t)) << what;
  EXPECT_TRUE(sameBits(a.points.positions, b.points.positions)) << what;
  EXPECT_TRUE(sameBits(a.points.normals, b.points.normals)) << what;
  EXPECT_TRUE(sameBits(a.normalStatus, b.normalStatus)) << what;
  EXPECT_TRUE(sameBits(a.base, b.base)) << what;
  EXPECT_TRUE(sameBits(a.displacement, b.displacement)) << what;
  EXPECT_TRUE(sameBits(a.eta, b.eta)) << what;
  EXPECT_TRUE(sameBits(a.tau, b.tau)) << what;
  EXPECT_TRUE(sameBits(a.kappa, b.kappa)) << what;
  EXPECT_TRUE(sameBits(a.variation, b.variation)) << what;
  EXPECT_TRUE(sameBits(a.beta, b.beta)) << what;
  EXPECT_TRUE(sameBits(a.status, b.status)) << what;
}

multiscale::AnalyzeParams smallParams() {
  multiscale::AnalyzeParams p;
  p.scales = 5;
  p.scaleMax = {6, true};
  return p;
}

/// A jittered bumpy sphere of n points with noise, written to PATH (with its exact normals).
void writeBumpySphere(const std::string& path, uint64_t n) {
  synth::ShapeParams s;
  s.shape = "bumpy-sphere";
  s.points = n;
  s.sampling = synth::Sampling::Jittered;
  s.noise = 0.002;
  synth::writeSynthetic(RunContext(), s, path);
}

}  // namespace

TEST(AnalyzeMemory, EqualsTheCliBitwiseWithAndWithoutNormals) {
  const auto dir = test::tempDir("analyze-memory");
  writeBumpySphere(dir + "/b.ply", 4000);
  PointSet withNormals = io::readScan(dir + "/b.ply");
  PointSet bare = withNormals;
  bare.normals.clear();
  io::writeScan(dir + "/bare.ply", bare);
  for (const char* name : {"b", "bare"}) {
    const std::string in = dir + "/" + name + ".ply", out = dir + "/" + name + ".h5";
    ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + out + "' --scales 5 --scale-max 6x --quiet").exitCode, 0);
    const auto cli = app::loadAnalysis(out);
    const PointSet& points = std::string(name) == "b" ? withNormals : bare;
    for (uint64_t tilePoints : {0ull, 700ull}) {
      engine::EngineOptions e;
      e.tilePoints = tilePoints;
      e.workDir = dir + "/work";
      multiscale::AnalyzeReport rep;
      const auto mem = multiscale::analyzePoints(RunContext(), points, smallParams(), e, "the arrays", &rep);
      expectSameArrays(mem, cli, std::string(name) + " tile points " + std::to_string(tilePoints));
      EXPECT_EQ(rep.normalsEstimated, std::string(name) == "bare");
      EXPECT_FALSE(test::fileExists(e.workDir)) << "the scratch folder is removed";
    }
  }
}

TEST(AnalyzeMemory, SavedArraysAreTheStoreTheCliReads) {
  const auto dir = test::tempDir("analyze-memory");
  synth::ShapeParams s;
  s.shape = "plane-waves";
  s.points = 3000;
  PointSet points;
  for (uint64_t i = 0; i < s.points; ++i) {
    const auto x = synth::sampleAt(s, i);
    points.positions.insert(points.positions.end(), x.p, x.p + 3);
    points.normals.insert(points.normals.end(), x.n, x.n + 3);
  }
  points.attributes.push_back({"intensity", ScalarType::UInt16, std::vector<double>(s.points, 7.0)});
  engine::EngineOptions e;
  e.workDir = dir + "/work";
  const auto a = multiscale::analyzePoints(RunContext(), points, smallParams(), e);
  app::saveAnalysis(dir + "/a.h5", a, io::StoreInfo{"test", "", "memory", 0});
  const auto b = app::loadAnalysis(dir + "/a.h5");
  expectSameArrays(a, b, "saved and loaded");
  ASSERT_EQ(b.points.attributes.size(), 1u);
  EXPECT_EQ(b.points.attributes[0].type, ScalarType::UInt16);
  EXPECT_EQ(b.points.attributes[0].values, points.attributes[0].values);
  const auto r = test::runMscale("scales '" + dir + "/a.h5' --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(AnalyzeMemory, BadPointsAndResumeAreRefused) {
  PointSet p;
  p.positions = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
  engine::EngineOptions e;
  e.workDir = test::tempDir("analyze-memory") + "/work";
  try {
    multiscale::analyzePoints(RunContext(), p, smallParams(), e);
    FAIL() << "a NaN coordinate was accepted";
  } catch (const InputError& err) {
    EXPECT_STREQ(err.what(), "the arrays: point 2: NaN coordinate");
  }
  p.positions[7] = 1;
  e.resume = true;
  EXPECT_THROW(multiscale::analyzePoints(RunContext(), p, smallParams(), e), UsageError);
}

// The smaller store of AnalyzeParams::keepBits: every float32 field is the full run's value
// rounded by bitRound (so within 2^-(B+1) of it), the rest is the full run's bits, the identity
// edit still rebuilds the input, and the store says how it was rounded.
TEST(AnalyzeMemory, KeptBitsRoundEveryFloatFieldOfTheFullRun) {
  const auto dir = test::tempDir("analyze-memory");
  writeBumpySphere(dir + "/b.ply", 3000);
  const PointSet points = io::readScan(dir + "/b.ply");
  engine::EngineOptions e;
  e.workDir = dir + "/work";
  const auto full = multiscale::analyzePoints(RunContext(), points, smallParams(), e);
  multiscale::AnalyzeParams p = smallParams();
  p.keepBits = 10;
  const auto kept = multiscale::analyzePoints(RunContext(), points, p, e);
  EXPECT_EQ(kept.keepBits, 10);
  const std::vector<std::pair<const std::vector<float>*, const std::vector<float>*>> fields = {
      {&full.displacement, &kept.displacement}, {&full.eta, &kept.eta},           {&full.tau, &kept.tau},
      {&full.kappa, &kept.kappa},               {&full.variation, &kept.variation}, {&full.beta, &kept.beta}};
  size_t changed = 0;
  for (const auto& [a, b] : fields) {
    ASSERT_EQ(a->size(), b->size());
    for (size_t i = 0; i < a->size(); ++i) {
      const float want = bitRound((*a)[i], 10);
      if (std::isnan(want)) {
        ASSERT_TRUE(std::isnan((*b)[i])) << i;
        continue;
      }
      ASSERT_EQ(want, (*b)[i]) << i;
      ASSERT_LE(std::fabs(double((*b)[i]) - (*a)[i]), std::ldexp(std::fabs(double((*a)[i])), -11)) << i;
      changed += want != (*a)[i];
    }
  }
  EXPECT_GT(changed, 100000u) << "the rounding changed values";
  EXPECT_TRUE(sameBits(full.status, kept.status));
  EXPECT_TRUE(sameBits(full.points.positions, kept.points.positions));
  // P^0 + sum D^l is the input, as in the full store (P^0 is made from the rounded D^l).
  const size_t L = kept.levels();
  for (size_t i = 0; i < kept.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      double x = kept.base[3 * i + size_t(k)];
      for (size_t l = L; l-- > 0;) x += kept.displacement[3 * (i * L + l) + size_t(k)];
      ASSERT_NEAR(x, points.positions[3 * i + size_t(k)], 1e-12) << i;
    }
  // The CLI's --keep-bits gives the same arrays; the store records B on each rounded field.
  ASSERT_EQ(test::runMscale("analyze '" + dir + "/b.ply' -o '" + dir + "/k.h5' --scales 5 --scale-max 6x --keep-bits 10 --quiet")
                .exitCode,
            0);
  const auto cli = app::loadAnalysis(dir + "/k.h5");
  expectSameArrays(kept, cli, "--keep-bits 10");
  EXPECT_EQ(cli.keepBits, 10);
  io::StoreReader r(dir + "/k.h5");
  for (const char* name : {"/multiscale/displacement", "/gls/eta", "/gls/tau", "/gls/kappa", "/gls/variation", "/pertinence/beta"})
    EXPECT_EQ(r.intAttribute(name, kBitRoundAttribute), 10) << name;
  EXPECT_FALSE(r.hasAttribute("/multiscale/base", kBitRoundAttribute));
  EXPECT_NE(r.stringAttribute("/", "config").find("keep_bits = 10"), std::string::npos);
  app::saveAnalysis(dir + "/full.h5", full, io::StoreInfo{"test", "", "memory", 0});
  EXPECT_FALSE(io::StoreReader(dir + "/full.h5").hasAttribute("/gls/tau", kBitRoundAttribute));
  const auto bad = test::runMscale("analyze '" + dir + "/b.ply' -o '" + dir + "/x.h5' --keep-bits 23");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--keep-bits must be an integer in [0, 22]"), std::string::npos) << bad.err;
}
