// Issue 14 §2: nothing lost whatever the fault. A write that fails (here a file size limit,
// EFBIG, which a full disk's ENOSPC takes the same path as) ends the run with exit 1 naming the
// file and leaves nothing under the output's name; a streamed run keeps its journal, and
// --resume then completes to the bits of an uninterrupted run. A signal ending a whole-object
// subcommand leaves neither the output nor its temporary or lock files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/synth/shapes.h"
#include "support/test_support.h"

using namespace mscale;
namespace fs = std::filesystem;

namespace {

uint64_t fileSize(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 ? uint64_t(st.st_size) : 0;
}

/// Adds `count` Float64 attributes of uniform noise to `p`: they are incompressible and ride
/// into the output but not into the engine's records, so the output is the largest file the run
/// writes and a file size limit below it fails the output itself, not a work file.
void addNoiseAttributes(PointSet& p, int count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int a = 0; a < count; ++a) {
    Attribute att{"noise" + std::to_string(a), ScalarType::Float64, {}};
    for (size_t i = 0; i < p.size(); ++i) att.values.push_back(u(rng));
    p.attributes.push_back(std::move(att));
  }
}

/// Adds `count` triangles on random vertices: gzip cannot shrink them much, so that the
/// mesh's faces, which the output keeps and the engine's work files do not, make the HDF5
/// output (about 3 bytes a point for normals and positions of a smooth sheet) the largest file.
void addRandomFaces(PointSet& p, size_t count) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<uint32_t> v(0, uint32_t(p.size() - 1));
  for (size_t f = 0; f < count; ++f) p.faces.push_back({v(rng), v(rng), v(rng)});
}

/// The bytes of a PLY after its header: the header's comments give the command line, which
/// --resume changes.
std::string plyBody(const std::string& path) {
  const std::string t = test::readText(path);
  const size_t e = t.find("end_header\n");
  return e == std::string::npos ? std::string() : t.substr(e + 11);
}

/// Every dataset under `group`, by path, as the raw bytes of its values (read as double: the
/// stored types are at most 8 bytes, and equal stored values give equal doubles).
void collectDatasets(const io::StoreReader& r, const std::string& group, std::map<std::string, std::vector<double>>& out) {
  for (const auto& m : r.members(group)) {
    const std::string path = (group == "/" ? "" : group) + "/" + m;
    try {
      out[path] = r.readDouble(path);
    } catch (const std::exception&) {
      collectDatasets(r, path, out);  // a group
    }
  }
}

void expectSameDatasets(const std::string& got, const std::string& want) {
  std::map<std::string, std::vector<double>> a, b;
  collectDatasets(io::StoreReader(got), "/", a);
  collectDatasets(io::StoreReader(want), "/", b);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 5u);
  for (const auto& [name, v] : b) {
    ASSERT_TRUE(a.count(name)) << name;
    ASSERT_EQ(a[name].size(), v.size()) << name;
    EXPECT_EQ(0, std::memcmp(a[name].data(), v.data(), 8 * v.size())) << name << " differs";
  }
}

/// Nothing of a failed or killed run is left under the output's name or beside it.
void expectNothingLeft(const std::string& out) {
  EXPECT_FALSE(test::fileExists(out)) << out;
  EXPECT_FALSE(test::fileExists(out + ".part")) << out << ".part";
  EXPECT_FALSE(test::fileExists(out + ".lock")) << out << ".lock";
}

