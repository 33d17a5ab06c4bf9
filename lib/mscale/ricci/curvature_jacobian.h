// The Jacobian of the vertex curvatures with respect to the conformal factors of an
// inversive-distance circle packing, L = dK/du (REFERENCE.md §f): the Hessian of the Ricci
// energy (seed 000 Eq. 10) and the matrix of the flow's implicit steps and Newton solves.
#pragma once
#include <array>
#include <vector>

#include "mscale/mesh/surface_mesh.h"
#include "mscale/ricci/edge_matrix.h"

namespace mscale::ricci {

/// Signed distances h from the power centre of the three circles to the face's edges, divided
/// by the edge lengths: result[c] = h / l of the edge opposite corner c. The face is laid out
/// in the plane from its current lengths a[c] (opposite corner c) and radii g[c]; the power
/// centre o has equal power |o - v|^2 - g_v^2 to all three circles; h > 0 when o is on the
/// face's side of the edge. d theta_i / d u_j = h_ij / l_ij for the edge ij, and
/// d theta_i / d u_i = -(h_ij / l_ij + h_ik / l_ik): rows sum to zero (angles are scale invariant).
std::array<double, 3> powerCentreWeights(const std::array<double, 3>& a, const std::array<double, 3>& g);

/// L_ij = -w_ij, L_ii = sum_j w_ij, w_ij = sum over the faces at edge ij of h_ij / l_ij, for
/// lengths l (per edge) and radii gamma (per vertex). Positive semi-definite when every
/// inversive distance is >= 0 (Guo 2011; REFERENCE.md §f measured it), although single w_ij
/// may be negative (the power centre outside the face). A degenerate face (the triangle
/// inequality broken) adds nothing: its extended angles (0, 0, pi) do not depend on u.
EdgeMatrix curvatureJacobian(const mesh::SurfaceMesh& mesh, const std::vector<double>& lengths,
                             const std::vector<double>& gamma);
/// The same, into `L` (a matrix of this mesh: its adjacency is reused).
void curvatureJacobian(const mesh::SurfaceMesh& mesh, const std::vector<double>& lengths,
                       const std::vector<double>& gamma, EdgeMatrix& L);

}  // namespace mscale::ricci
