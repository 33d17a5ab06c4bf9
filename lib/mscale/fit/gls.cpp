#include "mscale/fit/gls.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mscale::fit {

GlsSample glsFromSums(const FitSums& s, const FitSums& ds, double t, uint32_t neighbours) {
  GlsSample g;
  g.neighbours = neighbours;
  if (neighbours < 3 || !(s.w > 0)) return g;
  const double W = s.w, dW = ds.w;
  const double PN = dot(s.p, s.n), PP = dot(s.p, s.p);
  const double num = s.pn - PN / W;
  const double den = s.pp - PP / W;
  const bool plane = !(std::fabs(den) > 1e-12 * std::max(s.pp, PP / W));
  AlgebraicSphere u;
  u.uq = plane ? 0.0 : 0.5 * num / den;
  for (int k = 0; k < 3; ++k) u.ul[size_t(k)] = (s.n[size_t(k)] - 2 * u.uq * s.p[size_t(k)]) / W;
  u.uc = -(dot(u.ul, s.p) + u.uq * s.pp) / W;
  // Derivatives of the raw fit (REFERENCE §b).
  const double dnum = ds.pn - (W * (dot(s.n, ds.p) + dot(s.p, ds.n)) - dW * PN) / (W * W);
  const double dden = ds.pp - (2 * W * dot(s.p, ds.p) - dW * PP) / (W * W);
  const double duq = plane ? 0.0 : 0.5 * (den * dnum - num * dden) / (den * den);
  Vec3 dul;
  for (int k = 0; k < 3; ++k)
    dul[size_t(k)] = (ds.n[size_t(k)] - u.ul[size_t(k)] * dW - 2 * (u.uq * ds.p[size_t(k)] + duq * s.p[size_t(k)])) / W;
  const double duc = -(dot(s.p, dul) + s.pp * duq + dot(u.ul, ds.p) + u.uq * ds.pp + u.uc * dW) / W;
  // Pratt normalisation of values and derivatives.
  const double rho2 = u.prattNorm2();
  const double nl = std::sqrt(dot(u.ul, u.ul));
  if (!(rho2 > 0) || !(nl > 0) || !std::isfinite(rho2)) return g;
  const double rho = std::sqrt(rho2);
  const double drho = (2 * dot(u.ul, dul) - 4 * u.uq * duc - 4 * u.uc * duq) / (2 * rho);
  g.tau = u.uc / rho;
  g.kappa = 2 * u.uq / rho;
  for (int k = 0; k < 3; ++k) g.eta[size_t(k)] = u.ul[size_t(k)] / nl;
  g.dtau = (duc * rho - u.uc * drho) / rho2;
  g.dkappa = 2 * (duq * rho - u.uq * drho) / rho2;
  const double ed = dot(g.eta, dul);
  for (int k = 0; k < 3; ++k) g.deta[size_t(k)] = (dul[size_t(k)] - g.eta[size_t(k)] * ed) / nl;
  g.nu = g.dtau * g.dtau + t * t * dot(g.deta, g.deta) + (t * t * g.dkappa) * (t * t * g.dkappa);
  g.sphere.uc = u.uc / rho;
  g.sphere.uq = u.uq / rho;
  for (int k = 0; k < 3; ++k) g.sphere.ul[size_t(k)] = u.ul[size_t(k)] / rho;
  g.status = neighbours < 6 ? FitStatus::Unstable : FitStatus::Stable;
  if (!std::isfinite(g.nu + g.tau + g.kappa)) g.status = FitStatus::Undefined;
  return g;
}

