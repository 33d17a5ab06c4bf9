// Issue 14 §1: the up-front refusals. An output that is an input, a refused --resume, options
// checked only after work, unwritable or folder outputs, --max-radius 0, --memory beyond the
// machine, and two runs on one output: each is refused with exit 2 (1 for an unwritable
// folder) before anything is written, and leaves nothing behind.
#include <gtest/gtest.h>

#include <array>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;
namespace fs = std::filesystem;

namespace {

std::string q(const std::string& p) { return "'" + p + "'"; }

/// A synthetic sphere with normals (synth writes exact ones).
std::string sphere(const std::string& dir, int n, const std::string& name = "s.ply") {
  const std::string p = dir + "/" + name;
  const auto r = test::runMscale("synth sphere -n " + std::to_string(n) + " -o " + q(p));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return p;
}

/// A grid without normals: analyze runs its normals stage first.
std::string grid(const std::string& dir) {
  std::string text;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      text += std::to_string(0.01 * i) + " " + std::to_string(0.01 * j) + " " + std::to_string(0.002 * ((i * j) % 5)) + "\n";
  const std::string p = dir + "/g.xyz";
  test::writeText(p, text);
  return p;
}

/// Sets `path`'s time stamps to `ref`'s modification time plus `seconds` (negative: older).
void stampRelativeTo(const std::string& path, const std::string& ref, long seconds) {
  struct stat st;
  ASSERT_EQ(::stat(ref.c_str(), &st), 0) << ref;
  struct timespec t = st.st_mtim;
  t.tv_sec += seconds;
  const struct timespec times[2] = {t, t};
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0) << path;
}

/// A grid scan g and another small scan, and the normals pass an interrupted `analyze g -o out`
/// would have left (made here by `mscale normals`): {g, other, out, out.normals.ply}.
std::array<std::string, 4> normalsPassOfAGrid(const std::string& name) {
  const auto dir = test::tempDir(name);
  const std::string g = grid(dir), other = dir + "/other.xyz", out = dir + "/a.h5", normals = out + ".normals.ply";
  test::writeText(other, "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0.1\n");
  EXPECT_EQ(test::runMscale("normals " + q(g) + " -o " + q(normals) + " --recompute --quiet").exitCode, 0);
  return {g, other, out, normals};
}

/// A closed triangle mesh (octahedron) as ASCII PLY.
std::string octahedron(const std::string& dir) {
  const std::string p = dir + "/m.ply";
  test::writeText(p,
                  "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 8\nproperty list uchar int vertex_indices\nend_header\n"
                  "1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
                  "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n");
  return p;
}

/// Every file under `dir` with its bytes.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[e.path().string()] = test::readText(e.path().string());
  return files;
}

}  // namespace

