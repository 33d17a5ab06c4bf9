// Geodesic balls by fast marching on triangles (Kimmel and Sethian 1998, REFERENCE.md §j), on
// the intrinsic metric (edge lengths only), truncated at a radius: the support regions
// U(v, t) of seed 000 Eq. 16. Instead of the seed's explicit front propagation (Eq. 17, speed a
// tenth of the mean edge length) the arrival times are solved directly, which is the same front.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "mscale/mesh/intrinsic_geometry.h"

namespace mscale::mesh {

/// Reusable scratch space: one per thread; each call touches only the ball it returns.
class GeodesicBall {
 public:
  explicit GeodesicBall(const IntrinsicGeometry& geometry);

  /// The vertices within `radius` of `source` with their distances, in order of distance.
  /// Update of C from a face ABC with known A, B: the planar-wave solution through the face when
  /// the angle at C is not obtuse and the characteristic crosses AB; otherwise (and always as a
  /// bound) the edge paths T_A + |AC|, T_B + |BC|. On obtuse corners this is Dijkstra on edges
  /// (an over-estimate of up to 15%, REFERENCE §j); the seed's meshes are mostly acute.
  const std::vector<std::pair<uint32_t, double>>& compute(uint32_t source, double radius);

 private:
  void update(uint32_t f, int cA, int cB, int cC);
  const IntrinsicGeometry* geo_;
  std::vector<double> dist_;
  std::vector<uint8_t> known_;
  std::vector<uint32_t> touched_;
  std::vector<std::pair<uint32_t, double>> ball_;
  std::vector<std::pair<double, uint32_t>> heap_;
};

}  // namespace mscale::mesh
