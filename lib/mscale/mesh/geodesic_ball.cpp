#include "mscale/mesh/geodesic_ball.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace mscale::mesh {

GeodesicBall::GeodesicBall(const IntrinsicGeometry& geometry)
    : geo_(&geometry),
      dist_(geometry.mesh().vertexCount(), std::numeric_limits<double>::infinity()),
      known_(geometry.mesh().vertexCount(), 0) {}

void GeodesicBall::update(uint32_t f, int cA, int cB, int cC) {
  const SurfaceMesh& m = geo_->mesh();
  const auto& t = m.face(f);
  uint32_t A = t[size_t(cA)], B = t[size_t(cB)];
  const uint32_t C = t[size_t(cC)];
  double a = geo_->length(m.faceEdge(f, cA)), b = geo_->length(m.faceEdge(f, cB));  // |BC|, |AC|
  if (dist_[A] > dist_[B]) std::swap(A, B), std::swap(a, b);
  const double TA = dist_[A], TB = dist_[B];
  double T = std::min(TA + b, TB + a);
  const double theta = geo_->cornerAngle(f, cC);
  if (!geo_->isDegenerate(f) && theta < M_PI / 2) {
    const double u = TB - TA, c = std::cos(theta), s = std::sin(theta);
    const double qa = a * a + b * b - 2 * a * b * c, qb = 2 * b * u * (a * c - b), qc = b * b * (u * u - a * a * s * s);
    const double disc = qb * qb - 4 * qa * qc;
    if (qa > 0 && disc >= 0) {
      const double x = (-qb + std::sqrt(disc)) / (2 * qa);
      if (x > u && x > 0) {
        const double r = b * (x - u) / x;
        if (a * c < r && r < a / c) T = std::min(T, TA + x);
      }
    }
  }
  if (T < dist_[C]) {
    if (std::isinf(dist_[C])) touched_.push_back(C);
    dist_[C] = T;
    heap_.push_back({T, C});
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  }
}

const std::vector<std::pair<uint32_t, double>>& GeodesicBall::compute(uint32_t source, double radius) {
  for (uint32_t v : touched_) dist_[v] = std::numeric_limits<double>::infinity(), known_[v] = 0;
  touched_.clear();
  ball_.clear();
  heap_.clear();
  const SurfaceMesh& m = geo_->mesh();
  dist_[source] = 0;
  touched_.push_back(source);
  heap_.push_back({0.0, source});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [d, v] = heap_.back();
    heap_.pop_back();
    if (known_[v] || d > dist_[v]) continue;
    if (d > radius) break;
    known_[v] = 1;
    ball_.push_back({v, d});
    for (uint32_t f : m.vertexFaces(v)) {
      int cv = 0;
      while (m.face(f)[size_t(cv)] != v) ++cv;
      for (int k = 1; k <= 2; ++k) {
        const int cC = (cv + k) % 3, cX = (cv + 3 - k) % 3;  // C: the vertex to update, X: the third
        if (known_[m.face(f)[size_t(cC)]]) continue;
        if (known_[m.face(f)[size_t(cX)]]) {
          update(f, cv, cX, cC);
        } else {
          // Only v is known: the edge path.
          const uint32_t C = m.face(f)[size_t(cC)];
          const double T = d + geo_->length(m.faceEdge(f, cX));
          if (T < dist_[C]) {
            if (std::isinf(dist_[C])) touched_.push_back(C);
            dist_[C] = T;
            heap_.push_back({T, C});
            std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
          }
        }
      }
    }
  }
  return ball_;
}

}  // namespace mscale::mesh
