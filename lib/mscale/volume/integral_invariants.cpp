#include "mscale/volume/integral_invariants.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace mscale::volume {

namespace {
/// Integrals of 1, x, x^2 over the inside part of the chord [-w, w] of one row (x relative to p).
struct Chord {
  double L = 0, S1 = 0, S2 = 0;
};
inline Chord clipChord(const double* begin, const double* end, double px, double w) {
  Chord c;
  for (const double* x = begin; x != end; x += 2) {
    const double a = std::max(x[0] - px, -w), b = std::min(x[1] - px, w);
    if (b <= a) continue;
    c.L += b - a, c.S1 += (b * b - a * a) / 2, c.S2 += (b * b * b - a * a * a) / 3;
  }
  return c;
}
}  // namespace

BallMoments ballMoments(const SolidColumns& s, const std::array<double, 3>& p, double r) {
  BallMoments m;
  const double h = s.spacing();
  const double reach = r;  // rows with |y_j - p_y| < r
  const long jlo = std::max(0L, long(std::ceil((p[1] - reach - s.y0()) / h - 0.5)));
  const long jhi = std::min(long(s.ny()) - 1, long(std::floor((p[1] + reach - s.y0()) / h - 0.5)));
  const long klo = std::max(0L, long(std::ceil((p[2] - reach - s.z0()) / h - 0.5)));
  const long khi = std::min(long(s.nz()) - 1, long(std::floor((p[2] + reach - s.z0()) / h - 0.5)));
  double V = 0, X = 0, Y = 0, Z = 0, XX = 0, YY = 0, ZZ = 0, XY = 0, XZ = 0, YZ = 0;
  auto add = [&](const Chord& c, double dy, double dz, double weight, double cellVariance) {
    V += weight * c.L, X += weight * c.S1, Y += weight * dy * c.L, Z += weight * dz * c.L;
    XX += weight * c.S2, YY += weight * (dy * dy + cellVariance) * c.L, ZZ += weight * (dz * dz + cellVariance) * c.L;
    XY += weight * dy * c.S1, XZ += weight * dz * c.S1, YZ += weight * dy * dz * c.L;
  };
  for (long j = jlo; j <= jhi; ++j) {
    const double dy = s.y0() + (double(j) + 0.5) * h - p[1];
    // The rows of this j inside the disk: |dz| < sqrt(r^2 - dy^2).
    const double zr = std::sqrt(std::max(0.0, r * r - dy * dy));
    const long k0 = std::max(klo, long(std::ceil((p[2] - zr - s.z0()) / h - 0.5)));
    const long k1 = std::min(khi, long(std::floor((p[2] + zr - s.z0()) / h - 0.5)));
    for (long k = k0; k <= k1; ++k) {
      const double* begin = s.rowBegin(size_t(j), size_t(k));
      const double* end = s.rowEnd(size_t(j), size_t(k));
      const double dz = s.z0() + (double(k) + 0.5) * h - p[2];
      const double w2 = r * r - dy * dy - dz * dz;
      if (w2 > 0 && !s.rowDefined(size_t(j), size_t(k))) ++m.undefinedRows;
      if (begin == end) continue;
      if (w2 > 0) add(clipChord(begin, end, p[0], std::sqrt(w2)), dy, dz, 1.0, h * h / 12);
    }
  }
  const double a = h * h;
  m.volume = a * V;
  m.first = {a * X, a * Y, a * Z};
  m.second = {a * XX, a * YY, a * ZZ, a * XY, a * XZ, a * YZ};
  return m;
}

CurvatureEstimate curvatureFromMoments(const BallMoments& m, double r) {
  CurvatureEstimate c;
  const double ball = 4 * M_PI * r * r * r / 3;
  if (!(m.volume > 1e-9 * ball)) {
    c.status = CurvatureStatus::EmptyBall;
    return c;
  }
  if (m.volume > (1 - 1e-9) * ball) {
    c.status = CurvatureStatus::FullBall;
    return c;
  }
  const double V = m.volume;
  const Eigen::Vector3d s(m.first[0] / V, m.first[1] / V, m.first[2] / V);  // barycentre - p
  Eigen::Matrix3d J;
  J << m.second[0], m.second[3], m.second[4], m.second[3], m.second[1], m.second[5], m.second[4], m.second[5],
      m.second[2];
  J -= V * s * s.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(J);  // ascending eigenvalues
  const Eigen::Vector3d e = eig.eigenvalues();
  const double f = 6 / (M_PI * std::pow(r, 6));
  c.k1 = f * (e[2] - 3 * e[1]) + 8 / (5 * r);
  c.k2 = f * (e[1] - 3 * e[2]) + 8 / (5 * r);
  c.mean = 8 / (3 * r) - 4 * V / (M_PI * std::pow(r, 4));
  c.gaussian = c.k1 * c.k2;
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(-s) < 0) n = -n;  // the barycentre lies inside: p - s points out
  Eigen::Vector3d d1 = eig.eigenvectors().col(1);
  Eigen::Vector3d d2 = n.cross(d1);  // a right-handed frame (d1, d2, n)
  for (int i = 0; i < 3; ++i) c.normal[size_t(i)] = n[i], c.dir1[size_t(i)] = d1[i], c.dir2[size_t(i)] = d2[i];
  return c;
}

}  // namespace mscale::volume
