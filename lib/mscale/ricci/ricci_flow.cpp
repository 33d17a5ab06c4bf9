#include "mscale/ricci/ricci_flow.h"

#include <cmath>

namespace mscale::ricci {

bool validMetric(const mesh::SurfaceMesh& m, const std::vector<double>& l) {
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const double a = l[m.faceEdge(f, 0)], b = l[m.faceEdge(f, 1)], c = l[m.faceEdge(f, 2)];
    if (!(a > 0 && b > 0 && c > 0 && a < b + c && b < a + c && c < a + b)) return false;
  }
  return true;
}

RicciFlow::RicciFlow(const mesh::SurfaceMesh& mesh, CirclePackingMetric metric)
    : mesh_(&mesh), metric_(std::move(metric)) {
  const size_t V = mesh.vertexCount();
  u_.resize(V);
  for (size_t v = 0; v < V; ++v) u_[v] = std::log(metric_.gamma[v]);
  l_ = metric_.lengths(mesh, u_);
  measure();
  target_.assign(V, 0.0);
  if (mesh.boundaryLoops().empty()) {
    double A = 0;
    std::vector<double> Ai(V, 0.0);
    for (size_t v = 0; v < V; ++v)
      if (!mesh.isIsolated(v)) Ai[v] = geo_->mixedArea(v), A += Ai[v];
    for (size_t v = 0; v < V; ++v) target_[v] = 2 * M_PI * double(mesh.eulerCharacteristic()) * Ai[v] / A;
  }
}

void RicciFlow::measure() {
  geo_ = std::make_unique<mesh::IntrinsicGeometry>(*mesh_, l_);
  K_.resize(mesh_->vertexCount());
  for (size_t v = 0; v < K_.size(); ++v) K_[v] = geo_->angleDeficit(v);
}

double RicciFlow::step(double dt) {
  std::vector<double> u(u_.size());
  for (int tries = 0; tries <= 40; ++tries, dt /= 2) {
    for (size_t v = 0; v < u.size(); ++v) {
      const bool free = !mesh_->isBoundaryVertex(v) && !mesh_->isIsolated(v);
      u[v] = free ? u_[v] + dt * (target_[v] - K_[v]) : u_[v];
    }
    std::vector<double> l = metric_.lengths(*mesh_, u);
    if (!validMetric(*mesh_, l)) {
      ++halvings_;
      continue;
    }
    u_.swap(u);
    l_.swap(l);
    measure();
    t_ += dt;
    return dt;
  }
  return 0;
}

}  // namespace mscale::ricci
