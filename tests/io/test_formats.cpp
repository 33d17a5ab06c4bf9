// PCD, LAS, XYZ/PTS, OBJ and OFF readers on generated files of each variant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "mscale/core/error.h"
#include "mscale/io/lzf.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;

namespace {
PointSet cloud(size_t n) {
  PointSet p;
  for (size_t i = 0; i < n; ++i) {
    // Float-exact values, since PCD stores float32 coordinates.
    const volatile float x = float(0.5 * double(i)), y = float(1.0 / double(i + 1)), z = float(-2.0 + double(i));
    p.positions.push_back(x);
    p.positions.push_back(y);
    p.positions.push_back(z);
    p.normals.insert(p.normals.end(), {0.0f, 1.0f, 0.0f});
  }
  Attribute a{"intensity", ScalarType::UInt16, {}};
  for (size_t i = 0; i < n; ++i) a.values.push_back(double(i * 3 % 65536));
  p.attributes.push_back(a);
  return p;
}
io::ScanLayout layoutOf(const PointSet& p) {
  io::ScanLayout l;
  l.points = p.size();
  l.normals = p.hasNormals();
  for (const auto& a : p.attributes) l.attributes.emplace_back(a.name, a.type);
  return l;
}
}  // namespace

class PcdRoundTrip : public ::testing::TestWithParam<io::PcdEncoding> {};

TEST_P(PcdRoundTrip, SameBitsBack) {
  const auto dir = test::tempDir("pcd");
  const PointSet p = cloud(301);
  auto w = io::createPcdWriter(dir + "/a.pcd", layoutOf(p), GetParam());
  w->write(p);
  w->close();
  io::ScanHeader h;
  const PointSet q = io::readScan(dir + "/a.pcd", &h);
  ASSERT_EQ(q.size(), p.size());
  for (size_t i = 0; i < p.positions.size(); ++i) ASSERT_EQ(q.positions[i], p.positions[i]) << i << " " << std::hexfloat << q.positions[i] << " " << p.positions[i];
  EXPECT_EQ(q.normals, p.normals);
  ASSERT_NE(q.attribute("intensity"), nullptr);
  EXPECT_EQ(q.attribute("intensity")->values, p.attributes[0].values);
  EXPECT_FALSE(h.viewpoint.has_value());  // default VIEWPOINT of an unorganized cloud is no sensor
}

INSTANTIATE_TEST_SUITE_P(Encodings, PcdRoundTrip,
                         ::testing::Values(io::PcdEncoding::Ascii, io::PcdEncoding::Binary,
                                           io::PcdEncoding::BinaryCompressed));

TEST(PcdReader, OrganizedWithNanRgbAndViewpoint) {
  const auto dir = test::tempDir("pcd");
  std::string body;
  // 2x2 organized, one NaN point, packed rgb as float bits.
  auto rgb = [](uint32_t r, uint32_t g, uint32_t b) {
    uint32_t bits = (r << 16) | (g << 8) | b;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  };
  std::ofstream f(dir + "/o.pcd", std::ios::binary);
  f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 2\n"
       "VIEWPOINT 1 2 3 1 0 0 0\nPOINTS 4\nDATA binary\n";
  const float nan = std::nanf("");
  const float rec[4][4] = {{0, 0, 1, rgb(255, 0, 10)}, {nan, nan, nan, rgb(0, 0, 0)}, {1, 0, 1, rgb(1, 2, 3)}, {1, 1, 1, rgb(9, 8, 7)}};
  f.write(reinterpret_cast<const char*>(rec), sizeof rec);
  f.close();
  io::ScanHeader h;
  uint64_t nan_ = 0;
  const PointSet p = io::readScan(dir + "/o.pcd", &h, &nan_);
  EXPECT_EQ(p.size(), 3u);
  EXPECT_EQ(nan_, 1u);
  EXPECT_EQ(h.width, 2u);
  EXPECT_EQ(h.height, 2u);
  ASSERT_TRUE(h.viewpoint.has_value());
  EXPECT_EQ((*h.viewpoint)[2], 3.0);
  EXPECT_EQ(p.attribute("red")->values, (std::vector<double>{255, 1, 9}));
  EXPECT_EQ(p.attribute("blue")->values, (std::vector<double>{10, 3, 7}));
  EXPECT_EQ(p.ids, (std::vector<uint64_t>{0, 1, 2}));
}

