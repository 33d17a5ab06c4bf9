#include "mscale/volume/vdb_solid.h"

#include <cmath>

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

namespace mscale::volume {

struct VdbSolid::Grid {
  openvdb::FloatGrid::Ptr sdf;
};

VdbSolid::VdbSolid(const std::vector<double>& P, const std::vector<std::array<uint32_t, 3>>& T, double h)
    : grid_(std::make_unique<Grid>()), h_(h) {
  openvdb::initialize();
  std::vector<openvdb::Vec3s> points(P.size() / 3);
  for (size_t v = 0; v < points.size(); ++v) points[v] = openvdb::Vec3s(float(P[3 * v]), float(P[3 * v + 1]), float(P[3 * v + 2]));
  std::vector<openvdb::Vec3I> tris(T.size());
  for (size_t f = 0; f < T.size(); ++f) tris[f] = openvdb::Vec3I(T[f][0], T[f][1], T[f][2]);
  const auto xform = openvdb::math::Transform::createLinearTransform(h);
  grid_->sdf = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, tris, 3.0f);
}

VdbSolid::~VdbSolid() = default;

BallMoments VdbSolid::ballMoments(const std::array<double, 3>& p, double r) const {
  BallMoments m;
  auto acc = grid_->sdf->getConstAccessor();
  // Voxel (i, j, k) has its centre at (i, j, k) h (OpenVDB's cell-centred index space).
  const long lo[3] = {long(std::floor((p[0] - r) / h_)), long(std::floor((p[1] - r) / h_)), long(std::floor((p[2] - r) / h_))};
  const long hi[3] = {long(std::ceil((p[0] + r) / h_)), long(std::ceil((p[1] + r) / h_)), long(std::ceil((p[2] + r) / h_))};
  double V = 0, X[3] = {0, 0, 0}, S[6] = {0, 0, 0, 0, 0, 0};
  for (long i = lo[0]; i <= hi[0]; ++i)
    for (long j = lo[1]; j <= hi[1]; ++j)
      for (long k = lo[2]; k <= hi[2]; ++k) {
        const double d[3] = {double(i) * h_ - p[0], double(j) * h_ - p[1], double(k) * h_ - p[2]};
        if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > r * r) continue;
        if (!(acc.getValue(openvdb::Coord(int(i), int(j), int(k))) < 0)) continue;
        V += 1;
        for (int a = 0; a < 3; ++a) X[a] += d[a];
        S[0] += d[0] * d[0], S[1] += d[1] * d[1], S[2] += d[2] * d[2];
        S[3] += d[0] * d[1], S[4] += d[0] * d[2], S[5] += d[1] * d[2];
      }
  const double v = h_ * h_ * h_, cell = h_ * h_ / 12;
  m.volume = v * V;
  m.first = {v * X[0], v * X[1], v * X[2]};
  m.second = {v * (S[0] + cell * V), v * (S[1] + cell * V), v * (S[2] + cell * V), v * S[3], v * S[4], v * S[5]};
  return m;
}

}  // namespace mscale::volume