TEST(Refusals, AnOutputThatIsAnInputIsRefusedBeforeAnyWork) {
  const auto dir = test::tempDir("refuse-same");
  const std::string s = sphere(dir, 2000);
  const std::string before = test::readText(s);
  // normals x.ply -o x.ply, through ./ and through a symlink.
  test::expectRefused("normals " + q(s) + " -o " + q(s) + " --quiet", "is the same file as the input");
  test::expectRefused("normals " + q(s) + " -o " + q(dir + "/./s.ply") + " --quiet", "is the same file as the input");
  fs::create_symlink(s, dir + "/link.ply");
  test::expectRefused("normals " + q(s) + " -o " + q(dir + "/link.ply") + " --quiet", "the input " + s);
  // analyze IN -o OUT.h5 where OUT.h5 is IN (a symlink).
  fs::create_symlink(s, dir + "/s.h5");
  test::expectRefused("analyze " + q(s) + " -o " + q(dir + "/s.h5") + " --quiet", "is the same file as the input");
  EXPECT_EQ(test::readText(s), before) << "the input was changed";
  EXPECT_FALSE(test::fileExists(dir + "/s.h5.work"));
  // export an.h5 -o x.ply where x.ply -> an.h5; edit an.h5 --h5 an.h5; scales --json / --plot.
  const std::string an = dir + "/an.h5";
  ASSERT_EQ(test::runMscale("normals " + q(s) + " -o " + q(an) + " --quiet").exitCode, 0);
  const std::string store = test::readText(an);
  fs::create_symlink(an, dir + "/x.ply");
  test::expectRefused("export " + q(an) + " -o " + q(dir + "/x.ply"), "the input " + an);
  test::expectRefused("edit " + q(an) + " --gains 1,1 -o " + q(dir + "/e.ply") + " --h5 " + q(an) + " --quiet",
                      "--h5 " + an + " is the same file as the input");
  EXPECT_FALSE(test::fileExists(dir + "/e.ply"));
  fs::create_symlink(an, dir + "/j.json");
  fs::create_symlink(an, dir + "/p.svg");
  test::expectRefused("scales " + q(an) + " --json " + q(dir + "/j.json") + " --quiet", "--json");
  test::expectRefused("scales " + q(an) + " --plot " + q(dir + "/p.svg") + " --quiet", "--plot");
  EXPECT_EQ(test::readText(an), store);
  // Mesh subcommands: simplify m.ply -o m.ply; curvature, igss into a symlink to the mesh.
  const std::string m = octahedron(dir);
  const std::string mesh = test::readText(m);
  test::expectRefused("simplify " + q(m) + " -o " + q(m) + " --faces 4 --plain --quiet", "is the same file as the input");
  fs::create_symlink(m, dir + "/m.h5");
  test::expectRefused("curvature " + q(m) + " -o " + q(dir + "/m.h5") + " --radii 0.1 --quiet", "the input " + m);
  test::expectRefused("igss " + q(m) + " -o " + q(dir + "/m.h5") + " --quiet", "the input " + m);
  // salient: an input among the files of its output folder.
  fs::create_directories(dir + "/sal");
  fs::create_symlink(m, dir + "/sal/curvature.h5");
  test::expectRefused("salient " + q(m) + " -o " + q(dir + "/sal") + " --quiet", "the input " + m);
  EXPECT_FALSE(test::fileExists(dir + "/sal/salient.lock"));
  // A refused salient run removes the folders it made for its output.
  test::expectRefused("salient " + q(dir + "/none.ply") + " -o " + q(dir + "/new/sub") + " --quiet", "none.ply");
  EXPECT_FALSE(test::fileExists(dir + "/new"));
  EXPECT_EQ(test::readText(m), mesh);
}

TEST(Refusals, ARefusedResumeKeepsTheJournalAndLeavesNoTempFile) {
  const auto dir = test::tempDir("refuse-resume");
  const std::string in = sphere(dir, 60000);
  const std::string out = dir + "/a.h5", work = out + ".work";
  const auto run = test::signalOnceJournaled({"analyze", in, "-o", out, "--quiet", "--tile-points", "300", "--threads", "1",
                                              "--scale-max", "4x"},
                                             work + "/journal", 2, SIGKILL);
  ASSERT_TRUE(run.sent) << "the run finished before it could be killed";
  ASSERT_FALSE(test::fileExists(out));
  // A SIGKILL may leave the scan's copy beside the folder; the refused resume must not add one.
  ::unlink((work + ".points.tmp").c_str());
  const auto before = snapshot(work);
  ASSERT_TRUE(before.count(work + "/journal"));
  const std::string args = " --quiet --tile-points 300 --threads 1 --scale-max 4x --resume";
  // Another --scales: refused, the folder byte-identical.
  test::expectRefused("analyze " + q(in) + " -o " + q(out) + args + " --scales 10", "belongs to a different run (its signature was");
  EXPECT_EQ(snapshot(work), before) << "a refused --resume changed the journal";
  EXPECT_FALSE(test::fileExists(work + ".points.tmp"));
  // An edited input (here: its time stamp): refused too; then the time stamp is put back.
  struct stat st;
  ASSERT_EQ(::stat(in.c_str(), &st), 0);
  ASSERT_EQ(test::runMscale("synth sphere -n 60000 -o " + q(in)).exitCode, 0);
  test::expectRefused("analyze " + q(in) + " -o " + q(out) + args, "belongs to a different run (its identity was");
  EXPECT_EQ(snapshot(work), before);
  EXPECT_FALSE(test::fileExists(work + ".points.tmp"));
  const struct timespec times[2] = {st.st_atim, st.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, in.c_str(), times, 0), 0);
  // The right --resume continues and completes.
  const auto r = test::runMscale("analyze " + q(in) + " -o " + q(out) + " --tile-points 300 --threads 1 --scale-max 4x --resume");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("resuming:"), std::string::npos) << r.err;
  EXPECT_TRUE(test::fileExists(out));
  EXPECT_FALSE(test::fileExists(work));
}