TEST(Lzf, DecompressesBackReferences) {
  // "abcabcabcabc": literal "abc" then a back reference of length 9 at distance 3.
  const unsigned char in[] = {2, 'a', 'b', 'c', (7 << 5) | 0, 0, 2};
  // len code 7 -> 7 + next byte (0) = 7, +2 = 9; offset = (0 << 8) + 2 + 1 = 3.
  unsigned char out[12];
  ASSERT_TRUE(io::lzfDecompress(in, sizeof in, out, sizeof out));
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), 12), "abcabcabcabc");
  EXPECT_FALSE(io::lzfDecompress(in, sizeof in, out, 11));  // wrong size announced
  const unsigned char bad[] = {(1 << 5) | 0, 9};            // reference before the start
  EXPECT_FALSE(io::lzfDecompress(bad, sizeof bad, out, 3));
}

class LasRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(LasRoundTrip, ScaleOffsetAndAttributes) {
  const auto dir = test::tempDir("las");
  PointSet p;
  const double off[3] = {515000.0, 4918000.0, 2300.0};
  for (int i = 0; i < 50; ++i) p.positions.insert(p.positions.end(), {off[0] + i * 0.001, off[1] + 0.5 * i, off[2] + 0.25});
  const int format = GetParam();
  std::vector<std::string> names = {"intensity", "return_number", "number_of_returns", "classification", "point_source_id"};
  const bool gps = format == 1 || format >= 3;
  const bool rgb = format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
  if (gps) names.push_back("gps_time");
  if (rgb) names.insert(names.end(), {"red", "green", "blue"});
  if (format == 8 || format == 10) names.push_back("nir");
  for (const auto& n : names) {
    Attribute a{n, n == "gps_time" ? ScalarType::Float64 : ScalarType::UInt16, {}};
    for (int i = 0; i < 50; ++i)
      a.values.push_back(n == "gps_time" ? 1e5 + i * 0.5 : n == "return_number" || n == "number_of_returns" ? 1 + i % 3 : n == "classification" ? i % 20 : 100 + i);
    p.attributes.push_back(a);
  }
  io::ScanLayout l;
  l.points = 50;
  for (const auto& a : p.attributes) l.attributes.emplace_back(a.name, a.type);
  auto w = io::createLasWriter(dir + "/a.las", l, format, off, 0.001);
  w->write(p);
  w->close();
  io::ScanHeader h;
  const PointSet q = io::readScan(dir + "/a.las", &h);
  ASSERT_EQ(q.size(), 50u);
  for (size_t i = 0; i < q.positions.size(); ++i) EXPECT_NEAR(q.positions[i], p.positions[i], 0.0005 + 1e-9);
  for (const auto& n : names) {
    ASSERT_NE(q.attribute(n), nullptr) << n;
    EXPECT_EQ(q.attribute(n)->values, p.attribute(n)->values) << n;
  }
  EXPECT_NE(h.variant.find("point format " + std::to_string(format)), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Formats, LasRoundTrip, ::testing::Range(0, 11));

TEST(XyzReader, ColumnsNormalsExtrasAndPtsCount) {
  const auto dir = test::tempDir("xyz");
  test::writeText(dir + "/a.xyz", "# comment\n0 0 0 0 0 1 7\n1,2,3,0,1,0,8\n\n4 5 6 1 0 0 9\n");
  io::ScanHeader h;
  PointSet p = io::readScan(dir + "/a.xyz", &h);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_TRUE(h.hasNormals);
  EXPECT_EQ(p.normals[5], 0.0f);
  EXPECT_EQ(p.normals[4], 1.0f);
  EXPECT_EQ(p.attributes[0].values, (std::vector<double>{7, 8, 9}));
  test::writeText(dir + "/b.pts", "2\n1 2 3 50\n4 5 6 60\n");
  p = io::readScan(dir + "/b.pts", &h);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_FALSE(h.hasNormals);
  EXPECT_EQ(p.position(1)[2], 6.0);
}

// x y z r g b: integers 0-255 on the first data line (not all 0 or 1) are colours, read as
// uchar attributes red, green, blue; a later line that is not is refused, naming it.
TEST(XyzReader, ColoursAfterThePositionsAreAttributesNotNormals) {
  const auto dir = test::tempDir("xyz");
  test::writeText(dir + "/rgb.xyz", "0 0 0 43 184 86 0.5\n1 0 0 255 0 0 0.25\n0 1 0 0 0 1 1\n");
  io::ScanHeader h;
  const PointSet p = io::readScan(dir + "/rgb.xyz", &h);
  EXPECT_FALSE(h.hasNormals);
  ASSERT_EQ(p.attributes.size(), 4u);
  EXPECT_EQ(p.attributes[0].name, "red");
  EXPECT_EQ(p.attributes[0].type, ScalarType::UInt8);
  EXPECT_EQ(p.attributes[1].values, (std::vector<double>{184, 0, 0}));
  EXPECT_EQ(p.attributes[3].name, "scalar_0");
  EXPECT_EQ(p.attributes[3].values, (std::vector<double>{0.5, 0.25, 1}));
  test::writeText(dir + "/bad.xyz", "0 0 0 43 184 86\n1 0 0 255 0 0.5\n");
  try {
    io::readScan(dir + "/bad.xyz");
    FAIL() << "a colour that is not an integer 0-255 must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: column 6 is '0.5'"), std::string::npos) << e.what();
  }
  // A black first point made columns 4-6 a normal: a later colour is refused, not made unit.
  test::writeText(dir + "/black.xyz", "0 0 0 0 0 0\n1 0 0 43 184 86\n");
  try {
    io::readScan(dir + "/black.xyz");
    FAIL() << "colours read as normals must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: columns 4-6 (43 184 86) look like colours"), std::string::npos) << e.what();
  }
  // Leica PTS (its count line first): x y z intensity r g b.
  test::writeText(dir + "/c.pts", "2\n1 2 3 -900 10 20 30\n4 5 6 1200 0 0 255\n");
  const PointSet c = io::readScan(dir + "/c.pts", &h);
  EXPECT_FALSE(h.hasNormals);
  ASSERT_EQ(c.attributes.size(), 4u);
  EXPECT_EQ(c.attributes[0].name, "intensity");
  EXPECT_EQ(c.attributes[0].values, (std::vector<double>{-900, 1200}));
  EXPECT_EQ(c.attributes[3].name, "blue");
  EXPECT_EQ(c.attributes[3].values, (std::vector<double>{30, 255}));
}

