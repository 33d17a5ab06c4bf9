#include "mscale/salient/surface_descriptors.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <limits>
#include <queue>

namespace mscale::salient {

std::vector<double> vertexAreas(const mesh::SurfaceMesh& m, const std::vector<double>& P) {
  std::vector<double> a(m.vertexCount(), 0.0);
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const auto& t = m.face(f);
    const double* A = &P[3 * size_t(t[0])];
    const double* B = &P[3 * size_t(t[1])];
    const double* C = &P[3 * size_t(t[2])];
    const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, w[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double area = 0.5 * std::hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]);
    for (uint32_t v : t) a[v] += area / 3;
  }
  return a;
}

std::vector<double> curvatureFunction(const std::vector<volume::CurvatureEstimate>& e, CurvatureFunction f) {
  std::vector<double> c(e.size(), 0.0);
  for (size_t v = 0; v < e.size(); ++v) {
    if (e[v].status != volume::CurvatureStatus::Ok) continue;
    c[v] = f == CurvatureFunction::AbsGaussian ? std::fabs(e[v].k1 * e[v].k2)
                                               : std::max(std::fabs(e[v].k1), std::fabs(e[v].k2));
  }
  return c;
}

std::vector<SurfaceDescriptor> growDescriptors(const mesh::SurfaceMesh& m, const std::vector<double>& P,
                                               const std::vector<volume::CurvatureEstimate>& est, double r,
                                               const DescriptorOptions& o) {
  const size_t V = m.vertexCount();
  const std::vector<double> area = vertexAreas(m, P);
  const std::vector<double> curv = curvatureFunction(est, o.curvature);
  double maxK = 0, meanArea = 0;
  size_t used = 0;
  for (size_t v = 0; v < V; ++v) {
    if (m.isIsolated(v)) continue;
    if (est[v].status == volume::CurvatureStatus::Ok) maxK = std::max(maxK, std::fabs(est[v].k1 * est[v].k2));
    meanArea += area[v], ++used;
  }
  meanArea /= double(std::max<size_t>(used, 1));
  const double ratio = thresholdRatioFor(o, m.faceCount());
  const double threshold = ratio * maxK * meanArea;
  const double maxExtent = o.maxExtentRadii * r;

  std::vector<uint32_t> order;
  for (size_t v = 0; v < V; ++v)
    if (!m.isIsolated(v) && est[v].status == volume::CurvatureStatus::Ok) order.push_back(uint32_t(v));
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return curv[a] > curv[b]; });

  std::vector<uint8_t> covered(V, 0);
  std::vector<double> dist(V, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> touched;
  std::vector<SurfaceDescriptor> out;
  using Item = std::pair<double, uint32_t>;
  for (uint32_t p : order) {
    if (covered[p]) continue;
    const auto& e = est[p];
    const double* c = &P[3 * size_t(p)];
    SurfaceDescriptor d{p, curv[p], {}, 0};
    double error = 0;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    dist[p] = 0;
    touched.push_back(p);
    heap.push({0, p});
    while (!heap.empty()) {
      const auto [dq, q] = heap.top();
      heap.pop();
      if (dq > dist[q]) continue;
      const double* x = &P[3 * size_t(q)];
      const double rel[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
      const double qx = rel[0] * e.dir1[0] + rel[1] * e.dir1[1] + rel[2] * e.dir1[2];
      const double qy = rel[0] * e.dir2[0] + rel[1] * e.dir2[1] + rel[2] * e.dir2[2];
      const double s = 1 + (e.k1 * qx) * (e.k1 * qx) + (e.k2 * qy) * (e.k2 * qy);
      const double Khat = e.k1 * e.k2 / (s * s);  // Eq. 1
      const double Kq = est[q].status == volume::CurvatureStatus::Ok ? est[q].k1 * est[q].k2 : Khat;
      const double added = o.signedError ? area[q] * (Khat - Kq) : area[q] * std::fabs(Khat - Kq);
      if (q != p && (std::fabs(error + added) > threshold || dq > maxExtent)) break;
      error += added;
      dist[q] = -std::numeric_limits<double>::infinity();  // taken: later pops and relaxations skip it
      d.vertices.push_back(q);
      d.area += area[q];
      covered[q] = 1;
      for (uint32_t e : m.vertexEdges(q)) {
        const uint32_t n = m.opposite(e, q);
        const double* y = &P[3 * size_t(n)];
        const double dn = dq + std::hypot(y[0] - x[0], y[1] - x[1], y[2] - x[2]);
        if (dn < dist[n]) {
          if (std::isinf(dist[n])) touched.push_back(n);
          dist[n] = dn;
          heap.push({dn, n});
        }
      }
    }
    for (uint32_t v : touched) dist[v] = std::numeric_limits<double>::infinity();
    touched.clear();
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace mscale::salient