GlsSample glsFit(const double* xyz, const float* normals, const double q[3], const std::vector<spatial::Neighbor>& nb,
                 double t) {
  FitSums s, ds;
  uint32_t count = 0;
  const double t2 = t * t;
  for (const auto& n : nb) {
    const double* p = xyz + 3 * size_t(n.index);
    const float* nn = normals + 3 * size_t(n.index);
    const Vec3 d{p[0] - q[0], p[1] - q[1], p[2] - q[2]};
    const double d2 = dot(d, d);
    if (!(d2 < t2)) continue;
    const double x2 = d2 / t2;
    const double w = (x2 - 1) * (x2 - 1);
    const double dw = 4 * d2 * (t2 - d2) / (t2 * t2 * t);
    const Vec3 nv{nn[0], nn[1], nn[2]};
    for (auto [acc, f] : {std::pair<FitSums*, double>{&s, w}, {&ds, dw}}) {
      acc->w += f;
      for (int k = 0; k < 3; ++k) acc->p[size_t(k)] += f * d[size_t(k)], acc->n[size_t(k)] += f * nv[size_t(k)];
      acc->pn += f * dot(d, nv);
      acc->pp += f * d2;
    }
    ++count;
  }
  return glsFromSums(s, ds, t, count);
}

std::vector<double> logScales(double tmin, double tmax, size_t count) {
  if (!(tmin > 0) || !(tmax > tmin) || count < 2) {
    if (count == 1 && tmax > 0) return {tmax};
    throw std::invalid_argument("logScales: need 0 < tmin < tmax and at least 2 scales");
  }
  std::vector<double> t(count);
  for (size_t l = 0; l < count; ++l)
    t[l] = tmax * std::pow(tmin / tmax, double(l) / double(count - 1));
  t.back() = tmin;
  return t;
}

ScaleSweep::ScaleSweep(std::vector<double> scales) : t_(std::move(scales)) {
  for (size_t l = 0; l < t_.size(); ++l) {
    if (!(t_[l] > 0) || (l && !(t_[l] < t_[l - 1]))) throw std::invalid_argument("ScaleSweep: scales must decrease");
    t2_.push_back(t_[l] * t_[l]);
  }
}

namespace {
/// Moments per neighbour: 1, p (3), n (3), p.n, |p|^2, each times d^0, d^2, d^4 (27 values).
constexpr int kMoments = 9;
constexpr int kTerms = 27;
/// Fractional bits of the fixed-point sums: terms are at most 1 in magnitude, so with n terms
/// a sum stays below 2^62 when 2^F * n < 2^62.
int fractionalBits(size_t n) {
  int bits = 0;
  while ((size_t(1) << bits) <= n) ++bits;
  return std::min(52, 62 - bits);
}
/// Round to nearest (halves away from zero). Inline, unlike std::llrint's libm call; exact
/// for |x| < 2^52, which the fixed-point scale guarantees.
inline int64_t toFixed(double x) { return int64_t(x < 0 ? x - 0.5 : x + 0.5); }
}  // namespace

GlsSample sphereFitAt(const double* xyz, const float* normals, const double q[3],
                      const std::vector<spatial::Neighbor>& nb, double t) {
  const double fixed = std::ldexp(1.0, fractionalBits(nb.size()));
  const double inv = 1.0 / t, t2 = t * t;
  int64_t acc[kMoments] = {0};
  uint32_t count = 0;
  for (const auto& n : nb) {
    const double* p = xyz + 3 * size_t(n.index);
    const Vec3 d{p[0] - q[0], p[1] - q[1], p[2] - q[2]};
    const double d2 = dot(d, d);
    if (!(d2 < t2)) continue;
    const double x2 = d2 / t2, w = (x2 - 1) * (x2 - 1);
    const float* nn = normals + 3 * size_t(n.index);
    const Vec3 pn{d[0] * inv, d[1] * inv, d[2] * inv};
    const double m[kMoments] = {1.0,   pn[0], pn[1], pn[2], double(nn[0]), double(nn[1]),
                                double(nn[2]), pn[0] * nn[0] + pn[1] * nn[1] + pn[2] * nn[2], x2};
    for (int j = 0; j < kMoments; ++j) acc[j] += toFixed(w * m[j] * fixed);
    ++count;
  }
  FitSums s, ds;
  const double f = 1.0 / fixed;
  s.w = double(acc[0]) * f;
  for (int k = 0; k < 3; ++k) s.p[size_t(k)] = double(acc[1 + k]) * f * t, s.n[size_t(k)] = double(acc[4 + k]) * f;
  s.pn = double(acc[7]) * f * t;
  s.pp = double(acc[8]) * f * t2;
  return glsFromSums(s, ds, t, count);
}