TEST(Refusals, ScaleBoundsAreCheckedBeforeTheNormalsPass) {
  const auto dir = test::tempDir("refuse-scales");
  const std::string g = grid(dir), out = dir + "/a.h5";
  test::expectRefused("analyze " + q(g) + " -o " + q(out) + " --scale-min 0.5 --scale-max 0.1 --quiet", "--scale-min");
  test::expectRefused("analyze " + q(g) + " -o " + q(out) + " --scale-min 8x --scale-max 3x --quiet", "--scale-min");
  // A length against a multiple of the spacing compares after the normals pass, which is removed.
  test::expectRefused("analyze " + q(g) + " -o " + q(out) + " --scale-min 50 --scale-max 3x --quiet",
                      "(got --scale-min 50 and --scale-max 3x = ");
  EXPECT_FALSE(test::fileExists(out + ".normals.ply"));
  EXPECT_FALSE(test::fileExists(out + ".normals.ply.work"));
  EXPECT_FALSE(test::fileExists(out));
  EXPECT_FALSE(test::fileExists(out + ".work"));
}

TEST(Refusals, AResumeAfterTheInputChangedPastTheNormalsPassIsRefused) {
  const auto dir = test::tempDir("refuse-normals-resume");
  const std::string g = grid(dir), out = dir + "/a.h5", normals = out + ".normals.ply";
  // The normals pass of an interrupted analyze, then an edit of the input (a newer time stamp).
  ASSERT_EQ(test::runMscale("normals " + q(g) + " -o " + q(normals) + " --recompute --quiet").exitCode, 0);
  const std::string before = test::readText(normals);
  ASSERT_NO_FATAL_FAILURE(stampRelativeTo(g, normals, 10));
  test::expectRefused("analyze " + q(g) + " -o " + q(out) + " --resume --quiet", "changed after the normals pass");
  EXPECT_EQ(test::readText(normals), before);
  EXPECT_FALSE(test::fileExists(out));
}

