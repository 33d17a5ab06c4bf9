// The HDF5 inputs of `scales`, `edit` and `export` (DESIGN §4), structure-aware: the fuzz
// bytes do not become the file's bytes but decide, dataset by dataset, what an analyze store
// holds. Each dataset of the layout is left out, given the wrong type, rank or shape, or
// written right; its values are drawn from the bytes, NaN, infinities and extremes included;
// the `complete` attribute may be missing or 0. The three subcommands are then called as main()
// calls them.
//
// Why not raw bytes: libhdf5's own parser is not what mscale can fix, and nearly every mutated
// byte of a real store fails its checksums before mscale sees a dataset. What mscale owns is
// what it does with a well-formed file that is not the store it expects.
//
// Oracle: the subcommand returns, or throws mscale::Error (InputError, exit 2, for a store it
// refuses); anything else is a finding.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../../tools/commands.h"
#include "fuzz_input.h"
#include "mscale/core/error.h"

namespace {

enum class Elem { F64, F32, U8, I64, I32 };

struct DatasetSpec {
  const char* name;
  int rank;     // 1: {rows}, 2: {N, cols}, 3: {N, L, 3}
  bool rowsL;   // rows are the levels (L) instead of the points (N)
  int cols;     // 0: L columns
  Elem type;
};

// The analyze layout of docs/hdf5-layout.md, with the mesh and one input attribute.
const DatasetSpec kLayout[] = {
    {"/scales/t", 1, true, 0, Elem::F64},
    {"/points/position", 2, false, 3, Elem::F64},
    {"/points/normal", 2, false, 3, Elem::F32},
    {"/points/normal_status", 1, false, 0, Elem::U8},
    {"/multiscale/base", 2, false, 3, Elem::F64},
    {"/multiscale/displacement", 3, false, 0, Elem::F32},
    {"/gls/tau", 2, false, 0, Elem::F32},
    {"/gls/kappa", 2, false, 0, Elem::F32},
    {"/gls/eta", 3, false, 0, Elem::F32},
    {"/gls/variation", 2, false, 0, Elem::F32},
    {"/gls/status", 2, false, 0, Elem::U8},
    {"/pertinence/beta", 2, false, 0, Elem::F32},
    {"/points/attributes/intensity", 1, false, 0, Elem::U8},
    {"/mesh/faces", 2, false, 3, Elem::I64},
};

hid_t memType(Elem e) {
  switch (e) {
    case Elem::F64: return H5T_NATIVE_DOUBLE;
    case Elem::F32: return H5T_NATIVE_FLOAT;
    case Elem::U8: return H5T_NATIVE_UINT8;
    case Elem::I64: return H5T_NATIVE_INT64;
    case Elem::I32: return H5T_NATIVE_INT32;
  }
  return H5T_NATIVE_DOUBLE;
}

double drawValue(FuzzedDataProvider& p, uint64_t n) {
  switch (p.ConsumeIntegralInRange<int>(0, 9)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return p.ConsumeBool() ? INFINITY : -INFINITY;
    case 2: return p.ConsumeBool() ? 1e300 : -1e-300;
    case 3: return double(p.ConsumeIntegralInRange<int64_t>(-2, int64_t(n) + 2));  // indices near the edge
    default: return p.ConsumeFloatingPointInRange<double>(-2.0, 2.0);
  }
}

void writeDataset(hid_t file, FuzzedDataProvider& p, const DatasetSpec& s, uint64_t n, uint64_t levels) {
  const int mode = p.ConsumeIntegralInRange<int>(0, 9);  // 0 absent, 1 wrong type, 2-3 wrong shape
  if (mode == 0) return;
  std::vector<hsize_t> dims;
  const uint64_t rows = s.rowsL ? levels : n;
  const uint64_t cols = s.cols ? uint64_t(s.cols) : levels;
  if (s.rank == 1) dims = {rows};
  if (s.rank == 2) dims = {rows, cols};
  if (s.rank == 3) dims = {rows, levels, 3};
  if (mode == 2) {  // one extent off by one, or a dimension dropped or added
    const size_t d = p.ConsumeIntegralInRange<size_t>(0, dims.size() - 1);
    switch (p.ConsumeIntegralInRange<int>(0, 2)) {
      case 0: dims[d] += 1; break;
      case 1: dims[d] = dims[d] ? dims[d] - 1 : 0; break;
      case 2: dims.size() > 1 ? dims.pop_back() : dims.push_back(2); break;
    }
  }
  if (mode == 3) dims = {};  // a scalar
  Elem type = s.type;
  if (mode == 1) type = Elem(p.ConsumeIntegralInRange<int>(0, 4));
  uint64_t count = 1;
  for (hsize_t d : dims) count *= d;
  std::vector<double> values(count);
  for (auto& v : values) v = drawValue(p, n);
  const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t ds = H5Dcreate2(file, s.name, memType(type), space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  // Converted from double by HDF5 (NaN to an integer type becomes a clipped value): the file
  // holds whatever the bytes chose, within the type.
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(ds);
  H5Pclose(lcpl);
  H5Sclose(space);
}

void setAttribute(hid_t obj, const char* name, hid_t type, const void* value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value);
  H5Aclose(a);
  H5Sclose(space);
}

void setStringAttribute(hid_t obj, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  setAttribute(obj, name, type, value.c_str());
  H5Tclose(type);
}

void writeStore(const std::string& path, FuzzedDataProvider& p) {
  const uint64_t n = p.ConsumeIntegralInRange<uint64_t>(0, 12), levels = p.ConsumeIntegralInRange<uint64_t>(0, 6);
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& s : kLayout) writeDataset(file, p, s, n, levels);
  // The root attribute that says the file is mscale's: mostly right, so that the datasets'
  // checks are reached; sometimes missing or another program's.
  switch (p.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: break;
    case 1: setStringAttribute(file, "format", "netcdf"); break;
    default: setStringAttribute(file, "format", "mscale"); break;
  }
  switch (p.ConsumeIntegralInRange<int>(0, 5)) {
    case 0: break;  // no `complete`: an interrupted run
    case 1: { const int64_t zero = 0; setAttribute(file, "complete", H5T_NATIVE_INT64, &zero); break; }
    case 2: { const double one = 1; setAttribute(file, "complete", H5T_NATIVE_DOUBLE, &one); break; }
    default: { const int64_t one = 1; setAttribute(file, "complete", H5T_NATIVE_INT64, &one); break; }
  }
  if (H5Lexists(file, "/scales", H5P_DEFAULT) > 0 && H5Lexists(file, "/scales/t", H5P_DEFAULT) > 0 && p.ConsumeBool()) {
    const hid_t t = H5Dopen2(file, "/scales/t", H5P_DEFAULT);
    const double spacing = drawValue(p, n);
    setAttribute(t, "spacing", H5T_NATIVE_DOUBLE, &spacing);
    H5Dclose(t);
  }
  H5Fclose(file);
}

