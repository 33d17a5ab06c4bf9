#include "mscale/ricci/edge_matrix.h"

#include <algorithm>
#include <array>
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

namespace {

/// Rows in blocks of a fixed size: every parallel loop below sums a block in row order and the
/// blocks in block order, so the dot products, and so the iterates, do not depend on the
/// thread count.
constexpr size_t kBlock = 2048;

/// The sums over rows of perRow(v) (an array of N terms per row), by blocks.
template <size_t N, class PerRow>
std::array<double, N> blockedSums(size_t n, std::vector<std::array<double, N>>& partial, const PerRow& perRow) {
  const size_t blocks = (n + kBlock - 1) / kBlock;
  partial.assign(blocks, std::array<double, N>{});
  tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
    std::array<double, N> s{};
    for (size_t v = b * kBlock, end = std::min(n, v + kBlock); v < end; ++v) {
      const std::array<double, N> t = perRow(v);
      for (size_t i = 0; i < N; ++i) s[i] += t[i];
    }
    partial[b] = s;
  });
  std::array<double, N> s{};
  for (const auto& t : partial)
    for (size_t i = 0; i < N; ++i) s[i] += t[i];
  return s;
}

}  // namespace

SolveReport solveConjugateGradient(const EdgeMatrix& A, const std::vector<uint8_t>& free,
                                   const std::vector<double>& b, std::vector<double>& x, double tol,
                                   size_t maxIterations, CgBuffers* buffers) {
  const size_t V = b.size();
  SolveReport rep;
  CgBuffers local;
  CgBuffers& B = buffers ? *buffers : local;
  for (size_t v = 0; v < V; ++v)
    if (!free[v]) x[v] = 0;
  // The entries gathered once, in adjacency order, for the iterations to read in a row: the
  // first kWidth of each row in fixed-width slots (padded with zeros in the row's own column;
  // a loop of fixed length runs without branch misses, and a mesh vertex has about 6
  // neighbours), the rest, if any, from the adjacency. An entry in a non-free column is 0: x
  // and p are 0 there, so it would add nothing anyway.
  constexpr size_t kWidth = 8;
  const EdgeMatrix::Adjacency& adj = A.adjacency();
  std::vector<double> &slotValue = B.slotValue, &rest = B.rest, &inverse = B.inverse, &r = B.r, &z = B.z, &p = B.p,
                      &q = B.q;
  std::vector<uint32_t>& slotCol = B.slotCol;
  // Sized, not zeroed: the loop below writes every slot, and every entry of `rest` the rows read.
  slotValue.resize(kWidth * V), rest.resize(adj.col.size()), slotCol.resize(kWidth * V);
  tbb::parallel_for(size_t(0), V, [&](size_t v) {
    for (size_t j = 0; j < kWidth; ++j) slotValue[kWidth * v + j] = 0.0, slotCol[kWidth * v + j] = uint32_t(v);
    for (uint32_t k = adj.start[v], j = 0; k < adj.start[v + 1]; ++k, ++j) {
      const double a = free[adj.col[k]] ? A.offDiagonal[adj.edge[k]] : 0.0;
      if (j < kWidth) slotValue[kWidth * v + j] = a, slotCol[kWidth * v + j] = adj.col[k];
      else rest[k] = a;
    }
  });
  auto row = [&](size_t v, const std::vector<double>& in) {
    double y = A.diagonal[v] * in[v];
    const double* a = &slotValue[kWidth * v];
    const uint32_t* c = &slotCol[kWidth * v];
    for (size_t j = 0; j < kWidth; ++j) y += a[j] * in[c[j]];
    for (uint32_t k = adj.start[v] + uint32_t(kWidth); k < adj.start[v + 1]; ++k) y += rest[k] * in[adj.col[k]];
    return y;
  };
  // Jacobi preconditioner; a row without a positive diagonal is left as it is.
  inverse.assign(V, 0.0);
  for (size_t v = 0; v < V; ++v)
    if (free[v]) inverse[v] = A.diagonal[v] > 0 ? 1 / A.diagonal[v] : 1.0;
  for (std::vector<double>* w : {&r, &z, &p, &q}) w->assign(V, 0.0);
  std::vector<std::array<double, 1>> partial1;
  std::vector<std::array<double, 2>> partial2;
  const double bb = blockedSums<1>(V, partial1, [&](size_t v) -> std::array<double, 1> {
    if (!free[v]) return {0.0};
    r[v] = b[v] - row(v, x);
    return {b[v] * b[v]};
  })[0];
  if (bb == 0) {
    for (double& xv : x) xv = 0;
    rep.converged = true;
    return rep;
  }
  auto [rz, rr] = blockedSums<2>(V, partial2, [&](size_t v) -> std::array<double, 2> {
    z[v] = inverse[v] * r[v];
    p[v] = z[v];
    return {r[v] * z[v], r[v] * r[v]};
  });
  const double stop = tol * tol * bb;
  while (rr > stop && rep.iterations < maxIterations) {
    const double pq = blockedSums<1>(V, partial1, [&](size_t v) -> std::array<double, 1> {
      q[v] = free[v] ? row(v, p) : 0.0;
      return {p[v] * q[v]};
    })[0];
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    // One pass: x, r and z move, and r.z and r.r are summed.
    const auto [rzNew, rrNew] = blockedSums<2>(V, partial2, [&](size_t v) -> std::array<double, 2> {
      x[v] += alpha * p[v], r[v] -= alpha * q[v], z[v] = inverse[v] * r[v];
      return {r[v] * z[v], r[v] * r[v]};
    });
    ++rep.iterations;
    const double beta = rzNew / rz;
    tbb::parallel_for(size_t(0), (V + kBlock - 1) / kBlock, [&](size_t blk) {
      for (size_t v = blk * kBlock, end = std::min(V, v + kBlock); v < end; ++v) p[v] = z[v] + beta * p[v];
    });
    rz = rzNew, rr = rrNew;
  }
  rep.relativeResidual = std::sqrt(rr / bb);
  rep.converged = rr <= stop;
  return rep;
}

}  // namespace mscale::ricci
