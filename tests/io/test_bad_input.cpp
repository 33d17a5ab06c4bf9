// Bad input: a generated corpus, each case with the exit code and message expected, no crash
// and no output left looking complete.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "support/test_support.h"

using namespace mscale;

namespace {

struct BadCase {
  const char* name;
  const char* file;     // file name to create (extension selects the reader)
  std::string content;  // bytes of the file; "<none>" = do not create
  const char* message;  // expected in stderr, besides the file name
};

std::string plyHeader(const std::string& format, int n, const std::string& extra = "") {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(n) +
         "\nproperty float x\nproperty float y\nproperty float z\n" + extra + "end_header\n";
}

std::string binFloats(std::initializer_list<float> v) {
  std::string s(v.size() * 4, '\0');
  std::memcpy(s.data(), v.begin(), s.size());
  return s;
}

std::string lasHeader(uint8_t format, uint32_t count, uint16_t recLen) {
  std::string h(227, '\0');
  std::memcpy(&h[0], "LASF", 4);
  h[24] = 1, h[25] = 2;
  const uint16_t hs = 227;
  const uint32_t off = 227;
  std::memcpy(&h[94], &hs, 2);
  std::memcpy(&h[96], &off, 4);
  h[104] = char(format);
  std::memcpy(&h[105], &recLen, 2);
  std::memcpy(&h[107], &count, 4);
  const double scale = 0.01, zero = 0;
  for (int k = 0; k < 3; ++k) {
    std::memcpy(&h[131 + 8 * k], &scale, 8);
    std::memcpy(&h[155 + 8 * k], &zero, 8);
  }
  return h;
}

std::vector<BadCase> corpus() {
  std::vector<BadCase> c;
  c.push_back({"empty", "empty.ply", "", "empty file"});
  c.push_back({"missing", "missing.ply", "<none>", "cannot open"});
  c.push_back({"unknown_format", "a.foo", "hello", "unknown format '.foo': mscale reads .ply, .pcd, .las"});
  c.push_back({"no_extension", "scan", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
               "property float z\nend_header\n0 0 0\n", "the file name has no extension, and mscale tells a scan's "
               "format by it: name the file .ply, .pcd, .las"});
  c.push_back({"hdf5_as_scan", "store.h5", "\x89HDF\r\n\x1a\n", "an HDF5 file, not a scan"});
  c.push_back({"laz_extension", "a.laz", "LASF", "LAZ"});
  {
    std::string h = lasHeader(0x80 | 3, 0, 34);
    c.push_back({"laz_compressed_bits", "c.las", h, "LAZ-compressed"});
  }
  c.push_back({"ply_not_ply", "a.ply", "plx\nformat ascii 1.0\n", "not a PLY file"});
  c.push_back({"ply_no_end_header", "a.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no end_header"});
  c.push_back({"ply_negative_count", "a.ply", "ply\nformat ascii 1.0\nelement vertex -5\nproperty float x\nend_header\n", "negative element count"});
  c.push_back({"ply_bad_type", "a.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n", "unknown property type"});
  c.push_back({"ply_no_xyz", "a.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "no 'z' property"});
  c.push_back({"ply_truncated_ascii", "a.ply", plyHeader("ascii", 3) + "0 0 0\n1 1 1\n", "truncated"});
  c.push_back({"ply_truncated_binary", "a.ply", plyHeader("binary_little_endian", 3) + binFloats({0, 0, 0, 1, 1}), "truncated"});
  c.push_back({"ply_count_lies", "a.ply", plyHeader("binary_little_endian", 1000000) + binFloats({0, 0, 0}), "truncated"});
  c.push_back({"ply_garbage_ascii", "a.ply", plyHeader("ascii", 2) + "0 0 0\n1 zz 1\n", "is not a number"});
  c.push_back({"ply_binary_garbage_body", "a.ply", plyHeader("binary_little_endian", 2, "element face 1\nproperty list uchar int vertex_indices\n") + binFloats({0, 0, 0, 1, 1, 1}) + "\xff\x01\x02\x03\x04\x05", "list length"});
  c.push_back({"ply_face_out_of_range", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "out of range"});
  c.push_back({"ply_face_negative_index", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "negative or huge vertex index"});
  // Issue 14: an unknown version and float vertex indices were read as if they were fine.
  c.push_back({"ply_unknown_version", "a.ply", "ply\nformat ascii 2.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n", "header line 2: unknown PLY version '2.0' (this reader knows 1.0)"});
  c.push_back({"ply_no_version", "a.ply", "ply\nformat binary_little_endian\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + binFloats({0, 0, 0}), "format line without a version"});
  c.push_back({"ply_float_face_indices_ascii", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar float vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 0.5 2\n", "header line 8: face property 'vertex_indices' is a list of float: vertex indices need an integer type"});
  c.push_back({"ply_float_face_indices_binary", "a.ply", plyHeader("binary_little_endian", 3, "element face 1\nproperty list uchar double vertex_indices\n") + binFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}) + std::string("\x03", 1) + std::string(24, '\0'), "is a list of double: vertex indices need an integer type"});
  c.push_back({"ply_float_strip_indices", "a.ply", plyHeader("ascii", 3, "element tristrips 1\nproperty list int float vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "tristrips property 'vertex_indices' is a list of float"});
  c.push_back({"ply_fractional_face_index", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 0.5 2\n", "face 0: '0.5' is not an integer"});
  c.push_back({"ply_huge_face_index", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 1e30\n", "face 0: '1e30' is out of the range of PLY type int"});
  // Issue 14: ASCII integers beyond their declared type were stored wrapped in any binary copy.
  c.push_back({"ply_ascii_uchar_300", "a.ply", plyHeader("ascii", 2, "property uchar red\n") + "0 0 0 10\n1 1 1 300\n", "vertex 1: '300' is out of the range of PLY type uchar (0 to 255; line 10)"});
  c.push_back({"ply_ascii_int_1e12", "a.ply", plyHeader("ascii", 1, "property int c\n") + "0 0 0 1e12\n", "vertex 0: '1e12' is out of the range of PLY type int (-2147483648 to 2147483647; line 9)"});
  c.push_back({"ply_ascii_uint_negative", "a.ply", plyHeader("ascii", 1, "property uint c\n") + "0 0 0 -2\n", "vertex 0: '-2' is out of the range of PLY type uint (0 to 4294967295; line 9)"});
  c.push_back({"ply_ascii_char_128", "a.ply", plyHeader("ascii", 1, "property char c\n") + "0 0 0 128\n", "'128' is out of the range of PLY type char (-128 to 127; line 9)"});
  c.push_back({"ply_ascii_list_count_300", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n", "face 0: '300' is out of the range of PLY type uchar (0 to 255; line 13)"});
  // Issue 14: records after the last element (a count too small) were dropped silently.
  c.push_back({"ply_binary_count_understated", "a.ply", plyHeader("binary_little_endian", 2) + binFloats({0, 0, 0, 1, 1, 1, 2, 2, 2}), "12 bytes after the last element (the header announces 2 vertex records)"});
  c.push_back({"ply_binary_bytes_after_faces", "a.ply", plyHeader("binary_little_endian", 3, "element face 1\nproperty list uchar int vertex_indices\n") + binFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}) + std::string("\x03\0\0\0\0\1\0\0\0\2\0\0\0", 13) + std::string("\x03", 1), "1 bytes after the last element (the header announces 3 vertex and 1 face records)"});
  c.push_back({"ply_binary_two_newlines_after_body", "a.ply", plyHeader("binary_little_endian", 1) + binFloats({0, 0, 0}) + "\n\n", "2 bytes after the last element"});
  c.push_back({"ply_ascii_count_understated", "a.ply", plyHeader("ascii", 2) + "0 0 0\n1 1 1\n2 2 2\n", "text after the last element at line 10 ('2'; the header announces 2 vertex records)"});
  c.push_back({"ply_ascii_text_after_faces", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n3 0 2 1\n", "text after the last element at line 15"});
  // A value extra or missing on one line of an ASCII body: the messages name that line's record.
  c.push_back({"ply_ascii_extra_value", "a.ply", plyHeader("ascii", 4) + "0 0 0\n1 1 1 7\n2 2 2\n3 3 3\n", "text after the last element at line 11 ('3'; the header announces 4 vertex records); line 9 is the first that does not hold exactly one vertex record: a value missing or extra there?"});
  c.push_back({"ply_ascii_missing_value", "a.ply", plyHeader("ascii", 4) + "0 0 0\n1 1\n2 2 2\n3 3 3\n", "truncated in vertex 3; line 9 is the first that does not hold exactly one vertex record"});
  c.push_back({"ply_inf_coordinate", "a.ply", plyHeader("ascii", 2) + "0 0 0\ninf 1 1\n", "infinite coordinate"});
  c.push_back({"ply_nan_in_mesh", "a.ply", plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n") + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "NaN coordinate in a mesh"});
  c.push_back({"ply_integer_property_with_fraction", "a.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty uchar c\nend_header\n0 0 0 1.5\n", "is not an integer"});
  // Issue 14: the PLY rule for data after the announced records, for PCD, LAS and OFF too.
  const std::string pcd2 = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  c.push_back({"pcd_ascii_count_understated", "a.pcd", pcd2 + "DATA ascii\n0 0 0\n1 1 1\n2 2 2\n", "text after the last point at line 11 ('2'; the header announces POINTS 2)"});
  c.push_back({"pcd_binary_bytes_after_body", "a.pcd", pcd2 + "DATA binary\n" + binFloats({0, 0, 0, 1, 1, 1, 2, 2, 2}), "12 bytes after the last point (the header announces POINTS 2): a count is wrong or data was appended"});
  c.push_back({"pcd_zero_points_then_data", "a.pcd",
               "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
               "POINTS 0\nDATA binary\n" + binFloats({0, 0, 0}),
               "12 bytes after the last point (the header announces POINTS 0)"});
  c.push_back({"pcd_binary_two_newlines_after_body", "a.pcd", pcd2 + "DATA binary\n" + binFloats({0, 0, 0, 1, 1, 1}) + "\n\n", "2 bytes after the last point"});
  c.push_back({"las_bytes_after_points", "a.las", lasHeader(0, 2, 20) + std::string(40, '\0') + "xyz", "3 bytes after the last point record (the header announces 2 points of 20 bytes"});
  c.push_back({"off_text_after_faces", "a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", "text after the last face at line 7 ('3'; the header announces 3 vertices and 1 faces)"});
  c.push_back({"off_vertex_count_understated", "a.off", "OFF\n2 0 0\n0 0 0\n1 0 0\n0 1 0\n", "text after the last face at line 5"});
  c.push_back({"pcd_no_data", "a.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n", "no DATA line"});
  c.push_back({"pcd_points_mismatch", "a.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n", "is not WIDTH x HEIGHT"});
  c.push_back({"pcd_truncated_binary", "a.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n" + binFloats({0, 0, 0, 1}), "truncated"});
  c.push_back({"pcd_bad_compressed", "a.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n" + std::string("\x04\x00\x00\x00\x0c\x00\x00\x00\xe0\x00\x05\x00", 12), "corrupt"});
  c.push_back({"pcd_wrong_types", "a.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 0\n", "unsupported TYPE/SIZE"});
  c.push_back({"pcd_no_xyz", "a.pcd", "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0\n", "no x, y and z"});
  c.push_back({"las_not_las", "a.las", std::string(300, 'x'), "no LASF signature"});
  c.push_back({"las_truncated", "a.las", lasHeader(1, 1000, 28) + std::string(28 * 3, '\0'), "truncated"});
  c.push_back({"las_short_header", "a.las", "LASF", "shorter than a LAS header"});
  c.push_back({"las_bad_format", "a.las", lasHeader(11, 0, 40), "unsupported LAS point format"});
  c.push_back({"xyz_ragged", "a.xyz", "0 0 0\n1 1 1\n2 2\n", "line 3"});
  c.push_back({"xyz_too_few_columns", "a.xyz", "0 0\n", "at least 3 columns"});
  c.push_back({"xyz_text", "a.xyz", "0 0 0\n1 a 1\n", "is not a number"});
  c.push_back({"xyz_only_comments", "a.xyz", "# nothing\n", "no data lines"});
  c.push_back({"obj_face_out_of_range", "a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "out of range"});
  c.push_back({"obj_bad_vertex", "a.obj", "v 0 0\n", "a vertex needs x y z"});
  c.push_back({"off_negative_count", "a.off", "OFF\n-3 1 0\n", "negative vertex count"});
  // Found by fuzz_scan_readers: a face size of 2e10 was allocated (160 GB) before the file was
  // found to end; two 'vertex' elements mixed their columns and read past a record.
  c.push_back({"off_face_size_past_the_file", "a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n20020748890 0 1 2\n",
               "truncated: face 0 announces 20020748890 vertices, the file holds 3 more numbers"});
  c.push_back({"ply_vertex_element_twice", "a.ply",
               plyHeader("ascii", 1, "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float w\n") +
                   "0 0 0\n1 0 0 2\n", "element 'vertex' declared twice"});
  c.push_back({"ply_property_twice", "a.ply",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
               "property float x\nend_header\n0 0 0 1\n", "property 'x' of element 'vertex' declared twice"});
  c.push_back({"off_truncated", "a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "truncated"});
  c.push_back({"off_face_out_of_range", "a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range"});
  c.push_back({"off_unknown_variant", "a.off", "4OFF\n", "unsupported OFF variant"});
  return c;
}

}  // namespace

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, InfoRefusesWithExitCode2AndAClearMessage) {
  const BadCase& bc = GetParam();
  const auto dir = test::tempDir("bad");
  const std::string path = dir + "/" + bc.file;
  if (bc.content != "<none>") test::writeText(path, bc.content);
  const auto r = test::runMscale("info '" + path + "'");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << "message does not name the file: " << r.err;
  EXPECT_NE(r.err.find(bc.message), std::string::npos) << "expected '" << bc.message << "' in: " << r.err;
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << r.err;
  // Through the engine too: same refusal, and nothing left behind that looks like output.
  const std::string out = dir + "/out.h5";
  const auto n = test::runMscale("normals '" + path + "' -o '" + out + "' --quiet");
  EXPECT_EQ(n.exitCode, 2) << n.err;
  EXPECT_NE(n.err.find(bc.message), std::string::npos) << n.err;
  EXPECT_FALSE(test::fileExists(out));
  EXPECT_FALSE(test::fileExists(out + ".part"));
  EXPECT_FALSE(test::fileExists(out + ".work")) << "a run that computed nothing leaves no work folder";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(BadInput, WhatMayFollowTheAnnouncedRecordsIsTolerated) {
  // The other side of the trailing-data rule: one line ending after a binary PCD body, blank
  // lines and comments after an ASCII PCD or OFF body, integers at the ends of their type's
  // range, and a LAS 1.4 file whose header announces extended VLRs right after the points.
  const auto dir = test::tempDir("tolerated");
  const std::string pcd2 = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  std::string las = lasHeader(0, 2, 20);
  las.resize(375, '\0');
  las[25] = 4;
  const uint16_t hs = 375;
  const uint32_t off = 375, evlrs = 1;
  const uint64_t evlrStart = 375 + 40, ext = 2;
  std::memcpy(&las[94], &hs, 2);
  std::memcpy(&las[96], &off, 4);
  std::memcpy(&las[235], &evlrStart, 8);
  std::memcpy(&las[243], &evlrs, 4);
  std::memcpy(&las[247], &ext, 8);
  las += std::string(40, '\0') + std::string(60, 'e');  // two points, then a 60-byte EVLR
  const std::pair<const char*, std::string> ok[] = {
      {"a.pcd", pcd2 + "DATA binary\n" + binFloats({0, 0, 0, 1, 1, 1}) + "\n"},
      {"b.pcd", pcd2 + "DATA ascii\n0 0 0\n1 1 1\n\n\n"},
      {"c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n# end\n\n"},
      {"d.ply", plyHeader("ascii", 2, "property uchar red\nproperty char c\nproperty uint u\n") + "0 0 0 255 -128 4294967295\n1 1 1 0 127 0\n"},
      {"e.las", las},
  };
  for (const auto& [name, content] : ok) {
    const std::string path = dir + "/" + name;
    test::writeText(path, content);
    const auto r = test::runMscale("info '" + path + "'");
    EXPECT_EQ(r.exitCode, 0) << name << ": " << r.err;
  }
}

TEST(BadInput, DuplicatesAndHugeCoordinatesAreData) {
  // Not errors: duplicate points and coordinates near 1e7 load exactly.
  const auto dir = test::tempDir("bad");
  test::writeText(dir + "/d.xyz", "1e7 1e7 1e7\n1e7 1e7 1e7\n10000000.001 9999999.999 1e7\n");
  const auto r = test::runMscale("info --json '" + dir + "/d.xyz'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"points\": 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("10000000.001"), std::string::npos) << r.out;
}

TEST(BadInput, NanPointsAreDroppedAndCounted) {
  const auto dir = test::tempDir("bad");
  test::writeText(dir + "/n.xyz", "0 0 0\nnan 0 0\n1 1 1\n");
  const auto r = test::runMscale("info --json '" + dir + "/n.xyz'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"points\": 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"nan_dropped\": 1"), std::string::npos) << r.out;
}

TEST(BadInput, UsageErrors) {
  auto r = test::runMscale("info");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err, "mscale info: error: missing argument FILE (see --help)\n");  // the command named once
  r = test::runMscale("info --bogus x");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err, "mscale info: error: unknown option '--bogus' (see --help)\n");
  r = test::runMscale("frobnicate");
  EXPECT_EQ(r.exitCode, 2);
  r = test::runMscale("info --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("usage: mscale info"), std::string::npos);
}

TEST(BadInput, NormalsOnBadInputLeavesNoOutput) {
  const auto dir = test::tempDir("bad");
  test::writeText(dir + "/t.ply", plyHeader("ascii", 3) + "0 0 0\n1 1 1\n");
  const auto r = test::runMscale("normals '" + dir + "/t.ply' -o '" + dir + "/out.h5' --quiet");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_FALSE(test::fileExists(dir + "/out.h5"));
  EXPECT_FALSE(test::fileExists(dir + "/out.h5.part"));
}

TEST(BadInput, UnwritableOutputIsAnIoFailure) {
  const auto dir = test::tempDir("bad");
  test::writeText(dir + "/ok.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0\n2 2 0\n2 0 0\n0 2 0\n");
  const auto r = test::runMscale("normals '" + dir + "/ok.xyz' -o /proc/nonexistent/dir/out.h5 --quiet");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("/proc/nonexistent/dir/out.h5"), std::string::npos) << r.err;
}

TEST(BadInput, BadOptionCombinationsAreRefusedUpFront) {
  const auto dir = test::tempDir("bad");
  test::writeText(dir + "/ok.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  auto r = test::runMscale("normals '" + dir + "/ok.xyz' -o '" + dir + "/o.h5' --radius 1 --max-radius 2");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("exclude each other"), std::string::npos) << r.err;
  r = test::runMscale("normals '" + dir + "/ok.xyz' -o '" + dir + "/o.txt'");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(".h5 or .ply"), std::string::npos) << r.err;
  r = test::runMscale("normals '" + dir + "/ok.xyz' -o '" + dir + "/o.h5' --memory 12Q");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_FALSE(test::fileExists(dir + "/o.h5"));
}
