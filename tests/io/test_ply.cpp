// PLY reader and writer: encodings, scalar types, property order, lists, strips, skipping.
#include <gtest/gtest.h>

#include <cstring>

#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;

namespace {

PointSet sampleCloud(size_t n, bool normals) {
  PointSet p;
  for (size_t i = 0; i < n; ++i) {
    p.positions.push_back(0.1 * double(i) + 1e-9);
    p.positions.push_back(-3.5 + double(i) / 7.0);
    p.positions.push_back(1e3 + double(i * i) / 3.0);
    if (normals) {
      p.normals.push_back(0.6f);
      p.normals.push_back(0.0f);
      p.normals.push_back(-0.8f);
    }
  }
  const ScalarType types[] = {ScalarType::Int8, ScalarType::UInt8, ScalarType::Int16, ScalarType::UInt16,
                              ScalarType::Int32, ScalarType::UInt32, ScalarType::Float32, ScalarType::Float64};
  for (ScalarType t : types) {
    Attribute a{std::string("a_") + plyTypeName(t), t, {}};
    for (size_t i = 0; i < n; ++i) a.values.push_back(t == ScalarType::Float32 ? double(float(i * 0.25 - 1)) : t == ScalarType::Float64 ? i * 0.1 - 1 : double(int(i % 100)));
    p.attributes.push_back(a);
  }
  return p;
}

void expectSame(const PointSet& a, const PointSet& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * 8));
  ASSERT_EQ(a.normals.size(), b.normals.size());
  if (!a.normals.empty()) { EXPECT_EQ(0, std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * 4)); }
  ASSERT_EQ(a.attributes.size(), b.attributes.size());
  for (size_t k = 0; k < a.attributes.size(); ++k) {
    EXPECT_EQ(a.attributes[k].name, b.attributes[k].name);
    EXPECT_EQ(a.attributes[k].type, b.attributes[k].type);
    EXPECT_EQ(a.attributes[k].values, b.attributes[k].values) << a.attributes[k].name;
  }
  EXPECT_EQ(a.faces, b.faces);
}

}  // namespace

class PlyRoundTrip : public ::testing::TestWithParam<io::PlyEncoding> {};

TEST_P(PlyRoundTrip, SameBitsBack) {
  const auto dir = test::tempDir("ply");
  PointSet p = sampleCloud(257, true);
  p.faces = {{0, 1, 2}, {2, 3, 4}, {256, 0, 5}};
  io::ScanLayout l;
  l.points = p.size();
  l.faces = p.faces.size();
  l.normals = true;
  for (const auto& a : p.attributes) l.attributes.emplace_back(a.name, a.type);
  const std::string path = dir + "/rt.ply";
  auto w = io::createPlyWriter(path, l, GetParam());
  w->write(p);
  w->writeFaces(p.faces);
  w->close();
  io::ScanHeader h;
  const PointSet q = io::readScan(path, &h);
  expectSame(p, q);
  EXPECT_TRUE(h.hasNormals);
  EXPECT_EQ(h.records, 257u);
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip,
                         ::testing::Values(io::PlyEncoding::BinaryLittleEndian, io::PlyEncoding::BinaryBigEndian,
                                           io::PlyEncoding::Ascii));

