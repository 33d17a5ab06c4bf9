#include <gtest/gtest.h>

#include "mscale/io/scan_reader.h"
#include "support/test_support.h"

using namespace mscale;

TEST(PlyReader, AsciiMinimal) {
  const auto dir = test::tempDir("ply");
  test::writeText(dir + "/a.ply",
                  "ply\nformat ascii 1.0\ncomment hi\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nproperty uchar intensity\nelement face 1\nproperty list uchar int vertex_indices\n"
                  "end_header\n0 0 0 1\n1 0 0 2\n0 1 0 3\n3 0 1 2\n");
  io::ScanHeader h;
  PointSet p = io::readScan(dir + "/a.ply", &h);
  ASSERT_EQ(p.size(), 3u);
  ASSERT_EQ(p.faces.size(), 1u);
  ASSERT_EQ(p.attributes.size(), 1u);
  EXPECT_EQ(p.attributes[0].values[2], 3.0);
  EXPECT_EQ(p.position(1)[0], 1.0);
}
