// libmscale_vdb.so: the one translation unit that includes OpenVDB (vdb_module.h says why it is
// a module of its own).
#include "mscale/volume/vdb_module.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

namespace {

struct Solid {
  openvdb::FloatGrid::Ptr sdf;
  double h;
};

void* build(const double* P, size_t vertices, const uint32_t* T, size_t faces, double h, char* error,
            size_t errorBytes) {
  try {
    openvdb::initialize();
    std::vector<openvdb::Vec3s> points(vertices);
    for (size_t v = 0; v < vertices; ++v) points[v] = openvdb::Vec3s(float(P[3 * v]), float(P[3 * v + 1]), float(P[3 * v + 2]));
    std::vector<openvdb::Vec3I> tris(faces);
    for (size_t f = 0; f < faces; ++f) tris[f] = openvdb::Vec3I(T[3 * f], T[3 * f + 1], T[3 * f + 2]);
    const auto xform = openvdb::math::Transform::createLinearTransform(h);
    return new Solid{openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, tris, 3.0f), h};
  } catch (const std::exception& e) {
    std::snprintf(error, errorBytes, "OpenVDB: %s", e.what());
  } catch (...) {
    std::snprintf(error, errorBytes, "OpenVDB: an unknown error");
  }
  return nullptr;
}

void destroy(void* solid) { delete static_cast<Solid*>(solid); }

void ballSums(const void* solid, const double* p, double r, double* sums) {
  const Solid& s = *static_cast<const Solid*>(solid);
  const double h = s.h;
  auto acc = s.sdf->getConstAccessor();
  // Voxel (i, j, k) has its centre at (i, j, k) h (OpenVDB's cell-centred index space).
  const long lo[3] = {long(std::floor((p[0] - r) / h)), long(std::floor((p[1] - r) / h)), long(std::floor((p[2] - r) / h))};
  const long hi[3] = {long(std::ceil((p[0] + r) / h)), long(std::ceil((p[1] + r) / h)), long(std::ceil((p[2] + r) / h))};
  double V = 0, X[3] = {0, 0, 0}, S[6] = {0, 0, 0, 0, 0, 0};
  for (long i = lo[0]; i <= hi[0]; ++i)
    for (long j = lo[1]; j <= hi[1]; ++j)
      for (long k = lo[2]; k <= hi[2]; ++k) {
        const double d[3] = {double(i) * h - p[0], double(j) * h - p[1], double(k) * h - p[2]};
        if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > r * r) continue;
        if (!(acc.getValue(openvdb::Coord(int(i), int(j), int(k))) < 0)) continue;
        V += 1;
        for (int a = 0; a < 3; ++a) X[a] += d[a];
        S[0] += d[0] * d[0], S[1] += d[1] * d[1], S[2] += d[2] * d[2];
        S[3] += d[0] * d[1], S[4] += d[0] * d[2], S[5] += d[1] * d[2];
      }
  sums[0] = V;
  for (int a = 0; a < 3; ++a) sums[1 + a] = X[a];
  for (int a = 0; a < 6; ++a) sums[4 + a] = S[a];
}

const MscaleVdbModule kModule{kMscaleVdbModuleVersion, MSCALE_VDB_BUILD_ID, build, destroy, ballSums};

}  // namespace

extern "C" __attribute__((visibility("default"))) const MscaleVdbModule* mscale_vdb_module() { return &kModule; }