TEST(Refusals, AResumeWithAnotherInputDoesNotReuseTheNormalsPass) {
  // An interrupted analyze of one scan leaves OUT.normals.ply; a --resume naming another scan
  // (older than that file, so the time stamp check passes) must not analyse the first scan's
  // points under the second one's name.
  const auto pass = normalsPassOfAGrid("refuse-normals-other");
  const std::string &g = pass[0], &other = pass[1], &out = pass[2], &normals = pass[3];
  ASSERT_TRUE(test::fileExists(normals));
  const std::string before = test::readText(normals);
  ASSERT_NO_FATAL_FAILURE(stampRelativeTo(other, normals, -10));
  test::expectRefused("analyze " + q(other) + " -o " + q(out) + " --resume --quiet", "holds the normals of");
  EXPECT_EQ(test::readText(normals), before);
  EXPECT_FALSE(test::fileExists(out));
  // The scan it was made from may resume from it.
  const auto r = test::runMscale("analyze " + q(g) + " -o " + q(out) + " --resume --scales 4 --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(Refusals, AResumedNormalsPassIsHeldToItsInputByFileIdentity) {
  // analyze's own pass records the input's device and inode ("normals pass of file D:I"); that
  // decides over the path in "mscale normals of PATH", so a moved folder still resumes and a
  // pass of another file at the same path does not.
  const auto pass = normalsPassOfAGrid("refuse-normals-id");
  const std::string &g = pass[0], &other = pass[1], &out = pass[2], &normals = pass[3];
  ASSERT_TRUE(test::fileExists(normals));
  const std::string plain = test::readText(normals);
  auto idOf = [](const std::string& path) {
    struct stat st;
    EXPECT_EQ(::stat(path.c_str(), &st), 0);
    return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  };
  // The pass with an identity comment and its "made of" path replaced.
  auto passWith = [&](const std::string& id, const std::string& madeOf) {
    std::string text = plain;
    const size_t at = text.find("comment mscale normals of ");
    ASSERT_NE(at, std::string::npos);
    const size_t end = text.find('\n', at);
    text.replace(at, end - at, "comment mscale normals of " + madeOf + "\ncomment normals pass of file " + id);
    test::writeText(normals, text);
    ASSERT_NO_FATAL_FAILURE(stampRelativeTo(normals, g, 10));  // newer than the input
  };
  passWith(idOf(other), g);
  test::expectRefused("analyze " + q(g) + " -o " + q(out) + " --resume --quiet", "holds the normals of");
  passWith(idOf(g), out + ".moved-away/g.xyz");  // a path that no longer exists
  const auto r = test::runMscale("analyze " + q(g) + " -o " + q(out) + " --resume --scales 4 --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(Refusals, EveryOutputIsCheckedBeforeAnyWork) {
  const auto dir = test::tempDir("refuse-outputs");
  const std::string s = sphere(dir, 3000), an = dir + "/an.h5";
  ASSERT_EQ(test::runMscale("analyze " + q(s) + " -o " + q(an) + " --scales 6 --quiet").exitCode, 0);
  // edit -o e.ply --h5 into a missing folder: nothing written.
  const auto r = test::runMscale("edit " + q(an) + " --gains 1,1 -o " + q(dir + "/e.ply") + " --h5 /nonexistent/x.h5 --quiet");
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/x.h5"), std::string::npos) << r.err;
  EXPECT_FALSE(test::fileExists(dir + "/e.ply"));
  // An -o that is a folder: refused up front, no work folder.
  fs::create_directories(dir + "/d.h5");
  fs::create_directories(dir + "/d.ply");
  test::expectRefused("analyze " + q(s) + " -o " + q(dir + "/d.h5") + " --scales 6 --quiet", "is a folder");
  EXPECT_FALSE(test::fileExists(dir + "/d.h5.work"));
  test::expectRefused("normals " + q(s) + " -o " + q(dir + "/d.h5") + " --quiet", "is a folder");
  test::expectRefused("export " + q(an) + " -o " + q(dir + "/d.ply"), "is a folder");
  test::expectRefused("edit " + q(an) + " --gains 1,1 -o " + q(dir + "/d.ply") + " --quiet", "is a folder");
  EXPECT_FALSE(test::fileExists(dir + "/d.h5.work"));
}

TEST(Refusals, MaxRadiusZeroAndMemoryBeyondTheMachine) {
  const auto dir = test::tempDir("refuse-values");
  const std::string s = sphere(dir, 2000), out = dir + "/n.h5";
  test::expectRefused("normals " + q(s) + " -o " + q(out) + " --max-radius 0 --quiet", "--max-radius 0: must be > 0");
  test::expectRefused("normals " + q(s) + " -o " + q(out) + " --max-radius -1 --quiet", "--max-radius");
  test::expectRefused("normals " + q(s) + " -o " + q(out) + " --memory 1000T --quiet", "physical memory");
  test::expectRefused("analyze " + q(s) + " -o " + q(dir + "/a.h5") + " --memory 1000T --quiet", "physical memory");
  EXPECT_FALSE(test::fileExists(out));
  EXPECT_FALSE(test::fileExists(out + ".work"));
}

TEST(Refusals, AConfigWithoutTheSubcommandsTableIsRefusedByEverySubcommand) {
  // One rule for normals, analyze and salient: the file must have the subcommand's table.
  // Before, each ran on its defaults (analyze given salient.toml ran a default analysis).
  const auto dir = test::tempDir("refuse-config");
  const std::string s = sphere(dir, 2000), m = octahedron(dir);
  const std::string salientToml = std::string(MSCALE_SOURCE_DIR) + "/configs/salient.toml";
  const std::string analyzeToml = std::string(MSCALE_SOURCE_DIR) + "/configs/analyze.toml";
  test::writeText(dir + "/typo.toml", "[normal]\nk = 8\n");
  test::writeText(dir + "/flat.toml", "k = 8\n");
  test::expectRefused("normals " + q(s) + " -o " + q(dir + "/n.h5") + " --quiet --config " + q(dir + "/typo.toml"),
                      dir + "/typo.toml: no [normals] table, so it sets nothing for `mscale normals` (its tables: [normal])");
  test::expectRefused("normals " + q(s) + " -o " + q(dir + "/n.h5") + " --quiet --config " + q(dir + "/flat.toml"),
                      dir + "/flat.toml: no [normals] table");
  test::expectRefused("analyze " + q(s) + " -o " + q(dir + "/a.h5") + " --quiet --config " + q(salientToml),
                      "no [analyze] table, so it sets nothing for `mscale analyze` (its tables: [salient])");
  test::expectRefused("salient " + q(m) + " -o " + q(dir + "/sal") + " --quiet --config " + q(analyzeToml),
                      "no [salient] table, so it sets nothing for `mscale salient` (its tables: [analyze])");
  for (const char* out : {"/n.h5", "/a.h5", "/sal"}) {
    EXPECT_FALSE(test::fileExists(dir + out)) << out;
    EXPECT_FALSE(test::fileExists(dir + out + ".work")) << out;
  }
  // The subcommand's own shipped file is accepted, an empty table too.
  test::writeText(dir + "/empty.toml", "[normals]\n");
  EXPECT_EQ(test::runMscale("normals " + q(s) + " -o " + q(dir + "/n.h5") + " --quiet --config " + q(dir + "/empty.toml")).exitCode, 0);
}

TEST(Refusals, ASecondRunOnTheSameOutputNamesTheHolder) {
  const auto dir = test::tempDir("refuse-lock");
  const std::string s = sphere(dir, 2000), out = dir + "/n.h5";
  {
    io::OutputLock held(out);  // this process plays the first run
    EXPECT_NE(test::readText(out + ".lock").find(std::to_string(getpid())), std::string::npos);
    const auto r = test::runMscale("normals " + q(s) + " -o " + q(out) + " --quiet");
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("another mscale run (pid " + std::to_string(getpid()) + ")"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("nothing was damaged"), std::string::npos) << r.err;
    EXPECT_FALSE(test::fileExists(out));
    EXPECT_FALSE(test::fileExists(out + ".work"));
  }
  EXPECT_FALSE(test::fileExists(out + ".lock")) << "a released lock leaves no file";
  const auto r = test::runMscale("normals " + q(s) + " -o " + q(out) + " --quiet");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(test::fileExists(out + ".lock"));
}

TEST(Refusals, TwoRealRunsOnOneOutputTheSecondIsRefusedAndTheFirstCompletes) {
  const auto dir = test::tempDir("refuse-lock2");
  const std::string s = sphere(dir, 60000), out = dir + "/a.h5";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(MSCALE_BINARY, MSCALE_BINARY, "analyze", s.c_str(), "-o", out.c_str(), "--quiet", "--tile-points", "300",
          "--threads", "1", "--scale-max", "4x", (char*)nullptr);
    _exit(127);
  }
  // Wait until the first run holds the lock and has journaled a tile.
  bool busy = false;
  for (int t = 0; t < 60000 && !busy; ++t) {
    busy = test::fileExists(out + ".lock") && test::fileExists(out + ".work/journal");
    int st;
    if (!busy && waitpid(pid, &st, WNOHANG) == pid) break;
    if (!busy) usleep(1000);
  }
  ASSERT_TRUE(busy) << "the first run finished before the second could start";
  const auto r = test::runMscale("analyze " + q(s) + " -o " + q(out) + " --quiet --scale-max 4x");
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("another mscale run (pid " + std::to_string(pid) + ")"), std::string::npos) << r.err;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the first run was disturbed";
  EXPECT_TRUE(test::fileExists(out));
  EXPECT_FALSE(test::fileExists(out + ".work"));
  EXPECT_FALSE(test::fileExists(out + ".lock"));
}
