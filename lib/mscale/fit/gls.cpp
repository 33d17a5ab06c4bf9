#include "mscale/fit/gls.h"
#include "mscale/core/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

// The fixed-point kernels are built for AVX-512, AVX2 and baseline x86-64 and picked at load
// time. All round every term identically (-ffp-contract=off: no FMA contraction), so results do
// not depend on the machine (a 1M analyze is bitwise the same with the AVX2 and AVX-512 builds).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define MSCALE_TARGET_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define MSCALE_TARGET_CLONES
#endif

namespace mscale::fit {

GlsSample glsFromSums(const FitSums& s, const FitSums& ds, double t, uint32_t neighbours) {
  return glsFromSums(s, &ds, t, neighbours);
}

GlsSample glsFromSums(const FitSums& s, const FitSums* derivatives, double t, uint32_t neighbours) {
  GlsSample g;
  g.neighbours = neighbours;
  if (neighbours < 3 || !(s.w > 0)) return g;
  const double W = s.w;
  const double PN = dot(s.p, s.n), PP = dot(s.p, s.p);
  const double num = s.pn - PN / W;
  const double den = s.pp - PP / W;
  // den = sum w |p - P/W|^2 is the weighted spread of the neighbourhood: zero only when every
  // neighbour sits at one position (duplicated points), where no sphere, plane or normal
  // variation is measured. Ponca reports such a fit undefined; so do we, rather than a
  // "stable" fit with tau = kappa = nu = 0.
  if (!(std::fabs(den) > 1e-12 * std::max(s.pp, PP / W))) return g;
  AlgebraicSphere u;
  u.uq = 0.5 * num / den;
  for (int k = 0; k < 3; ++k) u.ul[size_t(k)] = (s.n[size_t(k)] - 2 * u.uq * s.p[size_t(k)]) / W;
  u.uc = -(dot(u.ul, s.p) + u.uq * s.pp) / W;
  const double rho2 = u.prattNorm2();
  const double nl = std::sqrt(dot(u.ul, u.ul));
  if (!(rho2 > 0) || !(nl > 0) || !std::isfinite(rho2)) return g;
  const double rho = std::sqrt(rho2);
  g.tau = u.uc / rho;
  g.kappa = 2 * u.uq / rho;
  for (int k = 0; k < 3; ++k) g.eta[size_t(k)] = u.ul[size_t(k)] / nl;
  g.sphere.uc = u.uc / rho;
  g.sphere.uq = u.uq / rho;
  for (int k = 0; k < 3; ++k) g.sphere.ul[size_t(k)] = u.ul[size_t(k)] / rho;
  g.status = neighbours < 6 ? FitStatus::Unstable : FitStatus::Stable;
  if (!derivatives) {
    if (!std::isfinite(g.tau + g.kappa)) g.status = FitStatus::Undefined;
    return g;
  }
  // Derivatives of the raw fit (REFERENCE §b), then of its Pratt normalisation.
  const FitSums& ds = *derivatives;
  const double dW = ds.w;
  const double dnum = ds.pn - (W * (dot(s.n, ds.p) + dot(s.p, ds.n)) - dW * PN) / (W * W);
  const double dden = ds.pp - (2 * W * dot(s.p, ds.p) - dW * PP) / (W * W);
  const double duq = 0.5 * (den * dnum - num * dden) / (den * den);
  Vec3 dul;
  for (int k = 0; k < 3; ++k)
    dul[size_t(k)] = (ds.n[size_t(k)] - u.ul[size_t(k)] * dW - 2 * (u.uq * ds.p[size_t(k)] + duq * s.p[size_t(k)])) / W;
  const double duc = -(dot(s.p, dul) + s.pp * duq + dot(u.ul, ds.p) + u.uq * ds.pp + u.uc * dW) / W;
  const double drho = (2 * dot(u.ul, dul) - 4 * u.uq * duc - 4 * u.uc * duq) / (2 * rho);
  g.dtau = (duc * rho - u.uc * drho) / rho2;
  g.dkappa = 2 * (duq * rho - u.uq * drho) / rho2;
  const double ed = dot(g.eta, dul);
  for (int k = 0; k < 3; ++k) g.deta[size_t(k)] = (dul[size_t(k)] - g.eta[size_t(k)] * ed) / nl;
  g.nu = g.dtau * g.dtau + t * t * dot(g.deta, g.deta) + (t * t * g.dkappa) * (t * t * g.dkappa);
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
    const Vec3 d{p[0] - q[0], p[1] - q[1], p[2] - q[2]};
    const double d2 = dot(d, d);
    if (!(d2 < t2)) continue;
    const double x2 = d2 / t2;
    const double w = (x2 - 1) * (x2 - 1);
    const double dw = 4 * d2 * (t2 - d2) / (t2 * t2 * t);
    Vec3 nv;
    unitNormal(normals + 3 * size_t(n.index), nv.data());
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
    throw UsageError("logScales: need 0 < tmin < tmax and at least 2 scales");
  }
  std::vector<double> t(count);
  for (size_t l = 0; l < count; ++l)
    t[l] = tmax * std::pow(tmin / tmax, double(l) / double(count - 1));
  t.back() = tmin;
  return t;
}

