// A second, independent solid for integral invariants: OpenVDB's level set of a closed mesh
// (tools::meshToLevelSet, interior flood-filled), with ball moments summed voxel by voxel.
// O((r/h)^3) per ball against the columns' O((r/h)^2): the reference the column solid is
// tested against on real meshes, and `mscale curvature --engine vdb`. No OpenVDB type here.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mscale/volume/integral_invariants.h"

namespace mscale::volume {

class VdbSolid {
 public:
  /// positions (3V, a centred frame) and the triangles of a closed mesh; voxel size h; the
  /// narrow band is 3 voxels, the rest of the interior comes from the level set's sign.
  VdbSolid(const std::vector<double>& positions, const std::vector<std::array<uint32_t, 3>>& triangles, double h);
  ~VdbSolid();
  /// The moments of B_r(p) ∩ solid (about p), voxel centres inside both, each voxel a cube of
  /// side h (its own spread adds h^2/12 on the diagonal).
  BallMoments ballMoments(const std::array<double, 3>& p, double r) const;
  double voxelSize() const { return h_; }

 private:
  struct Grid;
  std::unique_ptr<Grid> grid_;
  double h_;
};

}  // namespace mscale::volume
