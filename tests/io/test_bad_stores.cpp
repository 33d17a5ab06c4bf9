// Issue 14: corrupt or foreign .h5 files given to scales, edit and export are refused with
// exit 2, naming the file and the dataset, before any output is written. Each bad store is a
// copy of a small real analysis changed through the HDF5 C API (a dataset deleted, replaced by
// one of another shape or type, a NaN written into it, `complete` reset), or a file that is
// not an mscale store at all.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.h"

using namespace mscale;
namespace fs = std::filesystem;

namespace {

std::string q(const std::string& p) { return "'" + p + "'"; }

constexpr int kScales = 4;

/// A small real analysis (plane waves, 2,500 points, 4 scales), made once per process.
const std::string& analysis() {
  static const std::string path = [] {
    const std::string dir = test::tempDir("bad-stores");
    const std::string in = dir + "/w.ply", out = dir + "/a.h5";
    EXPECT_EQ(test::runMscale("synth plane-waves -n 2500 -o " + q(in) + " --quiet").exitCode, 0);
    const auto r = test::runMscale("analyze " + q(in) + " -o " + q(out) + " --scales " + std::to_string(kScales) + " --quiet");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return out;
  }();
  return path;
}

/// A copy of the analysis named `name`, opened read-write for `change`.
template <class Change>
std::string changedCopy(const std::string& name, Change change) {
  const std::string path = fs::path(analysis()).parent_path().string() + "/" + name + ".h5";
  fs::copy_file(analysis(), path, fs::copy_options::overwrite_existing);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  change(f);
  H5Fclose(f);
  return path;
}

/// Replaces dataset `name` by one of `dims` and HDF5 type `type` (zeros).
void replaceDataset(hid_t f, const char* name, std::vector<hsize_t> dims, hid_t type) {
  ASSERT_GE(H5Ldelete(f, name, H5P_DEFAULT), 0) << name;
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t d = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(d, 0) << name;
  H5Dclose(d);
  H5Sclose(space);
}

/// Writes `value` into element `index` of dataset `name` (read and written back as double).
void poke(hid_t f, const char* name, size_t index, double value) {
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  std::vector<double> v(size_t(H5Sget_simple_extent_npoints(s)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  v.at(index) = value;
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
}

/// Sets the root attribute `complete` (int64) to `value`.
void setComplete(hid_t f, int64_t value) {
  const hid_t a = H5Aopen(f, "complete", H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &value);
  H5Aclose(a);
}

uint64_t points(const std::string& store) {
  const hid_t f = H5Fopen(store.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, "/points/position", H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  hsize_t dims[2];
  H5Sget_simple_extent_dims(s, dims, nullptr);
  H5Sclose(s), H5Dclose(d), H5Fclose(f);
  return dims[0];
}

/// `args` is refused with exit 2 and a message naming `store` and holding `needle`.
void expectRefusedNaming(const std::string& args, const std::string& store, const std::string& needle) {
  const auto r = test::runMscale(args);
  EXPECT_EQ(r.exitCode, 2) << "mscale " << args << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "mscale " << args << ": no '" << needle << "' in\n" << r.err;
  EXPECT_NE(r.err.find(store + ":"), std::string::npos) << "mscale " << args << ": the file is not named in\n" << r.err;
}

/// scales, edit and export of `store` are each refused with exit 2, naming the file and
/// `needle`, and write nothing.
void expectAllRefuse(const std::string& store, const std::string& needle, bool exportToo = true) {
  const std::string dir = fs::path(store).parent_path().string();
  const std::string json = dir + "/s.json", ply = dir + "/e.ply", exported = dir + "/x.ply";
  expectRefusedNaming("scales " + q(store) + " --json " + q(json) + " --quiet", store, needle);
  expectRefusedNaming("edit " + q(store) + " --levels 1,1,0,0 -o " + q(ply) + " --quiet", store, needle);
  if (exportToo) expectRefusedNaming("export " + q(store) + " -o " + q(exported) + " --field beta --scale 1", store, needle);
  EXPECT_FALSE(test::fileExists(json));
  EXPECT_FALSE(test::fileExists(ply));
  EXPECT_FALSE(test::fileExists(exported));
}

}  // namespace

TEST(BadStores, TheRealAnalysisItselfIsAccepted) {
  // The oracle of the cases below: the unchanged copy passes every subcommand.
  const std::string ok = changedCopy("ok", [](hid_t) {});
  const std::string dir = fs::path(ok).parent_path().string();
  EXPECT_EQ(test::runMscale("scales " + q(ok) + " --quiet").exitCode, 0);
  EXPECT_EQ(test::runMscale("edit " + q(ok) + " --levels 1,1,0,0 -o " + q(dir + "/ok.ply") + " --quiet").exitCode, 0);
  EXPECT_EQ(test::runMscale("export " + q(ok) + " -o " + q(dir + "/okx.ply") + " --field beta --scale 1").exitCode, 0);
}

TEST(BadStores, MissingDatasetsAreNamed) {
  expectAllRefuse(changedCopy("no-beta", [](hid_t f) { H5Ldelete(f, "/pertinence/beta", H5P_DEFAULT); }),
                  "/pertinence/beta", false);
  expectAllRefuse(changedCopy("no-position", [](hid_t f) { H5Ldelete(f, "/points/position", H5P_DEFAULT); }),
                  "no dataset /points/position");
  expectAllRefuse(changedCopy("no-t", [](hid_t f) { H5Ldelete(f, "/scales/t", H5P_DEFAULT); }), "no dataset /scales/t", false);
}

TEST(BadStores, WrongShapesAndTypesAreNamed) {
  const uint64_t n = points(analysis());
  expectAllRefuse(changedCopy("position-2d", [n](hid_t f) { replaceDataset(f, "/points/position", {n, 2}, H5T_IEEE_F64LE); }),
                  "/points/position is " + std::to_string(n) + " x 2, expected any x 3");
  expectAllRefuse(changedCopy("int-position", [n](hid_t f) { replaceDataset(f, "/points/position", {n, 3}, H5T_STD_I32LE); }),
                  "/points/position holds integers");
  // A displacement of one level too few: the edit would read past its rows.
  const std::string shortDisp = changedCopy("disp-short", [n](hid_t f) {
    replaceDataset(f, "/multiscale/displacement", {n, kScales - 1, 3}, H5T_IEEE_F32LE);
  });
  test::expectRefused("edit " + q(shortDisp) + " --levels 1,1,0,0 -o " + q(shortDisp + ".ply") + " --quiet",
                      "/multiscale/displacement is " + std::to_string(n) + " x 3 x 3, expected " + std::to_string(n) +
                          " x 4 x 3");
  test::expectRefused("scales " + q(shortDisp) + " --quiet", "/multiscale/displacement");
  // Scales stored as strings: not numbers at all.
  const std::string strT = changedCopy("string-t", [](hid_t f) {
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 8);
    replaceDataset(f, "/scales/t", {kScales}, t);
    H5Tclose(t);
  });
  test::expectRefused("scales " + q(strT) + " --quiet", "/scales/t: not a numeric dataset");
  // nu of fewer rows than points: `scales --plot` read its median over rows that are not there
  // (and looped for ever on the block that never held them).
  const std::string shortNu = changedCopy("nu-short", [L = uint64_t(kScales)](hid_t f) {
    replaceDataset(f, "/gls/variation", {100, L}, H5T_IEEE_F32LE);
  });
  test::expectRefused("scales " + q(shortNu) + " --plot " + q(shortNu + ".png") + " --quiet",
                      "/gls/variation has 100 rows; point " + std::to_string(n - 1) + " is beyond them");
  EXPECT_FALSE(fs::exists(shortNu + ".png"));
}

TEST(BadStores, NanInsideIsNamedWithItsRow) {
  expectAllRefuse(changedCopy("nan-position", [](hid_t f) { poke(f, "/points/position", 3 * 17 + 1, std::nan("")); }),
                  "/points/position: NaN in row 17");
  const std::string t = changedCopy("inf-t", [](hid_t f) { poke(f, "/scales/t", 2, INFINITY); });
  test::expectRefused("scales " + q(t) + " --quiet", "/scales/t: an infinite value in row 2");
  const std::string d = changedCopy("nan-disp", [](hid_t f) { poke(f, "/multiscale/displacement", (40 * kScales + 2) * 3, std::nan("")); });
  test::expectRefused("edit " + q(d) + " --levels 1,1,0,0 -o " + q(d + ".ply") + " --quiet",
                      "/multiscale/displacement: NaN in row 40");
  test::expectRefused("export " + q(d) + " -o " + q(d + ".x.ply") + " --field level --scale 3",
                      "/multiscale/displacement: NaN in row 40");
  EXPECT_FALSE(test::fileExists(d + ".ply"));
  // Scales out of order (an analysis has them strictly decreasing).
  const std::string order = changedCopy("t-order", [](hid_t f) { poke(f, "/scales/t", 1, 1e6); });
  test::expectRefused("scales " + q(order) + " --quiet", "/scales/t: scale 1");
}

TEST(BadStores, IncompleteForeignAndNonHdf5FilesAreRefused) {
  expectAllRefuse(changedCopy("incomplete", [](hid_t f) { setComplete(f, 0); }), "the store is incomplete");
  expectAllRefuse(changedCopy("no-complete", [](hid_t f) { H5Adelete(f, "complete"); }), "the store is incomplete");
  // Another program's HDF5 file, with datasets of its own (one even named like ours).
  const std::string dir = fs::path(analysis()).parent_path().string();
  const std::string foreign = dir + "/foreign.h5";
  {
    const hid_t f = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {10, 3};
    const hid_t s = H5Screate_simple(2, dims, nullptr);
    for (const char* name : {"/data", "/position"}) H5Dclose(H5Dcreate2(f, name, H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(s);
    H5Fclose(f);
  }
  expectAllRefuse(foreign, "not an mscale store");
  // A text file named .h5.
  const std::string text = dir + "/text.h5";
  test::writeText(text, "x y z\n0 0 0\n1 0 0\n");
  expectAllRefuse(text, "not an HDF5 file");
  // A store cut short (an interrupted copy): named as such, with both sizes.
  const std::string cut = dir + "/cut.h5";
  const std::string whole = test::readText(analysis());
  test::writeText(cut, whole.substr(0, whole.size() / 2));
  expectAllRefuse(cut, "truncated HDF5 file: " + std::to_string(whole.size() / 2) + " of its " +
                           std::to_string(whole.size()) + " bytes");
  // The same for a file with a 4 KB user block (h5jam's), which HDF5 does not count: its sizes
  // are the file's.
  const std::string blocked = dir + "/blocked.h5";
  {
    const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
    H5Pset_userblock(fcpl, 4096);
    const hid_t f = H5Fcreate(blocked.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
    const hsize_t dims[1] = {100000};
    const hid_t s = H5Screate_simple(1, dims, nullptr);
    const hid_t d = H5Dcreate2(f, "/data", H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::vector<double> values(100000, 1.5);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Dclose(d), H5Sclose(s), H5Fclose(f), H5Pclose(fcpl);
  }
  const std::string withBlock = test::readText(blocked);
  test::writeText(blocked, withBlock.substr(0, withBlock.size() / 2));
  expectAllRefuse(blocked, "truncated HDF5 file: " + std::to_string(withBlock.size() / 2) + " of its " +
                               std::to_string(withBlock.size()) + " bytes");
}

// Requests a good store cannot satisfy, refused before anything is written (exit 2).
TEST(BadRequests, ATwiceNamedFieldTwoOutputsUnderOneNameAndOverflowingGainsAreRefused) {
  const std::string dir = fs::path(analysis()).parent_path().string();
  const std::string same = dir + "/same.svg", ply = dir + "/big.ply";
  test::expectRefused("export " + q(analysis()) + " -o " + q(dir + "/twice.ply") + " --field beta,beta --scale 1",
                      "the fields name 'beta' twice");
  EXPECT_FALSE(test::fileExists(dir + "/twice.ply"));
  test::expectRefused("export " + q(analysis()) + " -o " + q(dir + "/twice.ply") + " --field normal --scale 3",
                      "none of the fields (normal) has scales");
  test::expectRefused("export " + q(analysis()) + " -o " + q(dir + "/twice.ply") + " --field ''", "name no field");
  EXPECT_FALSE(test::fileExists(dir + "/twice.ply"));
  test::expectRefused("scales " + q(analysis()) + " --json " + q(same) + " --plot " + q(dir + "/./same.svg") + " --quiet",
                      "name the same file");
  EXPECT_FALSE(test::fileExists(same));
  for (const char* normals : {" --no-normals", ""})
    test::expectRefused("edit " + q(analysis()) + " --levels 1,1e300,1e300,1e300 -o " + q(ply) + normals + " --quiet",
                        "to infinity");
  EXPECT_FALSE(test::fileExists(ply));
  fs::create_directories(dir + "/folder.h5");
  expectAllRefuse(dir + "/folder.h5", "is a folder, not an HDF5 file");
}