// Input normals are unit vectors for the fits: another length (MeshLab's area-weighted vertex
// normals) is made unit, a NaN normal becomes zero (none), and one within 1e-3 of unit length
// keeps its bits.
TEST(ScanReader, NormalsAreMadeUnitOrNoneAndUnitOnesKeepTheirBits) {
  const auto dir = test::tempDir("normals");
  const float nearUnit = 0.99990f;  // |n|^2 - 1 = -2e-4
  test::writeText(dir + "/n.ply",
                  "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\nend_header\n"
                  "0 0 0 3 0 4\n1 0 0 nan nan nan\n0 1 0 0 0 0\n0 0 1 0 0.99990 0\n1 1 1 0.577 0.577 0.577\n");
  auto reader = io::openScan(dir + "/n.ply");
  PointSet p;
  ASSERT_EQ(reader->read(p, 10), 5u);
  EXPECT_EQ(p.normals[12], 0.577f) << "length 0.99939: within 1e-3 of unit, kept";
  EXPECT_EQ(p.normals[0], 0.6f);
  EXPECT_EQ(p.normals[1], 0.0f);
  EXPECT_EQ(p.normals[2], 0.8f);
  for (int k = 3; k < 9; ++k) EXPECT_EQ(p.normals[size_t(k)], 0.0f) << k;
  EXPECT_EQ(p.normals[10], nearUnit);
  EXPECT_EQ(reader->normalsMadeUnit(), 1u);
  EXPECT_EQ(reader->normalsDropped(), 1u);
}

TEST(ObjReader, AllFaceFormsAndNegativeIndices) {
  const auto dir = test::tempDir("obj");
  test::writeText(dir + "/a.obj",
                  "# cube corner\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                  "f 1 2 3\nf 1/1 3/1 4/1\nf 1//1 2//1 3//1\nf 1/1/1 3/1/1 4/1/1\nf -4 -3 -2 -1\n"
                  // Lines of separators only are blank (fuzz_scan_readers: they read words[0] of none).
                  "\v\n,;\n");
  io::ScanHeader h;
  const PointSet p = io::readScan(dir + "/a.obj", &h);
  ASSERT_EQ(p.size(), 4u);
  ASSERT_EQ(p.faces.size(), 6u);
  EXPECT_EQ(p.faces[4], (Triangle{0, 1, 2}));
  EXPECT_EQ(p.faces[5], (Triangle{0, 2, 3}));
  EXPECT_TRUE(h.hasNormals);
  EXPECT_EQ(p.normals[11], 1.0f);
}

TEST(OffReader, VariantsAndComments) {
  const auto dir = test::tempDir("off");
  test::writeText(dir + "/a.off", "OFF # header\n# a comment line\n4 2 0\n0 0 0\n1 0 0\n1 1 0 # trailing\n0 1 0\n3 0 1 2\n4 0 1 2 3\n");
  PointSet p = io::readScan(dir + "/a.off");
  EXPECT_EQ(p.size(), 4u);
  EXPECT_EQ(p.faces.size(), 3u);
  test::writeText(dir + "/b.off", "CNOFF\n3 1 0\n0 0 0 0 0 1 255 0 0 255\n1 0 0 0 0 1 0 255 0 255\n0 1 0 0 0 1 0 0 255 255\n3 0 1 2 10 20 30\n");
  io::ScanHeader h;
  p = io::readScan(dir + "/b.off", &h);
  EXPECT_EQ(p.size(), 3u);
  EXPECT_TRUE(h.hasNormals);
  EXPECT_EQ(p.attribute("green")->values, (std::vector<double>{0, 255, 0}));
  EXPECT_EQ(p.faces.size(), 1u);
}

