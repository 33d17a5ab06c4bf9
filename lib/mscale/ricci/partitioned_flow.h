// The partitioned parallel flow (seed 000 §3.1, "Parallelism"): the vertex set is split into
// P parts (METIS), each grown by overlap rings into a subdomain, so that every vertex is
// interior to the subdomain of its part; the subdomains are solved in parallel (TBB) and their
// results alternated with the others' until the whole system is solved.
#pragma once
#include <cstdint>
#include <vector>

#include "mscale/ricci/edge_matrix.h"

namespace mscale::ricci {

/// Restricted additive Schwarz for the flow's systems A_FF x_F = b_F: each outer iteration
/// solves every subdomain exactly (CG to the requested tolerance) with the current x fixed
/// outside it, in parallel, and keeps each vertex's value from its own part. Converges to the
/// solution of the whole system because A is positive definite on the free set (the
/// implicit step's I/dt + L) and the overlap is at least one ring; it stops at the same
/// relative residual as the sequential CG, so the flow agrees with the sequential one to that
/// tolerance (tested: tests/ricci). Deterministic: the partition (METIS with a fixed seed),
/// the local solves and the residual sums do not depend on the thread count.
class PartitionedSolver final : public LinearSolver {
 public:
  PartitionedSolver(const mesh::SurfaceMesh& mesh, size_t parts, size_t overlapRings = 2);

  SolveReport solve(const EdgeMatrix& A, const std::vector<uint8_t>& free, const std::vector<double>& b,
                    std::vector<double>& x, double tol) const override;

  size_t partCount() const { return parts_.size(); }
  /// The part owning each vertex.
  const std::vector<uint32_t>& owner() const { return owner_; }
  /// Outer (alternation) iterations of the last solve.
  size_t lastOuterIterations() const { return lastOuter_; }

 private:
  struct Part {
    std::vector<uint32_t> vertices;  // the subdomain, owned vertices first
    size_t owned = 0;
    // Local CSR over the subdomain: neighbour (local index, edge) inside, (global, edge) outside.
    std::vector<uint32_t> start, col, edge, haloStart, haloCol, haloEdge;
  };
  std::vector<Part> parts_;
  std::vector<uint32_t> owner_;
  mutable size_t lastOuter_ = 0;
};

}  // namespace mscale::ricci