/// Runs `args(out, false)` under a file size limit of `limit` bytes: it must fail with exit 1
/// naming `out` (not a work file) with "File too large", leave nothing at `out` and keep the
/// journal; `args(out, true)` without the limit must then complete (the caller compares it with
/// an uninterrupted run).
template <class Args>
void expectFailureKeepsTilesAndResumes(const Args& args, const std::string& out, uint64_t limit) {
  const auto r = test::runMscaleWithFileLimit(args(out, false), limit);
  EXPECT_EQ(r.exitCode, 1) << r.err;  // .h5 was 139: HDF5's exit handler crashed on the failed file
  EXPECT_NE(r.err.find(out + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(".work/"), std::string::npos) << "a work file failed, not the output: " << r.err;
  expectNothingLeft(out);
  ASSERT_TRUE(test::fileExists(out + ".work/journal")) << "the finished tiles are kept";
  EXPECT_NE(r.err.find("the finished tiles are kept in " + out + ".work"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  const auto resumed = test::runMscaleWithFileLimit(args(out, true), 1ull << 40);
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
}

}  // namespace

TEST(Faults, NormalsOutputPastAFileSizeLimitFailsWithExit1AndResumesToTheSameBits) {
  const auto dir = test::tempDir("faults-normals");
  PointSet sheet = test::attributedSheet(200, 0.01);  // 40,000 points, 79,202 + 400,000 faces
  addNoiseAttributes(sheet, 3);
  addRandomFaces(sheet, 400000);
  const std::string in = dir + "/in.ply";
  io::writeScan(in, sheet);
  for (const std::string ext : {".ply", ".h5"}) {
    auto args = [&](const std::string& out, bool resume) {
      std::vector<std::string> a{"normals", in, "-o", out, "--quiet", "--tile-points", "10000", "--threads", "1"};
      if (resume) a.push_back("--resume");
      return a;
    };
    const std::string ref = dir + "/ref" + ext;
    ASSERT_EQ(test::runMscaleWithFileLimit(args(ref, false), 1ull << 40).exitCode, 0);
    // 90% of the output: every work file (points, spill, records: 2.8 MB at most) fits, the
    // output (9.1 MB as PLY, 3.6 MB as HDF5) does not.
    const uint64_t limit = fileSize(ref) * 9 / 10;
    ASSERT_GT(limit, 2900000u);
    const std::string out = dir + "/out" + ext;
    expectFailureKeepsTilesAndResumes(args, out, limit);
    if (HasFatalFailure()) return;
    if (ext == ".ply") EXPECT_EQ(plyBody(out), plyBody(ref));
    else expectSameDatasets(out, ref);
    EXPECT_FALSE(test::fileExists(out + ".work"));
  }
}

TEST(Faults, AnalyzeOutputPastAFileSizeLimitFailsWithExit1AndResumesToTheSameBits) {
  const auto dir = test::tempDir("faults-analyze");
  synth::ShapeParams sp;
  sp.shape = "bumpy-sphere";
  sp.points = 40000;
  sp.sampling = synth::Sampling::Jittered;
  synth::writeSynthetic(RunContext(), sp, dir + "/s.ply");
  PointSet pts = io::readScan(dir + "/s.ply");
  addNoiseAttributes(pts, 2);
  const std::string in = dir + "/in.ply";
  io::writeScan(in, pts);
  auto args = [&](const std::string& out, bool resume) {
    std::vector<std::string> a{"analyze", in, "-o", out, "--scales", "2", "--quiet", "--tile-points", "10000", "--threads", "1"};
    if (resume) a.push_back("--resume");
    return a;
  };
  const std::string ref = dir + "/ref.h5";
  ASSERT_EQ(test::runMscaleWithFileLimit(args(ref, false), 1ull << 40).exitCode, 0);
  // The records of 2 scales take 106 bytes a point (4.2 MB), the output about 130 (5.2 MB).
  const uint64_t limit = fileSize(ref) * 9 / 10;
  ASSERT_GT(limit, 4400000u);
  const std::string out = dir + "/out.h5";
  expectFailureKeepsTilesAndResumes(args, out, limit);
  if (HasFatalFailure()) return;
  expectSameDatasets(out, ref);
  EXPECT_EQ(io::StoreReader(out).intAttribute("/", "complete"), 1);
}

TEST(Faults, WholeObjectOutputsPastAFileSizeLimitFailWithExit1AndLeaveNothing) {
  // curvature (HDF5), export (PLY) and scales (JSON) under a 64 kB limit: each output is larger.
  const auto dir = test::tempDir("faults-whole");
  synth::ShapeParams sp;
  sp.shape = "sphere";
  sp.points = 20000;
  synth::writeSynthetic(RunContext(), sp, dir + "/s.ply");
  const std::string in = dir + "/s.ply";
  const uint64_t limit = 64 << 10;
  const std::string curv = dir + "/c.h5";
  auto r = test::runMscaleWithFileLimit({"curvature", in, "-o", curv, "--radii", "0.2", "--quiet"}, limit);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find(curv + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  expectNothingLeft(curv);
  // An export of a normals store: the store fits (gzip), the PLY of 20,000 points does not.
  const std::string store = dir + "/n.h5";
  ASSERT_EQ(test::runMscale("normals '" + in + "' -o '" + store + "' --quiet").exitCode, 0);
  const std::string ply = dir + "/e.ply";
  r = test::runMscaleWithFileLimit({"export", store, "-o", ply, "--field", "normal,normal_status"}, limit);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find(ply), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  expectNothingLeft(ply);
  // Under 2 kB, the figure of `scales` cannot be written either.
  const std::string fig = dir + "/f.svg";
  r = test::runMscaleWithFileLimit({"analyze", in, "-o", dir + "/a.h5", "--scales", "4", "--quiet"}, 1ull << 40);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = test::runMscaleWithFileLimit({"scales", dir + "/a.h5", "--plot", fig, "--quiet"}, 2048);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find(fig), std::string::npos) << r.err;
  expectNothingLeft(fig);
}

TEST(Faults, ADiskFullAtTheCloseIsAnErrorNamingTheOutput) {
  // OUT.part made a link to /dev/full: every write fails with ENOSPC. Outputs smaller than
  // the writers' 1 MB buffer reach the disk only at the flush and close, whose failure must be
  // an error too (a PLY of export, the JSON of scales; HDF5 fails at its first write).
  const auto dir = test::tempDir("faults-enospc");
  synth::ShapeParams sp;
  sp.shape = "sphere";
  sp.points = 3000;
  synth::writeSynthetic(RunContext(), sp, dir + "/s.ply");
  const std::string in = dir + "/s.ply", a = dir + "/a.h5";
  ASSERT_EQ(test::runMscale("analyze '" + in + "' -o '" + a + "' --scales 4 --quiet").exitCode, 0);
  const std::string ply = dir + "/e.ply", json = dir + "/s.json", curv = dir + "/c.h5";
  const std::pair<std::string, std::vector<std::string>> runs[] = {
      {ply, {"export", a, "-o", ply, "--field", "beta", "--scale", "1"}},
      {json, {"scales", a, "--json", json, "--quiet"}},
      {curv, {"curvature", in, "-o", curv, "--radii", "0.2", "--quiet"}},
  };
  for (const auto& [out, args] : runs) {
    fs::create_symlink("/dev/full", out + ".part");
    const auto r = test::runMscaleWithFileLimit(args, 1ull << 40);
    EXPECT_EQ(r.exitCode, 1) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(out + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_FALSE(test::fileExists(out)) << out;
    EXPECT_FALSE(fs::is_symlink(out + ".part")) << out << ".part is left";
    EXPECT_FALSE(test::fileExists(out + ".lock")) << out;
  }
}

TEST(Faults, ASignalEndingAWholeObjectRunLeavesNoOutputNoTempAndNoLock) {
  // curvature keeps the default action of SIGINT and SIGTERM (it ends at once, status of the
  // signal, as the shell's 130 and 143); its OUT.part and OUT.lock are removed first.
  const auto dir = test::tempDir("faults-signal");
  synth::ShapeParams sp;
  sp.shape = "sphere";
  sp.points = 60000;
  synth::writeSynthetic(RunContext(), sp, dir + "/s.ply");
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = dir + "/c" + std::to_string(sig) + ".h5";
    const auto run = test::signalOnceExists({"curvature", dir + "/s.ply", "-o", out, "--radii", "0.05,0.1,0.2", "--quiet"},
                                            out + ".lock", 0.3, sig);
    ASSERT_TRUE(run.sent) << "the run finished before the signal";
    ASSERT_TRUE(WIFSIGNALED(run.status)) << "exit " << WEXITSTATUS(run.status);
    EXPECT_EQ(WTERMSIG(run.status), sig);
    EXPECT_LT(run.secondsToExit, 1.0);
    expectNothingLeft(out);
  }
}

TEST(Faults, TheSalientFolderAppearsOnlyWhenCompleteAndASignalLeavesNothing) {
  MSCALE_REQUIRE_DATA(mesh, "meshes/fandisk.obj");
  const auto dir = test::tempDir("faults-salient");
  const std::string out = dir + "/sal";
  // Signalled once its first file is written into the folder being built, OUTDIR.part (named
  // with a trailing slash: the same folder).
  const auto run = test::signalOnceExists({"salient", mesh, "-o", out + "/", "--radii", "0.05,0.1", "--viewpoints", "16", "--quiet"},
                                          out + ".part/curvature.h5", 0.0, SIGTERM);
  ASSERT_TRUE(run.sent) << "the run finished before the signal";
  ASSERT_TRUE(WIFSIGNALED(run.status)) << "exit " << WEXITSTATUS(run.status);
  EXPECT_EQ(WTERMSIG(run.status), SIGTERM);
  EXPECT_FALSE(test::fileExists(out)) << "a folder of some files under the output's name";
  EXPECT_FALSE(test::fileExists(out + ".part"));
  EXPECT_FALSE(test::fileExists(out + ".lock"));
  // A whole run: the folder and its summary, nothing beside it.
  const auto r = test::runMscale("salient '" + mesh + "' -o '" + out + "' --radii 0.05 --viewpoints 16 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(test::fileExists(out + "/salient.json"));
  EXPECT_TRUE(test::fileExists(out + "/classes_s0.ply"));
  EXPECT_FALSE(test::fileExists(out + ".part"));
  EXPECT_FALSE(test::fileExists(out + ".lock"));
  // Into an existing folder: each file replaced whole, a file of the user's left alone, and an
  // earlier run's file of a radius this run lacks removed (it would pass for this run's).
  test::writeText(out + "/notes.txt", "mine");
  test::writeText(out + "/notes_s1.json", "mine too");
  test::writeText(out + "/salient.json", "old");
  for (const char* f : {"classes_s1.ply", "view_s1.png", "features_s1.json", "embedding_s1.svg", "viewpoints_s1.json"})
    test::writeText(out + "/" + f, "of an earlier run at two radii");
  const auto again = test::runMscale("salient '" + mesh + "' -o '" + out + "' --radii 0.05 --viewpoints 16 --quiet");
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_EQ(test::readText(out + "/notes.txt"), "mine");
  EXPECT_EQ(test::readText(out + "/notes_s1.json"), "mine too");
  EXPECT_NE(test::readText(out + "/salient.json"), "old");
  for (const char* f : {"classes_s1.ply", "view_s1.png", "features_s1.json", "embedding_s1.svg", "viewpoints_s1.json"})
    EXPECT_FALSE(test::fileExists(out + "/" + f)) << f;
  EXPECT_TRUE(test::fileExists(out + "/classes_s0.ply"));
  EXPECT_FALSE(test::fileExists(out + ".part"));
}
