#include "mscale/volume/integral_invariants.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace mscale::volume {

namespace {
/// Over the inside part of the chord [-w, w] of one row (x relative to p): L = sum (b - a),
/// D2 = sum (b^2 - a^2), D3 = sum (b^3 - a^3); the integrals of 1, x, x^2 are L, D2/2, D3/3,
/// divided once per ball (a division per interval was a fifth of the time).
struct Chord {
  double L = 0, D2 = 0, D3 = 0;
};
inline Chord clipChord(const double* begin, const double* end, double px, double w) {
  Chord c;
  for (const double* x = begin; x != end; x += 2) {
    const double a = std::max(x[0] - px, -w), b = std::min(x[1] - px, w);
    if (b <= a) continue;
    c.L += b - a, c.D2 += b * b - a * a, c.D3 += b * b * b - a * a * a;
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
  const double cell = h * h / 12;  // a row stands for an h x h cell: its own spread in y and z
  for (long j = jlo; j <= jhi; ++j) {
    const double dy = s.y0() + (double(j) + 0.5) * h - p[1];
    // The rows of this j inside the disk: |dz| < sqrt(r^2 - dy^2).
    const double zr = std::sqrt(std::max(0.0, r * r - dy * dy));
    const long k0 = std::max(klo, long(std::ceil((p[2] - zr - s.z0()) / h - 0.5)));
    const long k1 = std::min(khi, long(std::floor((p[2] + zr - s.z0()) / h - 0.5)));
    // Sums over this j's rows of L, D2, D3, dz L, dz^2 L, dz D2 (dy is the same for all).
    double L = 0, D2 = 0, D3 = 0, zL = 0, zzL = 0, zD2 = 0;
    for (long k = k0; k <= k1; ++k) {
      const double dz = s.z0() + (double(k) + 0.5) * h - p[2];
      const double w2 = r * r - dy * dy - dz * dz;
      if (!(w2 > 0)) continue;
      const SolidColumns::Row row = s.row(size_t(j), size_t(k));
      if (!row.defined) ++m.undefinedRows;
      if (row.begin == row.end) continue;
      const Chord c = clipChord(row.begin, row.end, p[0], std::sqrt(w2));
      L += c.L, D2 += c.D2, D3 += c.D3, zL += dz * c.L, zzL += dz * dz * c.L, zD2 += dz * c.D2;
    }
    V += L, X += D2, Y += dy * L, Z += zL;
    XX += D3, YY += (dy * dy + cell) * L, ZZ += zzL + cell * L;
    XY += dy * D2, XZ += zD2, YZ += dy * zL;
  }
  const double a = h * h;
  m.volume = a * V;
  m.first = {a * X / 2, a * Y, a * Z};
  m.second = {a * XX / 3, a * YY, a * ZZ, a * XY / 2, a * XZ / 2, a * YZ};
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
