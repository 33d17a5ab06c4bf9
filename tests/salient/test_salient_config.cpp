// The configuration `mscale salient` stores is every value it used, and is itself a --config.
#include <gtest/gtest.h>

#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"
#include "volume/lathe.h"

using namespace mscale;

TEST(SalientCli, StoresTheValuesItUsedAsAReusableConfig) {
  const std::string dir = test::tempDir("salient-config");
  io::writeScan(dir + "/s.ply", lathe::sphere(1.0, 24));
  test::writeText(dir + "/c.toml", "[salient]\nw_size = 2.5\nspin_width = 8\nvoxels_per_radius = 8\nview_resolution = 32\n"
                                   "render_resolution = 32\n");
  auto r = test::runMscale("salient " + dir + "/s.ply -o " + dir + "/a --radii 0.3 --viewpoints 4 --config " + dir +
                           "/c.toml --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string config = io::StoreReader(dir + "/a/curvature.h5").stringAttribute("/", "config");
  for (const char* line : {"radii = [0.3]\n", "viewpoints = 4\n", "[salient]\n", "w_size = 2.5\n", "spin_width = 8\n",
                           "w_curvature = 1\n", "k_max = 8\n", "voxels_per_radius = 8\n"})
    EXPECT_NE(config.find(line), std::string::npos) << line << " in\n" << config;
  test::writeText(dir + "/echo.toml", config);
  r = test::runMscale("salient " + dir + "/s.ply -o " + dir + "/b --radii 0.3 --viewpoints 4 --config " + dir +
                      "/echo.toml --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(test::readText(dir + "/b/features_s0.json"), test::readText(dir + "/a/features_s0.json"));
}