/// Calls a subcommand with argv as main() passes it (after the subcommand name).
void run(int (*command)(int, char**), std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  try {
    command(int(args.size()), argv.data());
  } catch (const mscale::Error&) {
  }
}

std::string list(FuzzedDataProvider& p, size_t count) {
  std::string s;
  for (size_t i = 0; i < count; ++i) s += (i ? "," : "") + std::to_string(p.ConsumeFloatingPointInRange<double>(-1.0, 3.0));
  return s;
}

const char* const kFields[] = {"normal", "tau", "kappa", "variation", "beta", "eta", "displacement",
                               "status", "level", "curvature", "keypoints", "intensity", "position"};
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the subcommands report; libhdf5 need not print its stack
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider p(data, size);
  const std::string dir = mscale::fuzz::scratchDir(), store = dir + "/store.h5";
  writeStore(store, p);
  using namespace mscale::cli;
  switch (p.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      run(cmdScales, {store, "--quiet", "--json", dir + "/s.json", "--roi",
                      p.ConsumeBool() ? "sphere:0,0,0,1.5" : "box:-1,-1,-1,1,1,1"});
      break;
    case 1:
      run(cmdEdit, {store, "--quiet", "--no-normals", "--gains", list(p, p.ConsumeIntegralInRange<size_t>(1, 4)), "-o",
                    dir + "/e.ply"});
      break;
    case 2:
      run(cmdEdit, {store, "--quiet", "--levels", list(p, p.ConsumeIntegralInRange<size_t>(1, 7)), "--roi",
                    "sphere:0,0,0,1", "--falloff", "0.5", "-o", dir + "/e.ply", "--h5", dir + "/e.h5"});
      break;
    case 3: {
      const char* field = kFields[p.ConsumeIntegralInRange<size_t>(0, sizeof kFields / sizeof *kFields - 1)];
      run(cmdExport, {store, "--field", field, "--scale", std::to_string(p.ConsumeIntegralInRange<int>(-1, 7)), "-o",
                      dir + "/x.ply"});
      break;
    }
  }
  return 0;
}
