// What analyze, edit and export keep of their input and say about themselves: per-point
// attributes in their types, a mesh's faces, PLY header comments (command, gains, bands with t,
// region, each field's t), fields named by their scale's value.
#include <gtest/gtest.h>

#include <cstdio>

#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;

namespace {
bool hasComment(const io::ScanHeader& h, const std::string& text) {
  for (const auto& c : h.comments)
    if (c == text) return true;
  return false;
}

std::string allComments(const io::ScanHeader& h) {
  std::string s;
  for (const auto& c : h.comments) s += "  " + c + "\n";
  return s;
}

std::string g(const char* format, double v) {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

/// The input's attributes, in their types, with their values, somewhere in `out`. Values are
/// compared in the declared type: an ascii PLY's "0.850855" for a float property is read as
/// the double 0.850855, and is the float nearest it once written in binary.
void expectAttributesKept(const PointSet& in, const PointSet& out, const std::string& what) {
  for (const auto& a : in.attributes) {
    const Attribute* got = out.attribute(a.name);
    ASSERT_NE(got, nullptr) << what << " lost " << a.name;
    EXPECT_EQ(got->type, a.type) << what << ": " << a.name;
    std::vector<double> expected(a.values.size());
    unsigned char b[8];
    for (size_t i = 0; i < expected.size(); ++i) {
      storeScalar(b, a.type, a.values[i]);
      expected[i] = loadScalar(b, a.type, false);
    }
    EXPECT_EQ(got->values, expected) << what << ": " << a.name;
  }
}
}  // namespace

TEST(EditOutputs, AMeshKeepsItsFacesAndAttributesThroughAnalyzeEditAndExport) {
  const auto dir = test::tempDir("edit-outputs");
  const PointSet in = test::attributedSheet(40, 0.01);
  io::writeScan(dir + "/m.ply", in);
  auto r = test::runMscale("analyze '" + dir + "/m.ply' -o '" + dir + "/a.h5' --scales 6 --tile-points 400 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  {
    io::StoreReader a(dir + "/a.h5");
    std::vector<std::string> names;
    for (const auto& att : in.attributes) names.push_back(att.name);
    EXPECT_EQ(a.members("/points/attributes"), names);
    for (const auto& att : in.attributes) {
      EXPECT_EQ(io::scalarTypeOf(a.type("/points/attributes/" + att.name)), att.type) << att.name;
      EXPECT_EQ(a.readDouble("/points/attributes/" + att.name), att.values) << att.name;
    }
    // The normals analyze estimated first: their status is this run's, not an input attribute.
    EXPECT_TRUE(a.has("/points/normal_status"));
    EXPECT_EQ(a.readUInt8("/points/normal_status").size(), in.size());
    EXPECT_EQ(a.dims("/mesh/faces"), (std::vector<uint64_t>{in.faces.size(), 3}));
  }
  const std::vector<double> t = io::StoreReader(dir + "/a.h5").readDouble("/scales/t");
  ASSERT_EQ(t.size(), 6u);

  // A local edit by levels, written as PLY and HDF5.
  r = test::runMscale("edit '" + dir + "/a.h5' --levels 1,1,1,1,0,0.5 --roi sphere:0.2,0.2,0,0.1 --falloff 0.05 -o '" +
                      dir + "/e.ply' --h5 '" + dir + "/e.h5' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::ScanHeader h;
  const PointSet e = io::readScan(dir + "/e.ply", &h);
  EXPECT_EQ(e.faces, in.faces) << "an edited mesh is a mesh";
  expectAttributesKept(in, e, "edit PLY");
  ASSERT_NE(e.attribute("edit_weight"), nullptr);
  EXPECT_TRUE(hasComment(h, "gains: 1, 1, 1, 1, 0, 0.5")) << allComments(h);
  EXPECT_TRUE(hasComment(h, "band b5: gain 0.5, level 5 (t " + g("%.9g", t[5]) + ")")) << allComments(h);
  EXPECT_TRUE(hasComment(h, "roi: sphere:0.2,0.2,0,0.1")) << allComments(h);
  EXPECT_TRUE(hasComment(h, "falloff: 0.050000000000000003")) << allComments(h);
  EXPECT_TRUE(hasComment(h, "analysis: " + dir + "/a.h5 of " + dir + "/m.ply")) << allComments(h);
  bool command = false;
  for (const auto& c : h.comments) command = command || c.rfind("command: mscale edit ", 0) == 0;
  EXPECT_TRUE(command) << allComments(h);
  {
    io::StoreReader s(dir + "/e.h5");
    for (const auto& att : in.attributes) EXPECT_EQ(s.readDouble("/points/attributes/" + att.name), att.values) << att.name;
    EXPECT_EQ(s.dims("/mesh/faces"), (std::vector<uint64_t>{in.faces.size(), 3}));
    const std::string config = s.stringAttribute("/", "config");
    EXPECT_NE(config.find("gains = [1, 1, 1, 1, 0, 0.5]"), std::string::npos) << config;
    EXPECT_NE(config.find("roi = \"sphere:0.2,0.2,0,0.1\""), std::string::npos) << config;
  }

  // Export: fields named by their t, integer datasets integer, the input's attributes and faces.
  r = test::runMscale("export '" + dir + "/a.h5' -o '" + dir + "/x.ply' --field beta,status,level --scale 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const PointSet x = io::readScan(dir + "/x.ply", &h);
  const std::string suffix = "_t" + g("%.4g", t[2]);
  const Attribute* beta = x.attribute("beta" + suffix);
  ASSERT_NE(beta, nullptr) << "beta" << suffix << " missing";
  EXPECT_EQ(beta->type, ScalarType::Float32);
  const Attribute* status = x.attribute("status" + suffix);
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->type, ScalarType::UInt8);
  const auto stored = io::StoreReader(dir + "/a.h5").readDouble("/gls/status");
  for (size_t i = 0; i < in.size(); i += 97) EXPECT_EQ(status->values[i], stored[6 * i + 2]);
  expectAttributesKept(in, x, "export");
  EXPECT_EQ(x.faces, in.faces);
  EXPECT_TRUE(hasComment(h, "beta" + suffix + ": /pertinence/beta at t = " + g("%.17g", t[2]) +
                                ", scale index 2 of 6 (0 = coarsest)"))
      << allComments(h);
  bool level = false;
  for (const auto& c : h.comments) level = level || c.rfind("level: P^2 of P^0..P^6", 0) == 0;
  EXPECT_TRUE(level) << allComments(h);
}

TEST(EditOutputs, ACloudsColoursSurviveAndItStaysACloud) {
  const auto dir = test::tempDir("edit-outputs");
  PointSet in = test::attributedSheet(40, 0.01);
  in.faces.clear();
  io::writeScan(dir + "/c.ply", in);
  ASSERT_EQ(test::runMscale("normals '" + dir + "/c.ply' -o '" + dir + "/n.ply' --quiet").exitCode, 0);
  auto r = test::runMscale("analyze '" + dir + "/n.ply' -o '" + dir + "/a.h5' --scales 4 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(io::StoreReader(dir + "/a.h5").has("/mesh/faces"));
  // The input had normals: its normal_status (written by `normals`) is one of its attributes.
  EXPECT_TRUE(io::StoreReader(dir + "/a.h5").has("/points/attributes/normal_status"));
  r = test::runMscale("edit '" + dir + "/a.h5' --levels 1,1,0,0 -o '" + dir + "/e.ply' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::ScanHeader h;
  const PointSet e = io::readScan(dir + "/e.ply", &h);
  EXPECT_TRUE(e.faces.empty());
  EXPECT_EQ(h.faceRecords, 0u);
  expectAttributesKept(in, e, "edit PLY");
  EXPECT_TRUE(hasComment(h, "roi: the whole cloud")) << allComments(h);
}

TEST(EditOutputs, RealDataKinectColoursAndBunnyConfidenceAndFaces) {
  MSCALE_REQUIRE_DATA(kinect, "scans/office1_kinect.pcd");
  MSCALE_REQUIRE_DATA(bunny, "meshes/bun_zipper.ply");
  const auto dir = test::tempDir("edit-outputs-real");
  // The Kinect frame's colours through `normals` (its 52,744 NaN points dropped on both sides).
  auto r = test::runMscale("normals '" + kinect + "' -o '" + dir + "/k.ply' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const PointSet k = io::readScan(kinect), kn = io::readScan(dir + "/k.ply");
  ASSERT_EQ(kn.size(), 254456u);
  expectAttributesKept(k, kn, "normals of the Kinect frame");
  // The bunny's confidence and intensity, and its faces, through analyze and edit.
  r = test::runMscale("analyze '" + bunny + "' -o '" + dir + "/b.h5' --scales 4 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = test::runMscale("edit '" + dir + "/b.h5' --levels 1,1,1,0 -o '" + dir + "/b.ply' --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const PointSet b = io::readScan(bunny), e = io::readScan(dir + "/b.ply");
  ASSERT_EQ(b.attributes.size(), 2u);  // confidence, intensity
  expectAttributesKept(b, e, "edit of the bunny");
  EXPECT_EQ(e.faces, b.faces);
  EXPECT_EQ(e.faces.size(), 69451u);
}