namespace {
const char* kIdentity = " 0 0 0 0 0 0 1\n";
void writeTriangle(const std::string& path) {
  test::writeText(path, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
}
}  // namespace

TEST(ConfReader, ConfListingItselfIsRefusedWithTheChain) {
  // Issue 14: this recursed without bound (exit 139 after 30 s and 4.8 GB).
  const auto dir = test::tempDir("conf");
  test::writeText(dir + "/c.conf", std::string("bmesh c.conf") + kIdentity);
  test::expectRefused("info '" + dir + "/c.conf'", dir + "/c.conf: line 1: lists " + dir + "/c.conf, which is "
                      "already being read: " + dir + "/c.conf -> " + dir + "/c.conf (a cycle)");
}

TEST(ConfReader, ConfsListingEachOtherAreRefusedWithTheChain) {
  const auto dir = test::tempDir("conf");
  writeTriangle(dir + "/t.ply");
  test::writeText(dir + "/a.conf", std::string("bmesh t.ply") + kIdentity + "bmesh b.conf" + kIdentity);
  test::writeText(dir + "/b.conf", std::string("bmesh a.conf") + kIdentity);
  test::expectRefused("info '" + dir + "/a.conf'", dir + "/a.conf -> " + dir + "/b.conf -> " + dir + "/a.conf (a cycle)");
}

TEST(ConfReader, CycleThroughASymlinkOrAnotherSpellingIsFound) {
  // Files are compared by device and inode, so no spelling of the path escapes the check.
  const auto dir = test::tempDir("conf");
  std::filesystem::create_directory(dir + "/sub");
  test::writeText(dir + "/a.conf", std::string("bmesh ./sub/../sub/link.conf") + kIdentity);
  std::filesystem::create_symlink("../a.conf", dir + "/sub/link.conf");
  test::expectRefused("info '" + dir + "/a.conf'", "(a cycle)");
  test::writeText(dir + "/b.conf", std::string("bmesh ./b.conf") + kIdentity);
  test::expectRefused("info '" + dir + "/b.conf'", "(a cycle)");
}

TEST(ConfReader, NestingUpToTheLimitReadsAndDeeperIsRefused) {
  const size_t kDocumentedLimit = 8;  // README "Formats read"
  const auto dir = test::tempDir("conf");
  writeTriangle(dir + "/t.ply");
  // n0.conf lists n1.conf ... lists n{k}.conf, which lists t.ply and, 0.5 away in x, t.ply again.
  const auto chain = [&](size_t depth) {
    for (size_t i = 0; i + 1 < depth; ++i)
      test::writeText(dir + "/n" + std::to_string(i) + ".conf", "bmesh n" + std::to_string(i + 1) + ".conf" + kIdentity);
    test::writeText(dir + "/n" + std::to_string(depth - 1) + ".conf",
                    std::string("bmesh t.ply") + kIdentity + "bmesh t.ply 0.5 0 0 0 0 0 1\n");
  };
  chain(kDocumentedLimit);
  auto r = test::runMscale("info --json '" + dir + "/n0.conf'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"points\": 6"), std::string::npos) << r.out;
  chain(kDocumentedLimit + 1);
  test::expectRefused("info '" + dir + "/n0.conf'", ".conf files nest deeper than 8: " + dir + "/n0.conf -> ");
}

TEST(ConfReader, AListedPlyWithRecordsAfterItsLastElementIsRefused) {
  const auto dir = test::tempDir("conf");
  test::writeText(dir + "/t.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  test::writeText(dir + "/a.conf", std::string("bmesh t.ply") + kIdentity);
  test::expectRefused("info '" + dir + "/a.conf'", dir + "/t.ply: text after the last element at line 10");
}

TEST(ConfReader, AMissingScanIsNamedWithTheLineThatListsIt) {
  const auto dir = test::tempDir("conf");
  writeTriangle(dir + "/t.ply");
  test::writeText(dir + "/a.conf", std::string("bmesh t.ply") + kIdentity + "bmesh gone.ply" + kIdentity);
  test::expectRefused("info '" + dir + "/a.conf'",
                      dir + "/a.conf: line 2: bmesh " + dir + "/gone.ply: " + dir + "/gone.ply: cannot open");
}
