#include "mscale/ricci/edge_matrix.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace mscale::ricci {

EdgeMatrix::EdgeMatrix(const mesh::SurfaceMesh& mesh)
    : diagonal(mesh.vertexCount(), 0.0), offDiagonal(mesh.edgeCount(), 0.0), mesh_(&mesh) {
  const size_t V = mesh.vertexCount(), E = mesh.edgeCount();
  auto adj = std::make_shared<Adjacency>();
  adj->start.assign(V + 1, 0);
  for (size_t e = 0; e < E; ++e)
    for (uint32_t v : mesh.edge(e)) ++adj->start[v + 1];
  for (size_t v = 0; v < V; ++v) adj->start[v + 1] += adj->start[v];
  adj->col.resize(2 * E);
  adj->edge.resize(2 * E);
  std::vector<uint32_t> fill(adj->start.begin(), adj->start.end() - 1);
  for (size_t e = 0; e < E; ++e) {
    const auto& ij = mesh.edge(e);
    adj->col[fill[ij[0]]] = ij[1], adj->edge[fill[ij[0]]++] = uint32_t(e);
    adj->col[fill[ij[1]]] = ij[0], adj->edge[fill[ij[1]]++] = uint32_t(e);
  }
  adj_ = std::move(adj);
}

double EdgeMatrix::row(size_t v, const std::vector<double>& x) const {
  const Adjacency& a = *adj_;
  double y = diagonal[v] * x[v];
  for (uint32_t k = a.start[v]; k < a.start[v + 1]; ++k) y += offDiagonal[a.edge[k]] * x[a.col[k]];
  return y;
}

void EdgeMatrix::setZeroRowSums() {
  tbb::parallel_for(size_t(0), diagonal.size(), [&](size_t v) {
    double d = 0;
    for (uint32_t k = adj_->start[v]; k < adj_->start[v + 1]; ++k) d -= offDiagonal[adj_->edge[k]];
    diagonal[v] = d;
  });
}

void EdgeMatrix::apply(const std::vector<double>& x, std::vector<double>& y) const {
  y.resize(x.size());
  for (size_t v = 0; v < x.size(); ++v) y[v] = row(v, x);
}

SolveReport solveConjugateGradient(const EdgeMatrix& A, const std::vector<uint8_t>& free,
                                   const std::vector<double>& b, std::vector<double>& x, double tol,
                                   size_t maxIterations) {
  const size_t V = b.size();
  SolveReport rep;
  std::vector<double> r(V, 0.0), z(V, 0.0), p(V, 0.0), q(V, 0.0);
  for (size_t v = 0; v < V; ++v)
    if (!free[v]) x[v] = 0;
  auto applyFree = [&](const std::vector<double>& in, std::vector<double>& out) {
    for (size_t v = 0; v < V; ++v) out[v] = free[v] ? A.row(v, in) : 0.0;
  };
  applyFree(x, q);
  double bb = 0;
  for (size_t v = 0; v < V; ++v)
    if (free[v]) r[v] = b[v] - q[v], bb += b[v] * b[v];
  if (bb == 0) {
    for (double& xv : x) xv = 0;
    rep.converged = true;
    return rep;
  }
  auto precondition = [&] {
    double rz = 0;
    for (size_t v = 0; v < V; ++v) {
      z[v] = free[v] ? (A.diagonal[v] > 0 ? r[v] / A.diagonal[v] : r[v]) : 0.0;
      rz += r[v] * z[v];
    }
    return rz;
  };
  double rz = precondition(), rr = 0;
  for (size_t v = 0; v < V; ++v) rr += r[v] * r[v];
  p = z;
  const double stop = tol * tol * bb;
  while (rr > stop && rep.iterations < maxIterations) {
    applyFree(p, q);
    double pq = 0;
    for (size_t v = 0; v < V; ++v) pq += p[v] * q[v];
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    rr = 0;
    for (size_t v = 0; v < V; ++v) x[v] += alpha * p[v], r[v] -= alpha * q[v], rr += r[v] * r[v];
    ++rep.iterations;
    const double rzNew = precondition();
    for (size_t v = 0; v < V; ++v) p[v] = z[v] + (rzNew / rz) * p[v];
    rz = rzNew;
  }
  rep.relativeResidual = std::sqrt(rr / bb);
  rep.converged = rr <= stop;
  return rep;
}

}  // namespace mscale::ricci
