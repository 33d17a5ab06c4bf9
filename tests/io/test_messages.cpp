// What the CLI says: one "mscale CMD: error:" prefix, sentences for names without an extension,
// the normals synth cannot put in a LAS file, and what curvature and salient accept.
#include <gtest/gtest.h>

#include "support/test_support.h"

using namespace mscale;

TEST(Messages, OnePrefixPerError) {
  const auto dir = test::tempDir("messages");
  test::writeText(dir + "/t.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const struct {
    std::string args, message;
  } cases[] = {
      {"simplify '" + dir + "/t.off' -o '" + dir + "/s.ply'", "mscale simplify: error: --faces F is required\n"},
      {"normals '" + dir + "/t.off'", "mscale normals: error: -o OUT is required\n"},
      {"synth cube -o '" + dir + "/c.ply'", "mscale synth: error: unknown shape 'cube'"},
      {"analyze '" + dir + "/t.off' -o '" + dir + "/a.h5' --scale-min 3x --scale-max 2x", "mscale analyze: error: need 0 < --scale-min"},
      {"export '" + dir + "/none.h5' -o '" + dir + "/e.ply'", "mscale export: error: " + dir + "/none.h5: cannot open"},
  };
  for (const auto& c : cases) {
    const auto r = test::runMscale(c.args);
    EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << c.args << ": expected to start with '" << c.message << "', got\n" << r.err;
    EXPECT_EQ(r.err.find("error: mscale"), std::string::npos) << r.err;
  }
}

TEST(Messages, OutputNamesWithoutAnExtensionGetASentence) {
  const auto dir = test::tempDir("messages");
  test::expectRefused("synth sphere -n 10 -o '" + dir + "/points' --quiet",
                      "the file name has no extension, and synth chooses the format by it: name the file .ply, .pcd, .las or .xyz");
  EXPECT_FALSE(test::fileExists(dir + "/points"));
  test::writeText(dir + "/p.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n");
  test::expectRefused("normals '" + dir + "/p.xyz' -o '" + dir + "/n'", "the output must end in .h5 or .ply");
}

TEST(Messages, SynthToLasSaysItDropsTheNormals) {
  const auto dir = test::tempDir("messages");
  for (const char* quiet : {"", " --quiet"}) {
    const auto r = test::runMscale("synth sphere -n 50 -o '" + dir + "/s.las'" + quiet);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("s.las: LAS has no normal field, so the exact normals are dropped"), std::string::npos) << r.err;
  }
  const auto r = test::runMscale("synth sphere -n 50 -o '" + dir + "/s.ply' --quiet");
  EXPECT_EQ(r.err.find("normal"), std::string::npos) << "nothing is dropped in a PLY: " << r.err;
}

TEST(Messages, CurvatureAndSalientHelpSayWhatTheyAccept) {
  const auto c = test::runMscale("curvature --help");
  EXPECT_EQ(c.exitCode, 0);
  for (const char* s : {"a closed triangle mesh", "an open mesh", "an oriented point cloud", "--engine vdb takes closed meshes only"})
    EXPECT_NE(c.out.find(s), std::string::npos) << s << " in\n" << c.out;
  const auto s = test::runMscale("salient --help");
  EXPECT_EQ(s.exitCode, 0);
  for (const char* t : {"closed or open", "Point clouds are refused"})
    EXPECT_NE(s.out.find(t), std::string::npos) << t << " in\n" << s.out;
}
