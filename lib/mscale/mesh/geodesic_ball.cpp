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

namespace {
/// Arrival time at C of a planar wave through a triangle ABC with known T_A, T_B, a = |BC|,
/// b = |AC| and the angle theta <= pi/2 at C (REFERENCE.md §j); infinity when the wave's
/// characteristic does not cross AB.
double planarWave(double TA, double TB, double a, double b, double theta) {
  if (TA > TB) std::swap(TA, TB), std::swap(a, b);
  const double u = TB - TA, c = std::cos(theta), s = std::sin(theta);
  const double qa = a * a + b * b - 2 * a * b * c, qb = 2 * b * u * (a * c - b), qc = b * b * (u * u - a * a * s * s);
  const double disc = qb * qb - 4 * qa * qc;
  if (!(qa > 0) || disc < 0) return std::numeric_limits<double>::infinity();
  const double x = (-qb + std::sqrt(disc)) / (2 * qa);
  if (!(x > u && x > 0)) return std::numeric_limits<double>::infinity();
  const double r = b * (x - u) / x;
  return a * c < r && r < a / c ? TA + x : std::numeric_limits<double>::infinity();
}
}  // namespace

void GeodesicBall::update(uint32_t f, int cA, int cB, int cC) {
  const SurfaceMesh& m = geo_->mesh();
  const auto& t = m.face(f);
  const uint32_t A = t[size_t(cA)], B = t[size_t(cB)], C = t[size_t(cC)];
  const double a = geo_->length(m.faceEdge(f, cA)), b = geo_->length(m.faceEdge(f, cB));  // |BC|, |AC|
  double T = std::min(dist_[A] + b, dist_[B] + a);
  const double theta = geo_->cornerAngle(f, cC);
  if (!geo_->isDegenerate(f) && theta <= M_PI / 2 + 1e-12) {
    T = std::min(T, planarWave(dist_[A], dist_[B], a, b, theta));
  } else if (!geo_->isDegenerate(f)) {
    // Obtuse at C: unfold the face across AB into the plane of ABC (Kimmel and Sethian §4); if
    // its third vertex D lies inside the angle at C, update through the two acute virtual
    // faces ADC and DBC.
    const uint32_t eAB = m.faceEdge(f, cC);
    const auto& g2 = m.edgeFaces(eAB);
    const uint32_t g = g2[0] == f ? g2[1] : g2[0];
    if (g != SurfaceMesh::kNone && !geo_->isDegenerate(g)) {
      int cD = 0;
      while (m.face(g)[size_t(cD)] == A || m.face(g)[size_t(cD)] == B) ++cD;
      const uint32_t D = m.face(g)[size_t(cD)];
      if (known_[D]) {
        // Layout: C at the origin, A on the x axis, B at angle theta. D from |AD|, |BD|, on the
        // far side of AB from C.
        double lAD = 0, lBD = 0;
        for (int k = 0; k < 3; ++k) {
          const uint32_t e = m.faceEdge(g, k), opp = m.face(g)[size_t(k)];
          if (opp == B) lAD = geo_->length(e);
          if (opp == A) lBD = geo_->length(e);
        }
        const double Ax = b, Ay = 0, Bx = a * std::cos(theta), By = a * std::sin(theta);
        const double ex = Bx - Ax, ey = By - Ay, c = std::hypot(ex, ey);
        const double along = (lAD * lAD - lBD * lBD + c * c) / (2 * c);
        const double h = std::sqrt(std::max(0.0, lAD * lAD - along * along));
        // The normal of AB pointing away from C (C is the origin).
        double nx = -ey / c, ny = ex / c;
        if (nx * (-Ax) + ny * (-Ay) > 0) nx = -nx, ny = -ny;
        const double Dx = Ax + along * ex / c + h * nx, Dy = Ay + along * ey / c + h * ny;
        const double phi = std::atan2(Dy, Dx), dC = std::hypot(Dx, Dy);
        if (phi > 0 && phi < theta && theta - phi <= M_PI / 2 && phi <= M_PI / 2) {
          T = std::min(T, planarWave(dist_[A], dist_[D], dC, b, phi));
          T = std::min(T, planarWave(dist_[D], dist_[B], a, dC, theta - phi));
          T = std::min(T, dist_[D] + dC);
        }
      }
    }
  }
  // Causality: C is reached after the known vertices it is updated from (the virtual faces
  // of an unfolding can otherwise give a smaller time).
  T = std::max({T, dist_[A], dist_[B]});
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
