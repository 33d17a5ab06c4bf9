// The C interface of libmscale_vdb.so (vdb_module.cpp): OpenVDB's level set of a closed mesh
// and its voxel sums over a ball. The module is loaded by the first VdbSolid (vdb_solid.cpp):
// libopenvdb's 69k symbol relocations cost 47 ms at every start of a process that links it,
// and only `--engine vdb` and the tests that cross-check the columns need it.
// Plain C types across the boundary: no C++ object or exception crosses it.
#pragma once
#include <cstddef>
#include <cstdint>

extern "C" {

/// What the module offers. `version` is kMscaleVdbModuleVersion of the build that made it, and
/// `buildId` its MSCALE_VDB_BUILD_ID (mscale's version and a hash of this interface and of the
/// module's source): a loader takes only a module of its own build.
struct MscaleVdbModule {
  int version;
  const char* buildId;
  /// The level set of the closed mesh (`positions`: 3 per vertex, centred frame; `triangles`: 3
  /// per face) at voxel size h, narrow band 3 voxels, interior flood-filled. Null on failure,
  /// with the reason in `error` (at most errorBytes, NUL-terminated).
  void* (*build)(const double* positions, size_t vertices, const uint32_t* triangles, size_t faces, double h,
                 char* error, size_t errorBytes);
  void (*destroy)(void* solid);
  /// Over the voxel centres c within r of p and inside the solid (level set < 0), with d = c - p:
  /// sums[0] = their count, sums[1..3] = sum d, sums[4..9] = sum d d^T (xx, yy, zz, xy, xz, yz).
  void (*ballSums)(const void* solid, const double* p, double r, double* sums);
};

/// The module's one exported symbol.
const MscaleVdbModule* mscale_vdb_module();
}

constexpr int kMscaleVdbModuleVersion = 1;
