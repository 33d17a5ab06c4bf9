// The inversive-distance circle-packing metric of a mesh (seed 000 §2.2, Algorithm 1 step 1;
// REFERENCE.md §f): a radius gamma_i per vertex and an inversive distance I_ij per edge with
// l_ij^2 = gamma_i^2 + gamma_j^2 + 2 gamma_i gamma_j I_ij. Intrinsic: edge lengths in, edge
// lengths out.
#pragma once
#include <string>
#include <vector>

#include "mscale/mesh/surface_mesh.h"

namespace mscale::ricci {

struct CirclePackingMetric {
  std::vector<double> gamma;     // per vertex
  std::vector<double> inversive; // per edge, I_ij (the seed's w_ij)
  /// "bounded-least-squares" (the default) or "tangent".
  std::string initialisation;
  size_t sweeps = 0;        // projected Gauss-Seidel sweeps of the bounded least squares
  size_t radiiAtBound = 0;  // radii held at a bound

  /// l_ij for radii exp(u).
  std::vector<double> lengths(const mesh::SurfaceMesh& m, const std::vector<double>& u) const;
};

enum class RadiusInit {
  /// Least squares of gamma_i + gamma_j = l_ij (seed 000 Eq. 8 and 9) under the bounds
  /// lo_i <= gamma_i <= hi_i, hi_i = min_j l_ij / sqrt(2), lo_i = hi_i / 20. The seed solves
  /// it unbounded (PBCG), which on scanned meshes gives radii <= 0 (faces/neutral.ply: 36 of
  /// 7,118) and obtuse overlaps I_ij < 0, where the energy is not convex (REFERENCE §f). The upper
  /// bound makes gamma_i^2 + gamma_j^2 <= l_ij^2 on every edge, i.e. I_ij >= 0; the lower one keeps
  /// ln gamma and the inversive distances bounded. This project's choice; solved by projected
  /// Gauss-Seidel on the normal equations (D + A) gamma = b (the signless Laplacian, positive
  /// definite on a triangle mesh), which converges for a convex quadratic over a box.
  BoundedLeastSquares,
  /// gamma_i = min over incident faces ijk of (l_ij + l_ik - l_jk) / 2 (GUMESH), I_ij >= 1.
  Tangent,
};

/// The circle-packing metric reproducing `lengths` exactly (I_ij from the radii and lengths).
CirclePackingMetric initialMetric(const mesh::SurfaceMesh& m, const std::vector<double>& lengths,
                                  RadiusInit init = RadiusInit::BoundedLeastSquares);

}  // namespace mscale::ricci
