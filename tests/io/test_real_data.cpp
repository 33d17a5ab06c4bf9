// Every file of ../shared/data loads with the counts its README gives; bounds and spacing
// were measured once with `mscale info --json` (2026-12-12) and are kept with tolerances.
#include <gtest/gtest.h>

#include <cmath>

#include "mscale/io/scan_reader.h"
#include "mscale/spatial/kd_tree.h"
#include "mscale/spatial/spacing.h"
#include "support/test_support.h"

using namespace mscale;

struct RealFile {
  const char* path;
  uint64_t points, faces, nanDropped;
  const char* format;
  bool normals;
  double minX, maxZ;  // two bounds, measured
  std::vector<std::string> attributes;
};

class RealData : public ::testing::TestWithParam<RealFile> {};

TEST_P(RealData, CountsBoundsAttributes) {
  const RealFile& f = GetParam();
  MSCALE_REQUIRE_DATA(path, f.path);
  io::ScanHeader h;
  uint64_t nan = 0;
  const PointSet p = io::readScan(path, &h, &nan);
  EXPECT_EQ(p.size(), f.points);
  EXPECT_EQ(p.faces.size(), f.faces);
  EXPECT_EQ(nan, f.nanDropped);
  EXPECT_EQ(h.format, f.format);
  EXPECT_EQ(h.hasNormals, f.normals);
  const Bounds3 b = p.bounds();
  EXPECT_NEAR(b.min[0], f.minX, 1e-6 * std::max(1.0, std::fabs(f.minX)));
  EXPECT_NEAR(b.max[2], f.maxZ, 1e-6 * std::max(1.0, std::fabs(f.maxZ)));
  std::vector<std::string> names;
  for (const auto& a : h.attributes) names.push_back(a.first);
  EXPECT_EQ(names, f.attributes);
  for (double v : p.positions) ASSERT_TRUE(std::isfinite(v));
  io::validateFaces(path, p.faces, p.size());
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealData,
    ::testing::Values(
        RealFile{"meshes/bun_zipper.ply", 35947, 69451, 0, "ply", false, -0.0946899, 0.0587997, {"confidence", "intensity"}},
        RealFile{"meshes/armadillo_50k.obj", 49990, 99976, 0, "obj", false, -63.497261, 57.696472, {}},
        RealFile{"meshes/igea_tristrips.ply", 134345, 268686, 0, "ply", false, -0.034556001424789429, 0.049538001418113708, {}},
        RealFile{"meshes/horse.ply", 48485, 96966, 0, "ply", true, -0.042003002017736435, 0.076418004930019379, {}},
        RealFile{"meshes/fandisk.obj", 6475, 12946, 0, "obj", false, 0, 0, {}},
        RealFile{"meshes/gargoyle_10k.off", 10002, 20000, 0, "off", false, -0.28542697429656982, 0.26453107595443731, {}},
        RealFile{"faces/neutral.ply", 7118, 14037, 0, "ply", false, -45.285309, 1339.7581, {}},
        RealFile{"faces/smile.ply", 7118, 14037, 0, "ply", false, -45.815426, 1338.5663, {}},
        RealFile{"faces/disgust.ply", 7118, 14037, 0, "ply", false, -41.519024, 1337.2076, {}},
        RealFile{"faces/surprise.ply", 7118, 14037, 0, "ply", false, -41.864277, 1335.2943, {}},
        RealFile{"scans/lone-star.las", 518862, 0, 0, "las", false, 515368.60225, 2338.5755,
                 {"intensity", "return_number", "number_of_returns", "classification", "point_source_id", "gps_time"}},
        RealFile{"scans/office1_kinect.pcd", 254456, 0, 52744, "pcd", false, -2.6454761028289795, 5.3639998435974121,
                 {"red", "green", "blue"}},
        RealFile{"scans/csite1_airborne_utm.pcd", 522674, 0, 0, "pcd", false, 512049.5, 426.82000732421875, {}}),
    [](const ::testing::TestParamInfo<RealFile>& i) {
      std::string n = i.param.path;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(RealData, BunnyRangeScansTotal) {
  MSCALE_REQUIRE_DATA(conf, "scans/bunny-range/bun.conf");
  const char* names[] = {"bun000", "bun045", "bun090", "bun180", "bun270", "bun315", "chin", "ear_back", "top2", "top3"};
  const uint64_t counts[] = {40256, 40097, 30379, 40251, 31701, 35336, 37738, 32193, 38298, 36023};
  uint64_t total = 0;
  for (int i = 0; i < 10; ++i) {
    const PointSet p = io::readScan(test::dataFile(std::string("scans/bunny-range/") + names[i] + ".ply"));
    EXPECT_EQ(p.size(), counts[i]) << names[i];
    EXPECT_TRUE(p.faces.empty()) << names[i];  // range_grid is skipped, not taken for faces
    total += p.size();
  }
  EXPECT_EQ(total, 362272u);
}

TEST(RealData, KinectViewpointAndUtmPrecision) {
  MSCALE_REQUIRE_DATA(kinect, "scans/office1_kinect.pcd");
  io::ScanHeader h;
  io::readScan(kinect, &h);
  ASSERT_TRUE(h.viewpoint.has_value());  // organized: the default VIEWPOINT is the sensor
  EXPECT_EQ(h.height, 480u);
  MSCALE_REQUIRE_DATA(utm, "scans/csite1_airborne_utm.pcd");
  const PointSet p = io::readScan(utm, &h);
  EXPECT_FALSE(h.viewpoint.has_value());
  // float32 UTM coordinates keep their exact float values in double.
  for (size_t i = 0; i < 1000; ++i) EXPECT_EQ(p.positions[i], double(float(p.positions[i])));
  // Spacing of the whole airborne scan, measured once (2026-12-12): 1.8747 m. The streamed
  // estimate of `mscale info` (a 1-in-4 sample, rescaled) gave 1.753 m: within 7%.
  const double s = spatial::spacingOfPoints(p.positions.data(), p.size());
  EXPECT_NEAR(s, 1.8747, 0.01);
}

TEST(RealData, BunnyConfRegistersTheRangeScans) {
  MSCALE_REQUIRE_DATA(conf, "scans/bunny-range/bun.conf");
  io::ScanHeader h;
  const PointSet all = io::readScan(conf, &h);
  EXPECT_EQ(h.format, "conf");
  ASSERT_EQ(all.size(), 362272u);
  // bun000 has the identity pose; bun045 overlaps it. Measured 2026-12-12: the median distance
  // from bun045's points to the nearest bun000 point is 0.33 mm registered (below the 0.67 mm
  // spacing), 29 mm raw.
  const size_t n0 = 40256, n45 = 40097;
  spatial::KdTree tree(all.positions.data(), nullptr, n0);
  const PointSet raw45 = io::readScan(test::dataFile("scans/bunny-range/bun045.ply"));
  std::vector<double> reg, unreg;
  std::vector<spatial::Neighbor> nb;
  for (size_t i = 0; i < n45; i += 20) {
    tree.knn(all.position(n0 + i), 1, INFINITY, nb);
    reg.push_back(std::sqrt(nb[0].d2));
    tree.knn(raw45.position(i), 1, INFINITY, nb);
    unreg.push_back(std::sqrt(nb[0].d2));
  }
  std::nth_element(reg.begin(), reg.begin() + long(reg.size() / 2), reg.end());
  std::nth_element(unreg.begin(), unreg.begin() + long(unreg.size() / 2), unreg.end());
  const double medReg = reg[reg.size() / 2], medUnreg = unreg[unreg.size() / 2];
  std::printf("bun045 -> bun000 median nearest distance: registered %.6g, raw %.6g\n", medReg, medUnreg);
  EXPECT_LT(medReg, 0.0005);
  EXPECT_GT(medUnreg, 20 * medReg);
  // The registered scans span the reconstructed bunny's box (bun_zipper.ply) within 1 cm.
  const Bounds3 b = all.bounds();
  EXPECT_NEAR(b.min[1], 0.0329874, 0.01);
  EXPECT_NEAR(b.max[1], 0.187321, 0.01);
}