void ScaleSweep::compute(const double* xyz, const float* normals, const double q[3],
                         const std::vector<spatial::Neighbor>& nb, std::vector<GlsSample>& out) const {
  const size_t L = t_.size();
  out.assign(L, GlsSample{});
  // bins[b]: neighbours with t_{b+1} <= d < t_b (the finest scale containing them is b),
  // accumulated in fixed point with every term scaled by powers of 1/t_b to be <= 1.
  thread_local std::vector<int64_t> bins;
  thread_local std::vector<uint32_t> counts;
  bins.assign(L * kTerms, 0);
  counts.assign(L, 0);
  const double fixed = std::ldexp(1.0, fractionalBits(nb.size()));
  for (const auto& n : nb) {
    const double* p = xyz + 3 * size_t(n.index);
    const Vec3 d{p[0] - q[0], p[1] - q[1], p[2] - q[2]};
    const double d2 = dot(d, d);
    if (!(d2 < t2_[0])) continue;
    // Finest b with d2 < t2_[b]: binary search on the decreasing squares.
    size_t lo = 0, hi = L - 1;
    while (lo < hi) {
      const size_t mid = (lo + hi + 1) / 2;
      if (d2 < t2_[mid]) lo = mid;
      else hi = mid - 1;
    }
    const size_t b = lo;
    const double inv = 1.0 / t_[b];
    const float* nn = normals + 3 * size_t(n.index);
    const Vec3 pn{d[0] * inv, d[1] * inv, d[2] * inv};
    const Vec3 nv{nn[0], nn[1], nn[2]};
    const double r2 = d2 * inv * inv;  // (d / t_b)^2 <= 1
    const double m[kMoments] = {1.0, pn[0], pn[1], pn[2], nv[0], nv[1], nv[2], dot(pn, nv), r2};
    int64_t* bin = &bins[b * kTerms];
    const double pw[3] = {1.0, r2, r2 * r2};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < kMoments; ++j) bin[k * kMoments + j] += toFixed(m[j] * pw[k] * fixed);
    ++counts[b];
  }
  // Fine to coarse: A_k(t_l) = sum over bins b >= l, each bin rescaled back by t_b^(k + deg m).
  double A[kTerms] = {0};
  uint32_t count = 0;
  for (size_t l = L; l-- > 0;) {
    const int64_t* bin = &bins[l * kTerms];
    const double tb = t_[l];
    // Degrees in length of the moments: 1 -> 0, p -> 1, n -> 0, p.n -> 1, |p|^2 -> 2.
    static const int deg[kMoments] = {0, 1, 1, 1, 0, 0, 0, 1, 2};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < kMoments; ++j)
        A[k * kMoments + j] += double(bin[k * kMoments + j]) / fixed * std::pow(tb, 2 * k + deg[j]);
    count += counts[l];
    const double t = tb, it2 = 1.0 / (t * t);
    FitSums s, ds;
    auto term = [&](int j, FitSums& sw, FitSums& sd) {
      const double a0 = A[j], a2 = A[kMoments + j], a4 = A[2 * kMoments + j];
      const double v = a0 - 2 * a2 * it2 + a4 * it2 * it2;
      const double dv = 4 * a2 * it2 / t - 4 * a4 * it2 * it2 / t;
      switch (j) {
        case 0: sw.w = v, sd.w = dv; break;
        case 1: case 2: case 3: sw.p[size_t(j - 1)] = v, sd.p[size_t(j - 1)] = dv; break;
        case 4: case 5: case 6: sw.n[size_t(j - 4)] = v, sd.n[size_t(j - 4)] = dv; break;
        case 7: sw.pn = v, sd.pn = dv; break;
        case 8: sw.pp = v, sd.pp = dv; break;
      }
    };
    for (int j = 0; j < kMoments; ++j) term(j, s, ds);
    out[l] = glsFromSums(s, ds, t, count);
  }
}

}  // namespace mscale::fit
