#include "mscale/ricci/circle_packing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

namespace mscale::ricci {

std::vector<double> CirclePackingMetric::lengths(const mesh::SurfaceMesh& m, const std::vector<double>& u) const {
  std::vector<double> l(m.edgeCount());
  tbb::parallel_for(size_t(0), l.size(), [&](size_t e) {
    const auto& ij = m.edge(e);
    const double gi = std::exp(u[ij[0]]), gj = std::exp(u[ij[1]]);
    l[e] = std::sqrt(std::max(0.0, gi * gi + gj * gj + 2 * gi * gj * inversive[e]));
  });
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

CirclePackingMetric initialMetric(const mesh::SurfaceMesh& m, const std::vector<double>& l, RadiusInit init) {
  const size_t V = m.vertexCount(), E = m.edgeCount();
  CirclePackingMetric out;
  std::vector<double> g(V, std::numeric_limits<double>::infinity());
  if (init == RadiusInit::Tangent) {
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
  // Bounds, and the normal equations deg_i gamma_i + sum_{j~i} gamma_j = sum_{j~i} l_ij.
  std::vector<double> hi(V, std::numeric_limits<double>::infinity()), b(V, 0.0);
  std::vector<std::vector<uint32_t>> nb(V);
  for (size_t e = 0; e < E; ++e) {
    const auto& ij = m.edge(e);
    for (int s = 0; s < 2; ++s) {
      hi[ij[s]] = std::min(hi[ij[s]], l[e] / std::sqrt(2.0));
      b[ij[s]] += l[e];
      nb[ij[s]].push_back(ij[1 - s]);
    }
  }
  auto clampTo = [&](size_t v, double x) { return std::clamp(x, hi[v] / 20, hi[v]); };
  // Start: the tangent-free guess l-bar/2 per vertex, inside the box.
  for (size_t v = 0; v < V; ++v)
    g[v] = nb[v].empty() ? 1.0 : clampTo(v, b[v] / (2 * double(nb[v].size())));
  // Projected Gauss-Seidel, vertices in index order (deterministic), until no radius moves by
  // more than 1e-10 of its bound.
  for (out.sweeps = 0; out.sweeps < 20000; ) {
    double moved = 0;
    for (size_t v = 0; v < V; ++v) {
      if (nb[v].empty()) continue;
      double s = b[v];
      for (uint32_t j : nb[v]) s -= g[j];
      const double x = clampTo(v, s / double(nb[v].size()));
      moved = std::max(moved, std::fabs(x - g[v]) / hi[v]);
      g[v] = x;
    }
    ++out.sweeps;
    if (moved < 1e-10) break;
  }
  for (size_t v = 0; v < V; ++v)
    if (!nb[v].empty() && (g[v] <= hi[v] / 20 || g[v] >= hi[v])) ++out.radiiAtBound;
  out.gamma = g;
  out.inversive = inversiveDistances(m, l, g);
  out.initialisation = "bounded-least-squares";
  return out;
}

}  // namespace mscale::ricci
