// EdgeMatrix: a symmetric matrix with the sparsity of a mesh's vertex graph (a diagonal entry
// per vertex, an off-diagonal entry per edge), and a Jacobi-preconditioned conjugate-gradient
// solve over a subset of free vertices. The Ricci flow's Jacobian and the circle-packing normal
// equations are both of this form.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "mscale/mesh/surface_mesh.h"

namespace mscale::ricci {

class EdgeMatrix {
 public:
  explicit EdgeMatrix(const mesh::SurfaceMesh& mesh);

  std::vector<double> diagonal;  // per vertex
  std::vector<double> offDiagonal;  // per edge (SurfaceMesh::edge order)

  /// y = A x, one row at a time (each row's sum in a fixed order, so the result does not
  /// depend on how rows are shared among threads).
  void apply(const std::vector<double>& x, std::vector<double>& y) const;
  /// diagonal[v] = -sum of the off-diagonal entries of row v (zero row sums, as for dK/du).
  void setZeroRowSums();
  /// Row v of A times x.
  double row(size_t v, const std::vector<double>& x) const;
  const mesh::SurfaceMesh& mesh() const { return *mesh_; }
  /// Vertex adjacency (CSR): the neighbours of v are col[start[v] .. start[v+1]), joined by the
  /// edges edge[...]; shared by the matrices of one mesh.
  struct Adjacency {
    std::vector<uint32_t> start, col, edge;
  };
  const Adjacency& adjacency() const { return *adj_; }

 private:
  const mesh::SurfaceMesh* mesh_;
  std::shared_ptr<const Adjacency> adj_;
};

struct SolveReport {
  size_t iterations = 0;
  double relativeResidual = 0;
  bool converged = false;
};

/// Solves A_FF x_F = b_F on the vertices with free[v] != 0 (x = 0 elsewhere, as if those rows
/// were Dirichlet rows) by Jacobi-preconditioned CG, stopping when |r| <= tol |b|. `x` holds
/// the start on entry. A must be positive semi-definite on the free set and b consistent with
/// its kernel; a non-positive curvature p.Ap stops the solve (converged = false). Rows run in
/// parallel, and dot products are summed in blocks of rows in a fixed order: the result does
/// not depend on the thread count.
/// The vectors of a CG solve, kept by a caller that solves many systems of one mesh (the flow:
/// one or more per step): fresh vectors of this size cost a page fault per 4 KB, and on a
/// virtual machine that was most of a solve's set-up.
struct CgBuffers {
  std::vector<double> slotValue, rest, inverse, r, z, p, q;
  std::vector<uint32_t> slotCol;
};

SolveReport solveConjugateGradient(const EdgeMatrix& A, const std::vector<uint8_t>& free,
                                   const std::vector<double>& b, std::vector<double>& x, double tol,
                                   size_t maxIterations, CgBuffers* buffers = nullptr);

/// How the flow solves its linear systems: sequential CG (the default) or the partitioned
/// solver of ricci/partitioned_flow.h.
class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual SolveReport solve(const EdgeMatrix& A, const std::vector<uint8_t>& free, const std::vector<double>& b,
                            std::vector<double>& x, double tol) const = 0;
};

}  // namespace mscale::ricci
