// `mscale curvature` end to end on a real closed mesh (fandisk), its export to PLY, and the
// refusal of an open mesh (bun_zipper has holes) and of bad radii.
#include <gtest/gtest.h>

#include "mscale/io/hdf5_store.h"
#include "lathe.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;

TEST(CurvatureCli, WritesTheStoreAndExportsToPly) {
  MSCALE_REQUIRE_DATA(path, "meshes/fandisk.obj");
  const std::string dir = test::tempDir("curvature");
  const auto r = test::runMscale("curvature " + path + " -o " + dir + "/f.h5 --radii 0.05,0.1 --voxels-per-radius 16 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::StoreReader s(dir + "/f.h5");
  EXPECT_EQ(s.dims("/curvature/k1"), (std::vector<uint64_t>{6475, 2}));
  EXPECT_EQ(s.dims("/curvature/dir1"), (std::vector<uint64_t>{6475, 2, 3}));
  const auto radii = s.readDouble("/curvature/radii");
  ASSERT_EQ(radii.size(), 2u);
  EXPECT_NEAR(radii[1] / radii[0], 2.0, 1e-12);
  const auto k1 = s.readDouble("/curvature/k1"), k2 = s.readDouble("/curvature/k2");
  const auto status = s.readDouble("/curvature/status");
  size_t ok = 0;
  for (size_t i = 0; i < k1.size(); ++i) {
    EXPECT_GE(k1[i], k2[i]);
    ok += status[i] == 0;
  }
  EXPECT_EQ(ok, k1.size());  // a closed mesh: every ball meets the boundary
  ASSERT_EQ(test::runMscale("export " + dir + "/f.h5 -o " + dir + "/f.ply --field k1,k2,mean --scale 1").exitCode, 0);
  const PointSet p = io::readScan(dir + "/f.ply");
  EXPECT_EQ(p.size(), 6475u);
  EXPECT_EQ(p.faces.size(), 12946u);
  ASSERT_NE(p.attribute("k1_r0.1"), nullptr) << "named by the radius as given (unit box)";
}

TEST(CurvatureCli, ExportNamesFieldsByTheRadiusAsGivenAndKeepsStatusAnInteger) {
  const std::string dir = test::tempDir("curvature-export");
  io::writeScan(dir + "/s.ply", lathe::sphere(2.0, 48));
  auto r = test::runMscale("curvature " + dir + "/s.ply -o " + dir + "/u.h5 --radii 0.25,0.5 --voxels-per-radius 8 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = test::runMscale("export " + dir + "/u.h5 -o " + dir + "/u.ply --field k1,status --scale 1");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::ScanHeader h;
  const PointSet u = io::readScan(dir + "/u.ply", &h);
  ASSERT_NE(u.attribute("k1_r0.5"), nullptr);
  ASSERT_NE(u.attribute("status_r0.5"), nullptr);
  EXPECT_EQ(u.attribute("status_r0.5")->type, ScalarType::UInt8);
  const auto k1 = io::StoreReader(dir + "/u.h5").readDouble("/curvature/k1");
  for (size_t v = 0; v < u.size(); v += 50) EXPECT_EQ(u.attribute("k1_r0.5")->values[v], k1[2 * v + 1]);
  bool comment = false;
  for (const auto& c : h.comments) comment = comment || c.rfind("k1_r0.5: /curvature/k1 at radius 0.5 (unit box; 1 input units), radius index 1 of 2", 0) == 0;
  EXPECT_TRUE(comment) << "the header says which radius";
  // Absolute radii keep their own values in the names.
  r = test::runMscale("curvature " + dir + "/s.ply -o " + dir + "/a.h5 --radii 0.4 --absolute --voxels-per-radius 8 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_EQ(test::runMscale("export " + dir + "/a.h5 -o " + dir + "/a.ply --field mean --scale 0").exitCode, 0);
  EXPECT_NE(io::readScan(dir + "/a.ply").attribute("mean_r0.4"), nullptr);
}

TEST(CurvatureCli, OpenMeshesFlagBallsPastTheBoundary) {
  // bun_zipper has five holes (the base and four small ones): the balls that reach them are
  // flagged 3, the rest are 0.
  MSCALE_REQUIRE_DATA(path, "meshes/bun_zipper.ply");
  const std::string dir = test::tempDir("curvature-open");
  const auto r = test::runMscale("curvature " + path + " -o " + dir + "/b.h5 --radii 0.05 --voxels-per-radius 16 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  io::StoreReader s(dir + "/b.h5");
  const auto status = s.readDouble("/curvature/status");
  size_t ok = 0, unreliable = 0;
  for (double x : status) ok += x == 0, unreliable += x == 3;
  EXPECT_GT(ok, status.size() * 8 / 10);
  EXPECT_GT(unreliable, 100u);
}

TEST(CurvatureCli, RefusesCloudsNonManifoldMeshesAndBadRadii) {
  MSCALE_REQUIRE_DATA(path, "meshes/bun_zipper.ply");
  const std::string dir = test::tempDir("curvature-bad");
  test::writeText(dir + "/pts.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  test::expectRefused("curvature " + dir + "/pts.xyz -o " + dir + "/o.h5", "no faces");
  test::writeText(dir + "/nm.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  test::expectRefused("curvature " + dir + "/nm.off -o " + dir + "/o.h5", "nm.off");
  // Empty, and every vertex at one place (no extent to normalise by).
  test::writeText(dir + "/empty.off", "OFF\n0 0 0\n");
  test::expectRefused("curvature " + dir + "/empty.off -o " + dir + "/o.h5", "empty.off");
  test::writeText(dir + "/point.off", "OFF\n4 4 0\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n3 0 1 2\n3 0 3 1\n3 1 3 2\n3 2 3 0\n");
  test::expectRefused("curvature " + dir + "/point.off -o " + dir + "/o.h5", "point.off");
  EXPECT_FALSE(test::fileExists(dir + "/o.h5"));
  test::expectRefused("curvature " + path + " -o " + dir + "/b.h5 --radii 0.1,x", "'x'");
  // Refused before any work, no output: a ball past the unit box, a lattice that could not be
  // held, the OpenVDB engine on an open mesh.
  test::expectRefused("curvature " + path + " -o " + dir + "/b.h5 --radii 0.1,3", "radius 3 is larger than the unit box");
  test::expectRefused("curvature " + path + " -o " + dir + "/b.h5 --radii 0.1,0.0001",
                      "radius 0.0001 (unit box) needs a lattice of");
  test::expectRefused("curvature " + path + " -o " + dir + "/b.h5 --engine vdb", "--engine vdb needs a closed mesh");
  EXPECT_FALSE(test::fileExists(dir + "/b.h5"));
}
