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
  /// "least-squares" (the seed's choice) or "tangent" (the fallback below).
  std::string initialisation;
  size_t cgIterations = 0;

  /// l_ij for radii exp(u).
  std::vector<double> lengths(const mesh::SurfaceMesh& m, const std::vector<double>& u) const;
};

/// Initial radii by least squares of gamma_i + gamma_j = l_ij over the edges (normal
/// equations (D + A) gamma = b, the signless Laplacian, solved by Jacobi-preconditioned
/// conjugate gradients, the seed's PBCG). The seed assumes the solution is valid; it need not
/// be: some gamma_i may come out <= 0, or some I_ij < 0 (obtuse overlap, where the flow's energy
/// is no longer convex, REFERENCE §f). Then every radius falls back to the tangent-circle radius
/// min over incident faces ijk of (l_ij + l_ik - l_jk) / 2 (GUMESH), which gives I_ij >= 1
/// everywhere.
CirclePackingMetric initialMetric(const mesh::SurfaceMesh& m, const std::vector<double>& lengths);

}  // namespace mscale::ricci
