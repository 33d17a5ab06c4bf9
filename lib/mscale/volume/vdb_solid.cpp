#include "mscale/volume/vdb_solid.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "mscale/core/error.h"
#include "mscale/volume/vdb_module.h"

namespace mscale::volume {

namespace {

/// Where libmscale_vdb.so may be: $MSCALE_VDB_MODULE alone when it is set; else, the first of
/// this build's modules (the build identity decides; a stale one is passed over) beside the
/// program or library that holds this code (the build tree's mscale and tests, a Python
/// extension that ships it), in the installed layout relative to the program (bin/ ->
/// lib/mscale/), in the build tree this was compiled in, under the configured install prefix.
std::vector<std::string> candidates() {
  namespace fs = std::filesystem;
  std::vector<std::string> c;
  if (const char* env = std::getenv("MSCALE_VDB_MODULE"); env && *env) return {env};
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&candidates), &info) && info.dli_fname && info.dli_fname[0] == '/')
    c.push_back(fs::path(info.dli_fname).parent_path() / "libmscale_vdb.so");
  std::error_code ec;
  if (const fs::path exe = fs::read_symlink("/proc/self/exe", ec); !ec) {
    c.push_back(exe.parent_path() / "libmscale_vdb.so");
    c.push_back(exe.parent_path() / MSCALE_VDB_MODULE_FROM_BINDIR);
  }
  c.push_back(MSCALE_VDB_MODULE_BUILD_PATH);
  c.push_back(MSCALE_VDB_MODULE_INSTALL_PATH);
  std::vector<std::string> unique;
  for (const std::string& path : c)
    if (std::find(unique.begin(), unique.end(), path) == unique.end()) unique.push_back(path);
  return unique;
}

const MscaleVdbModule& loadModule() {
  static std::once_flag once;
  static const MscaleVdbModule* module = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    std::string tried;
    for (const std::string& path : candidates()) {
      if (access(path.c_str(), R_OK) != 0) {
        tried += "\n  " + path + " (absent)";
        continue;
      }
      // Kept loaded for the life of the process: OpenVDB keeps registries of its own.
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        tried += "\n  " + path + " (" + dlerror() + ")";
        continue;
      }
      auto entry = reinterpret_cast<const MscaleVdbModule* (*)()>(dlsym(handle, "mscale_vdb_module"));
      const MscaleVdbModule* m = entry ? entry() : nullptr;
      if (!m || m->version != kMscaleVdbModuleVersion || std::strcmp(m->buildId, MSCALE_VDB_BUILD_ID) != 0) {
        tried += "\n  " + path + " (another build's module)";
        continue;
      }
      module = m;
      return;
    }
    failure = "the OpenVDB solid (--engine vdb, volume::VdbSolid) needs mscale's module libmscale_vdb.so of this "
              "build (" MSCALE_VDB_BUILD_ID "); set MSCALE_VDB_MODULE to its path. Tried:" + tried;
  });
  if (!module) throw IoError("libmscale_vdb.so", failure);
  return *module;
}

}  // namespace

struct VdbSolid::Grid {
  const MscaleVdbModule& module;
  void* solid;
  Grid(const MscaleVdbModule& m, void* s) : module(m), solid(s) {}
  Grid(const Grid&) = delete;
  Grid& operator=(const Grid&) = delete;
  ~Grid() {
    if (solid) module.destroy(solid);
  }
};

VdbSolid::VdbSolid(const std::vector<double>& P, const std::vector<std::array<uint32_t, 3>>& T, double h) : h_(h) {
  const MscaleVdbModule& module = loadModule();
  char error[512] = "";
  auto grid = std::make_unique<Grid>(module, nullptr);
  grid->solid = module.build(P.data(), P.size() / 3, T.empty() ? nullptr : T[0].data(), T.size(), h, error, sizeof error);
  if (!grid->solid) throw NumericalError(std::string("the OpenVDB level set failed: ") + error);
  grid_ = std::move(grid);
}

VdbSolid::~VdbSolid() = default;

BallMoments VdbSolid::ballMoments(const std::array<double, 3>& p, double r) const {
  double s[10];
  grid_->module.ballSums(grid_->solid, p.data(), r, s);
  // Each voxel a cube of side h: its own spread adds h^2/12 to the diagonal.
  const double v = h_ * h_ * h_, cell = h_ * h_ / 12;
  BallMoments m;
  m.volume = v * s[0];
  m.first = {v * s[1], v * s[2], v * s[3]};
  m.second = {v * (s[4] + cell * s[0]), v * (s[5] + cell * s[0]), v * (s[6] + cell * s[0]), v * s[7], v * s[8], v * s[9]};
  return m;
}

}  // namespace mscale::volume
