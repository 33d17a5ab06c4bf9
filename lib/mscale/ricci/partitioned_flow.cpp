#include "mscale/ricci/partitioned_flow.h"
#include "mscale/core/error.h"

#include <metis.h>

#include <cmath>
#include <string>

#include <tbb/parallel_for.h>

namespace mscale::ricci {

namespace {
/// Jacobi-preconditioned CG on one subdomain: rows are the subdomain's vertices, values from A
/// through the edge ids, the outside fixed (already moved into rhs). x: local start and result.
size_t localSolve(const EdgeMatrix& A, const std::vector<uint8_t>& freeLocal, const std::vector<uint32_t>& vertices,
                  const std::vector<uint32_t>& start, const std::vector<uint32_t>& col, const std::vector<uint32_t>& edge,
                  const std::vector<double>& rhs, std::vector<double>& x, double tol, size_t maxIterations) {
  const size_t n = vertices.size();
  auto row = [&](size_t i, const std::vector<double>& in) {
    if (!freeLocal[i]) return 0.0;
    double y = A.diagonal[vertices[i]] * in[i];
    for (uint32_t k = start[i]; k < start[i + 1]; ++k)
      if (freeLocal[col[k]]) y += A.offDiagonal[edge[k]] * in[col[k]];
    return y;
  };
  std::vector<double> r(n), z(n), p(n), q(n);
  double bb = 0, rr = 0, rz = 0;
  for (size_t i = 0; i < n; ++i) {
    r[i] = freeLocal[i] ? rhs[i] - row(i, x) : 0.0;
    bb += freeLocal[i] ? rhs[i] * rhs[i] : 0.0;
  }
  if (bb == 0) {
    std::fill(x.begin(), x.end(), 0.0);
    return 0;
  }
  for (size_t i = 0; i < n; ++i) {
    const double d = A.diagonal[vertices[i]];
    z[i] = freeLocal[i] ? (d > 0 ? r[i] / d : r[i]) : 0.0;
    rz += r[i] * z[i], rr += r[i] * r[i];
  }
  p = z;
  size_t it = 0;
  for (; rr > tol * tol * bb && it < maxIterations; ++it) {
    double pq = 0;
    for (size_t i = 0; i < n; ++i) q[i] = row(i, p), pq += p[i] * q[i];
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    double rzNew = 0;
    rr = 0;
    for (size_t i = 0; i < n; ++i) {
      x[i] += alpha * p[i], r[i] -= alpha * q[i], rr += r[i] * r[i];
      const double d = A.diagonal[vertices[i]];
      z[i] = freeLocal[i] ? (d > 0 ? r[i] / d : r[i]) : 0.0;
      rzNew += r[i] * z[i];
    }
    for (size_t i = 0; i < n; ++i) p[i] = z[i] + (rzNew / rz) * p[i];
    rz = rzNew;
  }
  return it;
}
}  // namespace

PartitionedSolver::PartitionedSolver(const mesh::SurfaceMesh& mesh, size_t parts, size_t overlapRings) {
  const size_t V = mesh.vertexCount();
  if (parts < 1) throw UsageError("PartitionedSolver: at least one part");
  // The vertex graph for METIS (CSR, each edge both ways).
  std::vector<idx_t> xadj(V + 1, 0), adjncy(2 * mesh.edgeCount());
  for (size_t e = 0; e < mesh.edgeCount(); ++e)
    for (uint32_t v : mesh.edge(e)) ++xadj[v + 1];
  for (size_t v = 0; v < V; ++v) xadj[v + 1] += xadj[v];
  std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
  std::vector<uint32_t> nbEdge(adjncy.size());
  for (size_t e = 0; e < mesh.edgeCount(); ++e) {
    const auto& ij = mesh.edge(e);
    nbEdge[size_t(fill[ij[0]])] = uint32_t(e), adjncy[size_t(fill[ij[0]]++)] = idx_t(ij[1]);
    nbEdge[size_t(fill[ij[1]])] = uint32_t(e), adjncy[size_t(fill[ij[1]]++)] = idx_t(ij[0]);
  }
  owner_.assign(V, 0);
  if (parts > 1) {
    idx_t nv = idx_t(V), ncon = 1, np = idx_t(parts), cut = 0;
    std::vector<idx_t> part(V, 0);
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 1;  // a fixed partition for a given mesh
    const int status = METIS_PartGraphKway(&nv, &ncon, xadj.data(), adjncy.data(), nullptr, nullptr, nullptr, &np,
                                           nullptr, nullptr, options, &cut, part.data());
    if (status != METIS_OK) throw std::runtime_error("METIS_PartGraphKway failed (status " + std::to_string(status) + ")");
    for (size_t v = 0; v < V; ++v) owner_[v] = uint32_t(part[v]);
  }
  parts_.resize(parts);
  std::vector<int32_t> local(V, -1);
  for (size_t p = 0; p < parts; ++p) {
    Part& P = parts_[p];
    for (size_t v = 0; v < V; ++v)
      if (owner_[v] == p) local[v] = int32_t(P.vertices.size()), P.vertices.push_back(uint32_t(v));
    P.owned = P.vertices.size();
    // Overlap: breadth-first rings around the owned vertices.
    for (size_t ringBegin = 0, k = 0; k < overlapRings; ++k) {
      const size_t ringEnd = P.vertices.size();
      for (size_t i = ringBegin; i < ringEnd; ++i)
        for (idx_t a = xadj[P.vertices[i]]; a < xadj[P.vertices[i] + 1]; ++a) {
          const uint32_t n = uint32_t(adjncy[size_t(a)]);
          if (local[n] < 0) local[n] = int32_t(P.vertices.size()), P.vertices.push_back(n);
        }
      ringBegin = ringEnd;
    }
    P.start.push_back(0);
    P.haloStart.push_back(0);
    for (uint32_t v : P.vertices) {
      for (idx_t a = xadj[v]; a < xadj[v + 1]; ++a) {
        const uint32_t n = uint32_t(adjncy[size_t(a)]);
        if (local[n] >= 0) {
          P.col.push_back(uint32_t(local[n])), P.edge.push_back(nbEdge[size_t(a)]);
        } else {
          P.haloCol.push_back(n), P.haloEdge.push_back(nbEdge[size_t(a)]);
        }
      }
      P.start.push_back(uint32_t(P.col.size()));
      P.haloStart.push_back(uint32_t(P.haloCol.size()));
    }
    for (uint32_t v : P.vertices) local[v] = -1;
  }
}

SolveReport PartitionedSolver::solve(const EdgeMatrix& A, const std::vector<uint8_t>& free, const std::vector<double>& b,
                                     std::vector<double>& x, double tol) const {
  const size_t V = b.size(), P = parts_.size();
  SolveReport rep;
  for (size_t v = 0; v < V; ++v)
    if (!free[v]) x[v] = 0;
  // |b_F|^2 and |r_F|^2 summed per part over owned vertices, then in part order.
  std::vector<double> partSum(P);
  auto sumOverParts = [&](auto&& term) {
    tbb::parallel_for(size_t(0), P, [&](size_t p) {
      double s = 0;
      for (size_t i = 0; i < parts_[p].owned; ++i) s += term(parts_[p].vertices[i]);
      partSum[p] = s;
    });
    double total = 0;
    for (double s : partSum) total += s;
    return total;
  };
  const double bb = sumOverParts([&](uint32_t v) { return free[v] ? b[v] * b[v] : 0.0; });
  if (bb == 0) {
    std::fill(x.begin(), x.end(), 0.0);
    rep.converged = true;
    return rep;
  }
  std::vector<double> next(V, 0.0);
  std::vector<size_t> iterations(P, 0);
  const size_t maxOuter = 200;
  for (lastOuter_ = 0; lastOuter_ < maxOuter; ++lastOuter_) {
    const double rr = sumOverParts([&](uint32_t v) {
      if (!free[v]) return 0.0;
      const double r = b[v] - A.row(v, x);
      return r * r;
    });
    rep.relativeResidual = std::sqrt(rr / bb);
    if (rr <= tol * tol * bb) {
      rep.converged = true;
      break;
    }
    tbb::parallel_for(size_t(0), P, [&](size_t p) {
      const Part& Q = parts_[p];
      const size_t n = Q.vertices.size();
      std::vector<uint8_t> freeLocal(n);
      std::vector<double> rhs(n), xl(n);
      for (size_t i = 0; i < n; ++i) {
        const uint32_t v = Q.vertices[i];
        freeLocal[i] = free[v];
        xl[i] = x[v];
        double r = b[v];
        for (uint32_t k = Q.haloStart[i]; k < Q.haloStart[i + 1]; ++k) r -= A.offDiagonal[Q.haloEdge[k]] * x[Q.haloCol[k]];
        rhs[i] = r;
      }
      iterations[p] += localSolve(A, freeLocal, Q.vertices, Q.start, Q.col, Q.edge, rhs, xl, tol * 0.1, 10 * n + 100);
      for (size_t i = 0; i < Q.owned; ++i) next[Q.vertices[i]] = xl[i];
    });
    for (size_t v = 0; v < V; ++v) x[v] = free[v] ? next[v] : 0.0;
  }
  for (size_t it : iterations) rep.iterations += it;
  return rep;
}

}  // namespace mscale::ricci