TEST(PlyReader, PropertiesInAnyOrderListsAndUnknownElements) {
  const auto dir = test::tempDir("ply");
  // z before x, a list property on vertices, a range_grid element before the faces, a quad.
  test::writeText(dir + "/a.ply",
                  "ply\nformat ascii 1.0\ncomment made by hand\nobj_info scanner 1\nelement vertex 4\n"
                  "property uchar confidence\nproperty double z\nproperty list uchar int extra\nproperty float x\n"
                  "property float y\nproperty float intensity\nelement range_grid 3\nproperty list uchar int vertex_indices\n"
                  "element face 1\nproperty list uchar uint vertex_index\nend_header\n"
                  "9 3.5 2 7 7 1.5 2.5 0.25\n8 1 0 0 0 0.5\n7 2 1 5 1 1 0.75\n6 -1 0 1 -1 1\n"
                  "0\n1 2\n2 0 1\n4 0 1 2 3\n");
  io::ScanHeader h;
  const PointSet p = io::readScan(dir + "/a.ply", &h);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p.position(0)[0], 1.5);
  EXPECT_EQ(p.position(0)[1], 2.5);
  EXPECT_EQ(p.position(0)[2], 3.5);
  EXPECT_EQ(p.position(3)[2], -1.0);
  ASSERT_NE(p.attribute("confidence"), nullptr);
  EXPECT_EQ(p.attribute("confidence")->values[3], 6.0);
  EXPECT_EQ(p.attribute("intensity")->values[0], 0.25);
  EXPECT_EQ(p.attribute("extra"), nullptr);  // list properties are not attributes
  ASSERT_EQ(p.faces.size(), 2u);             // the quad, fanned
  EXPECT_EQ(p.faces[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(p.faces[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(h.comments.size(), 2u);
}

TEST(PlyReader, TriangleStripsWithRestarts) {
  const auto dir = test::tempDir("ply");
  // Strip 0 1 2 3 4 gives (0,1,2) (2,1,3) (2,3,4); -1 restarts: 5 6 7 gives (5,6,7).
  test::writeText(dir + "/s.ply",
                  "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                  "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
                  "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n5 5 5\n6 5 5\n5 6 5\n9 0 1 2 3 4 -1 5 6 7\n");
  const PointSet p = io::readScan(dir + "/s.ply");
  const std::vector<Triangle> expect = {{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {5, 6, 7}};
  EXPECT_EQ(p.faces, expect);
}

TEST(PlyReader, OneLineEndAfterABinaryBodyAndBlankLinesAfterAnAsciiOneAreTolerated) {
  // The rule of issue 14: what follows the last element must not be able to hold records.
  const auto dir = test::tempDir("ply");
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n";
  const std::string body(12, '\0');
  for (const std::string tail : {"", "\n", "\r\n"}) {
    test::writeText(dir + "/b.ply", header + body + tail);
    EXPECT_EQ(io::readScan(dir + "/b.ply").size(), 1u);
  }
  test::writeText(dir + "/a.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n0 0 0\n1 1 1\n\n \t\r\n\n");
  EXPECT_EQ(io::readScan(dir + "/a.ply").size(), 2u);
}

TEST(PlyReader, ChunkedReadingGivesTheSamePointsAsWhole) {
  const auto dir = test::tempDir("ply");
  PointSet p = sampleCloud(1000, false);
  io::writeScan(dir + "/c.ply", p);
  auto r = io::openScan(dir + "/c.ply");
  PointSet chunk, all;
  size_t chunks = 0;
  while (size_t n = r->read(chunk, 37)) {
    EXPECT_LE(n, 37u);
    for (size_t i = 0; i < n; ++i) EXPECT_EQ(chunk.ids[i], all.positions.size() / 3 + i);
    all.positions.insert(all.positions.end(), chunk.positions.begin(), chunk.positions.end());
    ++chunks;
  }
  EXPECT_EQ(chunks, 28u);
  EXPECT_EQ(all.positions, p.positions);
}

TEST(PlyWriter, SixtyFourBitIntegersBecomeDoubleAndCommentsStayOnTheirLine) {
  const auto dir = test::tempDir("ply");
  PointSet p;
  p.positions = {0, 0, 0, 1, 2, 3};
  p.attributes = {{"gps_id", ScalarType::Int64, {-5, 9007199254740992.0}}, {"red", ScalarType::UInt8, {7, 255}}};
  io::ScanLayout l;
  l.points = 2;
  for (const auto& a : p.attributes) l.attributes.emplace_back(a.name, a.type);
  l.comments = {"command: mscale edit a.h5\nend_header\r", "second"};
  auto w = io::createPlyWriter(dir + "/a.ply", l);
  w->write(p);
  w->close();
  io::ScanHeader h;
  const PointSet q = io::readScan(dir + "/a.ply", &h);
  ASSERT_NE(q.attribute("gps_id"), nullptr);
  EXPECT_EQ(q.attribute("gps_id")->type, ScalarType::Float64) << "PLY has no int64";
  EXPECT_EQ(q.attribute("gps_id")->values, p.attributes[0].values);
  EXPECT_EQ(q.attribute("red")->type, ScalarType::UInt8);
  EXPECT_EQ(q.attribute("red")->values, p.attributes[1].values);
  std::vector<std::string> expected = {"written by mscale " MSCALE_VERSION, "command: mscale edit a.h5 end_header ", "second"};
  EXPECT_EQ(h.comments, expected);
}
