// The analysis of points in memory (what Python and C++ callers get): the CLI's bits, with and
// without normals, any tile size; saveAnalysis writes the store loadAnalysis and the CLI read.
#include <gtest/gtest.h>

#include <cstring>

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

}  // namespace

TEST(AnalyzeMemory, EqualsTheCliBitwiseWithAndWithoutNormals) {
  const auto dir = test::tempDir("analyze-memory");
  synth::ShapeParams s;
  s.shape = "bumpy-sphere";
  s.points = 4000;
  s.sampling = synth::Sampling::Jittered;
  s.noise = 0.002;
  synth::writeSynthetic(RunContext(), s, dir + "/b.ply");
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
