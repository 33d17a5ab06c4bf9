#include "mscale/ricci/circle_packing.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mscale::ricci {

std::vector<double> CirclePackingMetric::lengths(const mesh::SurfaceMesh& m, const std::vector<double>& u) const {
  std::vector<double> l(m.edgeCount());
  for (size_t e = 0; e < l.size(); ++e) {
    const auto& ij = m.edge(e);
    const double gi = std::exp(u[ij[0]]), gj = std::exp(u[ij[1]]);
    l[e] = std::sqrt(std::max(0.0, gi * gi + gj * gj + 2 * gi * gj * inversive[e]));
  }
  return l;
}

namespace {
std::vector<double> inversiveDistances(const mesh::SurfaceMesh& m, const std::vector<double>& l,
                                       const std::vector<double>& g) {
  std::vector<double> I(m.edgeCount());
  for (size_t e = 0; e < I.size(); ++e) {
    const auto& ij = m.edge(e);
    I[e] = (l[e] * l[e] - g[ij[0]] * g[ij[0]] - g[ij[1]] * g[ij[1]]) / (2 * g[ij[0]] * g[ij[1]]);
  }
  return I;
}
}  // namespace

CirclePackingMetric initialMetric(const mesh::SurfaceMesh& m, const std::vector<double>& l) {
  const size_t V = m.vertexCount(), E = m.edgeCount();
  // (D + A) gamma = b with D the degrees, A the adjacency, b_i = sum of incident lengths.
  std::vector<double> deg(V, 0), b(V, 0);
  for (size_t e = 0; e < E; ++e)
    for (uint32_t v : m.edge(e)) deg[v] += 1, b[v] += l[e];
  auto apply = [&](const std::vector<double>& x, std::vector<double>& y) {
    for (size_t v = 0; v < V; ++v) y[v] = deg[v] * x[v];
    for (size_t e = 0; e < E; ++e) {
      const auto& ij = m.edge(e);
      y[ij[0]] += x[ij[1]];
      y[ij[1]] += x[ij[0]];
    }
  };
  CirclePackingMetric out;
  std::vector<double> x(V, 0), r = b, z(V), p(V), q(V);
  for (size_t v = 0; v < V; ++v) z[v] = deg[v] > 0 ? r[v] / (2 * deg[v]) : 0;  // Jacobi: diag = 2 deg
  p = z;
  double rz = 0, bb = 0;
  for (size_t v = 0; v < V; ++v) rz += r[v] * z[v], bb += b[v] * b[v];
  for (size_t it = 0; it < 10 * V + 100; ++it) {
    apply(p, q);
    double pq = 0;
    for (size_t v = 0; v < V; ++v) pq += p[v] * q[v];
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    double rr = 0;
    for (size_t v = 0; v < V; ++v) x[v] += alpha * p[v], r[v] -= alpha * q[v], rr += r[v] * r[v];
    out.cgIterations = it + 1;
    if (rr <= 1e-24 * bb) break;
    double rzNew = 0;
    for (size_t v = 0; v < V; ++v) z[v] = deg[v] > 0 ? r[v] / (2 * deg[v]) : 0, rzNew += r[v] * z[v];
    for (size_t v = 0; v < V; ++v) p[v] = z[v] + (rzNew / rz) * p[v];
    rz = rzNew;
  }
  bool valid = true;
  for (size_t v = 0; v < V; ++v)
    if (!m.isIsolated(v) && !(x[v] > 0)) valid = false;
  if (valid) {
    out.gamma = x;
    out.inversive = inversiveDistances(m, l, x);
    for (double I : out.inversive) valid = valid && I >= 0;
  }
  if (valid) {
    out.initialisation = "least-squares";
    return out;
  }
  // Fallback: tangent-circle radii, gamma_i + gamma_j <= l_ij on every edge, so I_ij >= 1.
  std::vector<double> g(V, std::numeric_limits<double>::infinity());
  for (size_t f = 0; f < m.faceCount(); ++f)
    for (int c = 0; c < 3; ++c) {
      // Corner c: the two edges at it are those opposite the other two corners.
      const double lj = l[m.faceEdge(f, (c + 1) % 3)], lk = l[m.faceEdge(f, (c + 2) % 3)], lo = l[m.faceEdge(f, c)];
      g[m.face(f)[size_t(c)]] = std::min(g[m.face(f)[size_t(c)]], (lj + lk - lo) / 2);
    }
  for (double& v : g)
    if (!std::isfinite(v)) v = 1;  // isolated vertices: any radius, no edge uses it
  out.gamma = g;
  out.inversive = inversiveDistances(m, l, g);
  out.initialisation = "tangent";
  return out;
}

}  // namespace mscale::ricci
