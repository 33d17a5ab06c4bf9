#include "mscale/volume/integral_invariants.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Eigenvalues>

namespace mscale::volume {

namespace {
/// The eight rows of a tile as one value (GCC's vector extension), so that a row's per-lane
/// sums stay in registers across its tiles; arrays indexed by lane lived on the stack, a load
/// and a store per sum and tile. The operations are IEEE element-wise ones, each lane rounding
/// as the scalar loop did, and the comparisons are std::max's and std::min's.
typedef double Lanes __attribute__((vector_size(SolidColumns::kTile * sizeof(double))));
}  // namespace

// Built three times, for AVX-512, AVX2 and the x86-64 baseline, the loader picking one (GCC
// ifunc). All give the same bits: each lane's sums run in the same order, the lanes are added in
// a fixed order, and nothing is contracted to FMA (-ffp-contract=off); sqrt, min and max are
// exact. (igea at r = 0.03 and 0.1: every dataset bitwise equal between the AVX2 and AVX-512
// builds; AVX-512 is 14% faster.)
__attribute__((target_clones("avx512f", "avx2", "default")))
BallMoments ballMoments(const SolidColumns& s, const std::array<double, 3>& p, double r) {
  constexpr size_t W = SolidColumns::kTile;
  BallMoments m;
  const double h = s.spacing();
  const long jlo = std::max(0L, long(std::ceil((p[1] - r - s.y0()) / h - 0.5)));
  const long jhi = std::min(long(s.ny()) - 1, long(std::floor((p[1] + r - s.y0()) / h - 0.5)));
  double V = 0, X = 0, Y = 0, Z = 0, XX = 0, YY = 0, ZZ = 0, XY = 0, XZ = 0, YZ = 0;
  const double cell = h * h / 12;  // a row stands for an h x h cell: its own spread in y and z
  // k = 8 kt + i, as a double in a form that vectorises (sums of small integers are exact).
  const Lanes lane = {0, 1, 2, 3, 4, 5, 6, 7};
  const Lanes zero = {};
  for (long j = jlo; j <= jhi; ++j) {
    const double dy = s.y0() + (double(j) + 0.5) * h - p[1];
    const double rr = r * r - dy * dy;
    // The rows of this j inside the disk: |dz| < sqrt(r^2 - dy^2), read by whole tiles: a row
    // outside the disk gets w = 0, whose clipped chord is empty (adds exact zeros).
    const double zr = std::sqrt(std::max(0.0, rr));
    const long k0 = std::max(0L, long(std::ceil((p[2] - zr - s.z0()) / h - 0.5)));
    const long k1 = std::min(long(s.nz()) - 1, long(std::floor((p[2] + zr - s.z0()) / h - 0.5)));
    // Per lane (k % W), over this j's rows: L, D2, D3, dz L, dz^2 L, dz D2 (dy is common).
    Lanes L = zero, D2 = zero, D3 = zero, zL = zero, zzL = zero, zD2 = zero;
    for (long kt = k0 / long(W); k0 <= k1 && kt <= k1 / long(W); ++kt) {
      SolidColumns::TileRow t;
      if (!s.tileRow(size_t(j), size_t(kt), t)) continue;
      const double k8 = double(kt) * double(W);
      const Lanes dz = s.z0() + (k8 + lane + 0.5) * h - p[2];
      // std::max(x, y) per lane is x < y ? y : x, std::min(x, y) is y < x ? y : x.
      Lanes under = rr - dz * dz;
      under = under < zero ? zero : under;
      double u[W], wl[W];
      std::memcpy(u, &under, sizeof u);
      for (size_t i = 0; i < W; ++i) wl[i] = std::sqrt(u[i]);
      Lanes w, lo, hi;
      std::memcpy(&w, wl, sizeof w), std::memcpy(&lo, t.lo, sizeof lo), std::memcpy(&hi, t.hi, sizeof hi);
      // The chord [-w, w] (x relative to p) clipped to [lo, hi]: an empty clip gives b = a.
      lo -= p[0], hi -= p[0];
      const Lanes a = lo < -w ? -w : lo;
      const Lanes clipped = w < hi ? w : hi;
      const Lanes b = clipped < a ? a : clipped;
      const Lanes l = b - a, d2 = b * b - a * a, d3 = b * b * b - a * a * a;
      L += l, D2 += d2, D3 += d3, zL += dz * l, zzL += dz * dz * l, zD2 += dz * d2;
      if (!(t.more | t.undefined)) continue;
      // The rare rows with further intervals: their lanes' sums go on in order, one by one.
      double Ls[W], D2s[W], D3s[W], zLs[W], zzLs[W], zD2s[W], dzs[W];
      std::memcpy(Ls, &L, sizeof Ls), std::memcpy(D2s, &D2, sizeof D2s), std::memcpy(D3s, &D3, sizeof D3s);
      std::memcpy(zLs, &zL, sizeof zLs), std::memcpy(zzLs, &zzL, sizeof zzLs), std::memcpy(zD2s, &zD2, sizeof zD2s);
      std::memcpy(dzs, &dz, sizeof dzs);
      for (size_t i = 0; i < W; ++i) {
        if (!(wl[i] > 0)) continue;
        if ((t.undefined >> i) & 1) ++m.undefinedRows;
        if (!((t.more >> i) & 1)) continue;
        const auto [begin, end] = s.moreIntervals(size_t(j), size_t(kt) * W + i);
        for (const double* x = begin; x != end; x += 2) {
          const double ai = std::max(x[0] - p[0], -wl[i]), bi = std::max(std::min(x[1] - p[0], wl[i]), ai);
          const double li = bi - ai, d2i = bi * bi - ai * ai, d3i = bi * bi * bi - ai * ai * ai;
          Ls[i] += li, D2s[i] += d2i, D3s[i] += d3i, zLs[i] += dzs[i] * li, zzLs[i] += dzs[i] * dzs[i] * li,
              zD2s[i] += dzs[i] * d2i;
        }
      }
      std::memcpy(&L, Ls, sizeof L), std::memcpy(&D2, D2s, sizeof D2), std::memcpy(&D3, D3s, sizeof D3);
      std::memcpy(&zL, zLs, sizeof zL), std::memcpy(&zzL, zzLs, sizeof zzL), std::memcpy(&zD2, zD2s, sizeof zD2);
    }
    double Ls[W], D2s[W], D3s[W], zLs[W], zzLs[W], zD2s[W];
    std::memcpy(Ls, &L, sizeof Ls), std::memcpy(D2s, &D2, sizeof D2s), std::memcpy(D3s, &D3, sizeof D3s);
    std::memcpy(zLs, &zL, sizeof zLs), std::memcpy(zzLs, &zzL, sizeof zzLs), std::memcpy(zD2s, &zD2, sizeof zD2s);
    double l = 0, d2 = 0, d3 = 0, zl = 0, zzl = 0, zd2 = 0;
    for (size_t i = 0; i < W; ++i) l += Ls[i], d2 += D2s[i], d3 += D3s[i], zl += zLs[i], zzl += zzLs[i], zd2 += zD2s[i];
    V += l, X += d2, Y += dy * l, Z += zl;
    XX += d3, YY += (dy * dy + cell) * l, ZZ += zzl + cell * l;
    XY += dy * d2, XZ += zd2, YZ += dy * zl;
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
