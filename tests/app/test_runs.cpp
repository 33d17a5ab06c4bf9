// The library's file-to-file runs as a C++ program calls them (README "Using mscale from C++").
#include <gtest/gtest.h>

#include <filesystem>

#include "mscale/app/analyze_run.h"
#include "mscale/app/normals_run.h"
#include "mscale/core/run_context.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;

// Default EngineOptions have no work folder: the runs take OUT.work, as the CLI does (the
// README's snippet threw "engine: no work folder given"), and remove it when OUT is whole.
TEST(AppRuns, DefaultEngineOptionsWorkBesideTheOutput) {
  const auto dir = test::tempDir("app_runs");
  io::writeScan(dir + "/sheet.ply", test::attributedSheet(30, 0.01));
  const RunContext context(1);
  const engine::EngineOptions engine;
  multiscale::AnalyzeParams params;
  params.scales = 4;
  const auto report = app::runAnalyze(context, dir + "/sheet.ply", dir + "/sheet.h5", params, engine, "test");
  EXPECT_EQ(report.points, 900u);
  EXPECT_EQ(io::StoreReader(dir + "/sheet.h5").intAttribute("/", "complete"), 1);
  EXPECT_FALSE(test::fileExists(dir + "/sheet.h5.work"));
  fit::NormalParams np;
  np.recompute = true;
  const auto normals = app::runNormals(context, dir + "/sheet.ply", dir + "/n.h5", np, engine, "test");
  EXPECT_EQ(normals.stable + normals.unstable + normals.undefined, 900u);
  EXPECT_FALSE(test::fileExists(dir + "/n.h5.work"));
}

// A plan with default EngineOptions puts its scratch in the temporary folder, not ".plan" in
// the current one, and leaves nothing behind.
TEST(AppRuns, APlanWithDefaultEngineOptionsLeavesNothingInTheCurrentFolder) {
  const auto dir = test::tempDir("app_plan");
  io::writeScan(dir + "/sheet.ply", test::attributedSheet(30, 0.01));
  const auto here = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  const RunContext context(1);
  fit::NormalParams np;
  np.recompute = true;
  const auto figures = app::planNormals(context, dir + "/sheet.ply", np, engine::EngineOptions{}, 2);
  std::filesystem::current_path(here);
  EXPECT_GT(figures.tiles, 0u);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"sheet.ply"});
}