namespace {
/// Moments per point: 1, p (3), n (3), p.n, |p|^2; the sweep also takes each times d^2, d^4.
constexpr int kMoments = 9;
constexpr int kTerms = 27;
/// Fractional bits of the fixed-point sums: terms are at most 1 in magnitude, so with n terms
/// a sum stays below 2^62 when 2^F * n < 2^62; F <= 50 keeps every scaled term below 2^51,
/// where fixedBits is exact.
int fractionalBits(size_t n) {
  int bits = 0;
  while ((size_t(1) << bits) <= n) ++bits;
  return std::min(50, 62 - bits);
}
constexpr uint32_t kMaxCountAtFullPrecision = 4095;  // fractionalBits(n) = 50 up to here

/// Round to nearest even for |v| < 2^51 by the 1.5 * 2^52 trick: adding it leaves round(v)
/// in the low mantissa bits. Branch-free and vectorisable, unlike llrint. The kernels sum the
/// raw bits (unsigned, wrapping, never undefined) and take kMagicBits off once per term count
/// at the end (unbias): the same two's complement sum of round(v).
constexpr double kMagic = 6755399441055744.0;
constexpr uint64_t kMagicBits = 0x4338000000000000;
inline uint64_t fixedBits(double v) {
  const double s = v + kMagic;
  uint64_t b;
  std::memcpy(&b, &s, sizeof b);
  return b;
}
inline int64_t unbias(uint64_t sum, size_t terms) { return int64_t(sum - uint64_t(terms) * kMagicBits); }

uint64_t bitsOf(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// Fixed-point sums of the 9 moments of the oriented sphere fit at c, scale t, over the
/// entries [0, end) strictly within t (weights phi(d/t), positions scaled by 1/t), with F
/// fractional bits; returns the number of entries within t.
MSCALE_TARGET_CLONES
uint32_t sphereSums(const LocalPoints& pts, size_t end, const double c[3], double t, double fixed,
                    uint64_t acc[kMoments]) {
  const double* __restrict X = pts.x.data();
  const double* __restrict Y = pts.y.data();
  const double* __restrict Z = pts.z.data();
  const double* __restrict NX = pts.nx.data();
  const double* __restrict NY = pts.ny.data();
  const double* __restrict NZ = pts.nz.data();
  const double cx = c[0], cy = c[1], cz = c[2], t2 = t * t, inv = 1.0 / t, it2 = inv * inv;
  uint32_t count = 0;
  uint64_t a0 = 0, a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0, a6 = 0, a7 = 0, a8 = 0;
  for (size_t i = 0; i < end; ++i) {
    const double dx = X[i] - cx, dy = Y[i] - cy, dz = Z[i] - cz;
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double x2 = d2 * it2;
    // w = phi(d/t) = (x2 - 1)^2 inside, 0 outside (a multiplied mask, not a branch, so the
    // loop vectorises): outside terms round to exactly 0.
    const double inside = double(d2 < t2);
    const double w = (x2 - 1) * (x2 - 1) * fixed * inside;
    const double px = dx * inv, py = dy * inv, pz = dz * inv;
    count += uint32_t(inside);
    a0 += fixedBits(w);
    a1 += fixedBits(w * px);
    a2 += fixedBits(w * py);
    a3 += fixedBits(w * pz);
    a4 += fixedBits(w * NX[i]);
    a5 += fixedBits(w * NY[i]);
    a6 += fixedBits(w * NZ[i]);
    a7 += fixedBits(w * (px * NX[i] + py * NY[i] + pz * NZ[i]));
    a8 += fixedBits(w * x2);
  }
  const uint64_t a[kMoments] = {a0, a1, a2, a3, a4, a5, a6, a7, a8};
  for (int j = 0; j < kMoments; ++j) acc[j] = uint64_t(unbias(a[j], end));
  return count;
}

/// The 27 fixed-point ring sums of entries [begin, end), all in ring b (t_{b+1} <= d < t_b):
/// moments scaled by 1/t_b, times 1, r^2, r^4 with r = d / t_b < 1.
MSCALE_TARGET_CLONES
void ringSums(const LocalPoints& pts, size_t begin, size_t end, double tb, double fixed, uint64_t out[kTerms]) {
  const double inv = 1.0 / tb, it2 = inv * inv;
  uint64_t acc[kTerms] = {0};
  for (size_t i = begin; i < end; ++i) {
    const double px = pts.x[i] * inv, py = pts.y[i] * inv, pz = pts.z[i] * inv;
    const double nx = pts.nx[i], ny = pts.ny[i], nz = pts.nz[i];
    const double r2 = (pts.x[i] * pts.x[i] + pts.y[i] * pts.y[i] + pts.z[i] * pts.z[i]) * it2;
    const double m[kMoments] = {fixed,      px * fixed, py * fixed, pz * fixed, nx * fixed, ny * fixed,
                                nz * fixed, (px * nx + py * ny + pz * nz) * fixed, r2 * fixed};
    const double r4 = r2 * r2;
    for (int j = 0; j < kMoments; ++j) {
      acc[j] += fixedBits(m[j]);
      acc[kMoments + j] += fixedBits(m[j] * r2);
      acc[2 * kMoments + j] += fixedBits(m[j] * r4);
    }
  }
  for (int j = 0; j < kTerms; ++j) out[j] = uint64_t(unbias(acc[j], end - begin));
}
}  // namespace

GlsSample sphereFitLocal(const LocalPoints& pts, size_t end, const double c[3], double t) {
  uint64_t acc[kMoments];
  // One pass at F = 50, exact while at most 4095 points are within t; a second at the F of
  // the count otherwise. Either way F depends on the count only, not on `end`.
  double fixed = std::ldexp(1.0, fractionalBits(0));
  const uint32_t count = sphereSums(pts, end, c, t, fixed, acc);
  if (count > kMaxCountAtFullPrecision) {
    fixed = std::ldexp(1.0, fractionalBits(count));
    sphereSums(pts, end, c, t, fixed, acc);
  }
  FitSums s;
  const double f = 1.0 / fixed;
  auto value = [&](int j) { return double(int64_t(acc[j])) * f; };
  s.w = value(0);
  for (int k = 0; k < 3; ++k) s.p[size_t(k)] = value(1 + k) * t, s.n[size_t(k)] = value(4 + k);
  s.pn = value(7) * t;
  s.pp = value(8) * t * t;
  return glsFromSums(s, nullptr, t, count);
}

ScaleSweep::ScaleSweep(std::vector<double> scales, double outer, int subdivisions) : t_(std::move(scales)) {
  if (t_.empty() || subdivisions < 1) throw UsageError("ScaleSweep: need a scale and at least one subdivision");
  for (size_t l = 0; l < t_.size(); ++l) {
    if (!(t_[l] > 0) || (l && !(t_[l] < t_[l - 1]))) throw UsageError("ScaleSweep: scales must decrease");
    t2_.push_back(t_[l] * t_[l]);
    std::vector<double> pw(7, 1.0);
    for (int e = 1; e < 7; ++e) pw[size_t(e)] = pw[size_t(e - 1)] * t_[l];
    tpow_.push_back(pw);
  }
  // The sort's radii, finest first, then reversed: each scale, and between it and the next
  // coarser one S - 1 radii at the ratio's S-th roots; beyond the coarsest, radii at the
  // coarsest ratio's S-th root up to the first at or past `outer`.
  const size_t L = t_.size(), S = size_t(subdivisions);
  const double step = L > 1 ? std::pow(t_[0] / t_[1], 1.0 / double(S)) : 1.0;
  std::vector<double> up;
  for (size_t l = L; l-- > 0;) {
    up.push_back(t_[l]);
    atScale_.push_back(0);
    if (l > 0)
      for (size_t j = 1; j < S; ++j) up.push_back(t_[l] * std::pow(t_[l - 1] / t_[l], double(j) / double(S)));
  }
  for (double r = t_[0] * step; step > 1 && up.back() < outer; r *= step) up.push_back(r);
  radii_.assign(up.rbegin(), up.rend());
  for (size_t l = 0, m = 0; l < L; ++l) {
    while (radii_[m] != t_[l]) ++m;
    atScale_[l] = m;
  }
  // Ring keys: key k in [0, M] (M radii) is the smallest k with d^2 < keyBound_[k], where
  // keyBound_[k] = radii_[M-1-k]^2 (key 0 the finest ring) and keyBound_[M] = infinity (beyond
  // the outermost radius). The bits of a positive double grow with its value, so a shift of
  // bits(d^2) - bits(finest^2) indexes cells of nearly equal relative width between the finest
  // and the outermost squared radius; each cell stores the key of its lower edge.
  const size_t M = radii_.size();
  keyBound_.resize(M + 1);
  for (size_t k = 0; k < M; ++k) keyBound_[k] = radii_[M - 1 - k] * radii_[M - 1 - k];
  keyBound_[M] = INFINITY;
  lowBits_ = bitsOf(keyBound_[0]);
  const uint64_t range = bitsOf(keyBound_[M - 1]) - lowBits_;
  shift_ = 0;
  while ((range >> shift_) >= 4096) ++shift_;
  keyOfCell_.resize(size_t(range >> shift_) + 1);
  for (size_t c = 0; c < keyOfCell_.size(); ++c) {
    const uint64_t edgeBits = lowBits_ + (uint64_t(c) << shift_);
    double edge;
    std::memcpy(&edge, &edgeBits, sizeof edge);
    uint32_t k = 0;
    while (!(edge < keyBound_[k])) ++k;
    keyOfCell_[c] = k;
  }
  keyOfCell_[0] = 0;  // cell 0 also holds every d^2 below the table (clamped): key 0
  // One step past a cell's key suffices when consecutive cells differ by at most one key and
  // the last (which also holds every d^2 beyond the outermost radius) is within one of key M.
  oneStep_ = keyOfCell_.back() + 1 >= M;
  for (size_t c = 0; c + 1 < keyOfCell_.size(); ++c) oneStep_ = oneStep_ && keyOfCell_[c + 1] <= keyOfCell_[c] + 1;
}

inline uint32_t ScaleSweep::ringKey(double d2) const {
  // The cell of d2, clamped into the table (below the finest scale: cell 0; beyond the
  // coarsest: the last cell), then up to the first key whose bound exceeds d2. Branch-free
  // but for the rare step over a boundary inside a cell.
  const int64_t diff = int64_t(bitsOf(d2) - lowBits_);
  const size_t cell = size_t(std::min<int64_t>(std::max<int64_t>(diff, 0) >> shift_, int64_t(keyOfCell_.size() - 1)));
  uint32_t k = keyOfCell_[cell];
  while (!(d2 < keyBound_[k])) ++k;
  return k;
}

namespace {
/// Ring keys of n squared distances when no cell of the table holds more than one ring
/// boundary (ScaleSweep's constructor checks): one lookup and at most one step, without a
/// branch or a loop.
MSCALE_TARGET_CLONES
void ringKeysOneStep(const spatial::Neighbor* nb, size_t n, uint64_t lowBits, int shift, const uint32_t* keyOfCell,
                     int64_t lastCell, const double* keyBound, uint32_t* key) {
  for (size_t i = 0; i < n; ++i) {
    const double d2 = nb[i].d2;
    const int64_t diff = int64_t(bitsOf(d2) - lowBits);
    const int64_t cell = std::min<int64_t>(std::max<int64_t>(diff, 0) >> shift, lastCell);
    const uint32_t k = keyOfCell[cell];
    key[i] = k + uint32_t(!(d2 < keyBound[k]));
  }
}

/// The points move straight to their places: reads in the neighbours' order (the candidates'
/// order, close in memory), writes into one stream per ring; entry i's write position is in
/// the counts of part i % 4 (ringSortImpl). Float normals are stored raw, for
/// LocalPoints::unitNormals. Every array is a restrict parameter: as members of LocalPoints,
/// their pointers were reloaded after each store, which might have hit the counters.
constexpr size_t kParts = 4;
template <class Normal>
void placeInRings(const double* __restrict xyz, const Normal* __restrict normals, const double* __restrict q,
                  const spatial::Neighbor* __restrict nb, const uint32_t* __restrict key, size_t n,
                  uint32_t* __restrict part0, uint32_t* __restrict part1, uint32_t* __restrict part2,
                  uint32_t* __restrict part3, double* __restrict x, double* __restrict y, double* __restrict z,
                  double* __restrict nx, double* __restrict ny, double* __restrict nz, uint32_t* __restrict index) {
  const double qx = q[0], qy = q[1], qz = q[2];
  auto place = [&](uint32_t at, size_t i) {
    const uint32_t p = nb[i].index;
    const double* a = xyz + 3 * size_t(p);
    const Normal* m = normals + 3 * size_t(p);
    x[at] = a[0] - qx, y[at] = a[1] - qy, z[at] = a[2] - qz;  // LocalPoints::set's expressions
    nx[at] = double(m[0]), ny[at] = double(m[1]), nz[at] = double(m[2]);
    index[at] = p;
  };
  size_t i = 0;
  for (; i + kParts <= n; i += kParts) {
    place(part0[key[i]]++, i);
    place(part1[key[i + 1]]++, i + 1);
    place(part2[key[i + 2]]++, i + 2);
    place(part3[key[i + 3]]++, i + 3);
  }
  uint32_t* const tail[kParts] = {part0, part1, part2, part3};
  for (size_t j = 0; i < n; ++i, ++j) place(tail[j][key[i]]++, i);
}
}  // namespace

template <class Normal>
void ScaleSweep::ringSortImpl(const double* xyz, const Normal* normals, const double q[3],
                              const std::vector<spatial::Neighbor>& nb, LocalPoints& out,
                              std::vector<uint32_t>& ringEnd) const {
  const size_t M = radii_.size(), n = nb.size();
  thread_local std::vector<uint32_t> key;
  key.resize(n);
  if (oneStep_) {
    ringKeysOneStep(nb.data(), n, lowBits_, shift_, keyOfCell_.data(), int64_t(keyOfCell_.size() - 1),
                    keyBound_.data(), key.data());
  } else {
    for (size_t i = 0; i < n; ++i) key[i] = ringKey(nb[i].d2);
  }
  // A counting sort in four interleaved parts (entries i % 4), each with its own counts and
  // write positions: runs of equal keys (neighbours close in memory are close in distance)
  // would otherwise wait on each other's increments. Ring k holds its part-0 entries, then
  // part 1's, ... The order inside a ring is therefore not the neighbours' order; no result
  // depends on it (fixed-point sums).
  thread_local std::vector<uint32_t> counts;
  counts.assign(kParts * (M + 1), 0);
  uint32_t* part[kParts];
  for (size_t j = 0; j < kParts; ++j) part[j] = counts.data() + j * (M + 1);
  size_t i = 0;
  for (; i + kParts <= n; i += kParts)
    for (size_t j = 0; j < kParts; ++j) ++part[j][key[i + j]];
  for (size_t j = 0; i < n; ++i, ++j) ++part[j][key[i]];
  ringEnd.resize(M);
  uint32_t start = 0;
  for (size_t k = 0; k <= M; ++k) {
    for (size_t j = 0; j < kParts; ++j) {
      const uint32_t c = part[j][k];
      part[j][k] = start;
      start += c;
    }
    if (k < M) ringEnd[M - 1 - k] = start;  // keys 0 .. k lie within radii_[M-1-k]
  }
  out.resize(n);
  placeInRings(xyz, normals, q, nb.data(), key.data(), n, part[0], part[1], part[2], part[3], out.x.data(),
               out.y.data(), out.z.data(), out.nx.data(), out.ny.data(), out.nz.data(), out.index.data());
  if constexpr (std::is_same_v<Normal, float>) out.unitNormals(0, n);
}

void ScaleSweep::ringSort(const double* xyz, const float* normals, const double q[3],
                          const std::vector<spatial::Neighbor>& nb, LocalPoints& out,
                          std::vector<uint32_t>& ringEnd) const {
  ringSortImpl(xyz, normals, q, nb, out, ringEnd);
}

void ScaleSweep::ringSort(const double* xyz, const double* unitNormals, const double q[3],
                          const std::vector<spatial::Neighbor>& nb, LocalPoints& out,
                          std::vector<uint32_t>& ringEnd) const {
  ringSortImpl(xyz, unitNormals, q, nb, out, ringEnd);
}

void ScaleSweep::compute(const double* xyz, const float* normals, const double q[3],
                         const std::vector<spatial::Neighbor>& nb, std::vector<GlsSample>& out) const {
  thread_local LocalPoints pts;
  thread_local std::vector<uint32_t> ringEnd;
  ringSort(xyz, normals, q, nb, pts, ringEnd);
  compute(pts, ringEnd, out);
}

void ScaleSweep::compute(const LocalPoints& pts, const std::vector<uint32_t>& ringEnd,
                         std::vector<GlsSample>& out) const {
  const size_t L = t_.size();
  out.assign(L, GlsSample{});
  auto endAt = [&](size_t l) { return ringEnd[atScale_[l]]; };  // the entries within t_l
  const double fixed = std::ldexp(1.0, fractionalBits(endAt(0)));
  // Fine to coarse: A_k(t_l) = sum over rings b >= l, each rescaled back by t_b^(2k + deg m).
  static const int deg[kMoments] = {0, 1, 1, 1, 0, 0, 0, 1, 2};  // length degree of each moment
  double A[kTerms] = {0};
  for (size_t l = L; l-- > 0;) {
    uint64_t ring[kTerms];
    ringSums(pts, l + 1 < L ? endAt(l + 1) : 0, endAt(l), t_[l], fixed, ring);
    const std::vector<double>& tp = tpow_[l];
    for (int e = 0; e < 3; ++e)
      for (int j = 0; j < kMoments; ++j)
        A[e * kMoments + j] += double(int64_t(ring[e * kMoments + j])) / fixed * tp[size_t(2 * e + deg[j])];
    const double t = t_[l], it2 = 1.0 / (t * t);
    double v[kMoments], dv[kMoments];
    for (int j = 0; j < kMoments; ++j) {
      const double a0 = A[j], a2 = A[kMoments + j], a4 = A[2 * kMoments + j];
      v[j] = a0 - 2 * a2 * it2 + a4 * it2 * it2;
      dv[j] = 4 * a2 * it2 / t - 4 * a4 * it2 * it2 / t;
    }
    FitSums s, ds;
    s.w = v[0], ds.w = dv[0];
    for (int c = 0; c < 3; ++c) {
      s.p[size_t(c)] = v[1 + c], ds.p[size_t(c)] = dv[1 + c];
      s.n[size_t(c)] = v[4 + c], ds.n[size_t(c)] = dv[4 + c];
    }
    s.pn = v[7], ds.pn = dv[7];
    s.pp = v[8], ds.pp = dv[8];
    out[l] = glsFromSums(s, ds, t, endAt(l));
  }
}

}  // namespace mscale::fit
