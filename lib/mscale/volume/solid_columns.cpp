#include "mscale/volume/solid_columns.h"
#include "mscale/core/error.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

namespace mscale::volume {

namespace {

/// The edge function of the directed edge a -> b in the (y, z) plane, evaluated from the
/// endpoints in a canonical (lexicographic) order and negated when a -> b runs the other way:
/// the two triangles sharing an edge get exactly opposite values at every point, so the
/// top-left rule below gives a crossing on a shared edge to exactly one of them. The order is
/// settled once per triangle; value() is the same expression for both triangles.
/// Held by value, not as pointers into the positions: the rows' writes (doubles) could alias
/// those, and the compiler reloaded every coordinate after each crossing. The differences are
/// the ones value() computed at each call, so the bits are too.
struct EdgeFunction {
  double py, pz, qy, qz;  // the edge's ends in a canonical order (lower y, then lower z, first)
  bool reversed;
  bool owns;  // the top-left rule's claim on points exactly on the edge
  EdgeFunction(const double* a, const double* b) {
    reversed = (a[1] > b[1]) || (a[1] == b[1] && a[2] > b[2]);
    const double* p = reversed ? b : a;
    const double* q = reversed ? a : b;
    py = p[1], pz = p[2], qy = q[1] - p[1], qz = q[2] - p[2];
    // Top-left rule for a counter-clockwise triangle in (y, z): a point on an edge belongs to
    // it when the edge points "down" (dz < 0), or is horizontal and points in -y.
    const double dy = b[1] - a[1], dz = b[2] - a[2];
    owns = dz < 0 || (dz == 0 && dy < 0);
  }
  double value(double y, double z) const {
    const double e = qy * (z - pz) - qz * (y - py);
    return reversed ? -e : e;
  }
};
}  // namespace

void SolidColumns::setUp(const std::vector<double>& P, double h, double margin, const std::vector<uint32_t>* only) {
  h_ = h;
  if (!(h > 0) || !std::isfinite(h)) throw UsageError("SolidColumns: the spacing must be positive");
  double lo[3] = {std::numeric_limits<double>::infinity(), 0, 0}, hi[3];
  lo[1] = lo[2] = lo[0];
  hi[0] = hi[1] = hi[2] = -lo[0];
  for (size_t i = 0; i < P.size(); ++i) lo[i % 3] = std::min(lo[i % 3], P[i]), hi[i % 3] = std::max(hi[i % 3], P[i]);
  y0_ = lo[1] - margin - h, z0_ = lo[2] - margin - h;
  const auto [ny, nz] = latticeSize(hi[1] - lo[1], hi[2] - lo[2], h, margin);
  ny_ = ny, nz_ = nz;
  if (double(ny_) * double(nz_) > kMaxRows)
    throw UsageError("SolidColumns: " + std::to_string(ny_) + " x " + std::to_string(nz_) +
                                " rows: the spacing is too small for this model");

  // Tiles of rows that some ball of `only` reaches.
  const size_t ty = (ny_ + kTile - 1) / kTile, tz = (nz_ + kTile - 1) / kTile;
  tz_ = tz;
  std::vector<uint8_t> wanted(ty * tz, only ? 0 : 1);
  if (only)
    for (uint32_t v : *only) {
      const double y = P[3 * size_t(v) + 1], z = P[3 * size_t(v) + 2];
      const long j0 = std::max(0L, long((y - margin - y0_) / h) - 1), j1 = std::min(long(ny_) - 1, long((y + margin - y0_) / h) + 1);
      const long k0 = std::max(0L, long((z - margin - z0_) / h) - 1), k1 = std::min(long(nz_) - 1, long((z + margin - z0_) / h) + 1);
      for (long a = j0 / long(kTile); a <= j1 / long(kTile); ++a)
        for (long b = k0 / long(kTile); b <= k1 / long(kTile); ++b) wanted[size_t(a) * tz + size_t(b)] = 1;
    }
  tileOf_.assign(ty * tz, -1);
  for (size_t t = 0; t < ty * tz; ++t)
    if (wanted[t]) tileOf_[t] = int64_t(tiles_.size()), tiles_.push_back({uint32_t(t / tz), uint32_t(t % tz)});
}

namespace {
constexpr size_t kTileRows = SolidColumns::kTile * SolidColumns::kTile;
}

/// Two passes over the sources (faces or points): count each row's crossings (atomic
/// counters), then write them straight into their row's bucket. The order inside a bucket
/// depends on the threads, so assemble() sorts each row by (x, direction, distance): the result
/// does not.
template <class Scan>
void SolidColumns::gather(size_t sources, Scan scan) {
  const size_t rows = tiles_.size() * kTileRows;
  std::vector<std::atomic<uint32_t>> count(rows);
  for (auto& c : count) c.store(0, std::memory_order_relaxed);
  tbb::parallel_for(size_t(0), sources, [&](size_t i) {
    scan(i, [&](uint64_t id, const Crossing&) { count[id].fetch_add(1, std::memory_order_relaxed); });
  });
  start_.assign(rows + 1, 0);
  for (size_t r = 0; r < rows; ++r) start_[r + 1] = start_[r] + count[r].load(std::memory_order_relaxed);
  for (size_t r = 0; r < rows; ++r) count[r].store(0, std::memory_order_relaxed);
  crossings_.reset(new Crossing[start_[rows]]);
  tbb::parallel_for(size_t(0), sources, [&](size_t i) {
    scan(i, [&](uint64_t id, const Crossing& c) {
      crossings_[start_[id] + count[id].fetch_add(1, std::memory_order_relaxed)] = c;
    });
  });
}

/// Closed meshes in one pass: a row's first two crossings go straight to (lo, hi), the few
/// beyond (1 to 5% of the rows on igea) to per-thread lists. Which crossings land inline
/// depends on the threads; every row with more than two is re-sorted as a whole, so the
/// result does not.
template <class Scan>
void SolidColumns::gatherPairs(size_t sources, Scan scan) {
  const size_t rows = tiles_.size() * kTileRows;
  // Hundreds of megabytes at fine lattices: their pages are faulted in on every thread (on one,
  // the kernel's clearing of them was a third of a radius's time).
  //
  // The counters are plain integers, incremented atomically (GCC's builtin: C++17 has no
  // atomic_ref), so that the array can grow like any other.
  HugeVector<uint32_t> count;
  resizeInParallel(count, rows);
  lo_.clear(), hi_.clear();
  resizeInParallel(lo_, rows);  // a row without crossings: the empty interval [0, 0]
  resizeInParallel(hi_, rows);
  using Spill = std::vector<std::pair<uint64_t, double>>;
  tbb::enumerable_thread_specific<Spill> spills;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, sources), [&](const tbb::blocked_range<size_t>& range) {
    Spill& spill = spills.local();
    for (size_t i = range.begin(); i != range.end(); ++i)
      scan(i, [&](uint64_t id, const Crossing& c) {
        const uint32_t n = __atomic_fetch_add(&count[id], 1u, __ATOMIC_RELAXED);
        if (n == 0) lo_[id] = c.x;
        else if (n == 1) hi_[id] = c.x;
        else spill.push_back({id, c.x});
      });
  });
  // The crossings' total, and the first row (lowest id, whatever the threads) with an odd count.
  struct Tally {
    uint64_t crossings = 0, firstOdd = UINT64_MAX;
  };
  const Tally tally = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, rows, 1 << 16), Tally{},
      [&](const tbb::blocked_range<size_t>& range, Tally t) {
        for (size_t r = range.begin(); r < range.end(); ++r) {
          const uint32_t n = count[r];
          t.crossings += n;
          if (n % 2 != 0) t.firstOdd = std::min<uint64_t>(t.firstOdd, r);
        }
        return t;
      },
      [](Tally a, const Tally& b) {
        a.crossings += b.crossings, a.firstOdd = std::min(a.firstOdd, b.firstOdd);
        return a;
      });
  crossingCount_ = tally.crossings;
  if (tally.firstOdd != UINT64_MAX)
    throw NotWatertight(rowName(tally.firstOdd) + " crosses the surface " +
                        std::to_string(count[tally.firstOdd]) +
                        " times (odd): the mesh does not bound a solid");
  tbb::parallel_for(size_t(0), rows, [&](size_t r) {
    if (hi_[r] < lo_[r]) std::swap(lo_[r], hi_[r]);
  });
  Spill extra;
  for (const Spill& s : spills) extra.insert(extra.end(), s.begin(), s.end());
  // Equal x are equal bits but for the sign of zero: -0 goes first, so any arrival order sorts alike.
  auto before = [](double a, double b) { return a != b ? a < b : std::signbit(a) > std::signbit(b); };
  // A total order (no two distinct entries compare equal), so the parallel sort is deterministic.
  tbb::parallel_sort(extra.begin(), extra.end(),
                     [&](const auto& a, const auto& b) { return a.first != b.first ? a.first < b.first : before(a.second, b.second); });
  more_.assign(tiles_.size(), 0);
  undefined_.assign(tiles_.size(), 0);
  moreStart_.assign(1, 0);
  std::vector<double> x;
  for (size_t e = 0; e < extra.size();) {
    const uint64_t r = extra[e].first;
    x.assign({lo_[r], hi_[r]});
    for (; e < extra.size() && extra[e].first == r; ++e) x.push_back(extra[e].second);
    std::sort(x.begin(), x.end(), before);
    lo_[r] = x[0], hi_[r] = x[1];
    moreRow_.push_back(r);
    moreX_.insert(moreX_.end(), x.begin() + 2, x.end());
    moreStart_.push_back(moreX_.size());
    more_[r / kTileRows] |= uint64_t(1) << (r % kTileRows);
  }
  indexMore();
}

std::string SolidColumns::rowName(uint64_t id) const {
  const auto& t = tiles_[id / kTileRows];
  const size_t in = id % kTileRows;
  const size_t j = size_t(t[0]) * kTile + in / kTile, k = size_t(t[1]) * kTile + in % kTile;
  return "row y = " + std::to_string(y0_ + (double(j) + 0.5) * h_) + ", z = " + std::to_string(z0_ + (double(k) + 0.5) * h_);
}

/// Per tile, where its rows with more intervals start in moreRow_ (ascending ids): a row's
/// entry is that start plus the number of flagged rows before it in the tile.
void SolidColumns::indexMore() {
  moreTileStart_.assign(tiles_.size(), 0);
  size_t i = 0;
  for (size_t t = 0; t < tiles_.size(); ++t) {
    moreTileStart_[t] = uint32_t(i);
    i += size_t(__builtin_popcountll(more_[t]));
  }
}

SolidColumns::SolidColumns(const std::vector<double>& P, const std::vector<std::array<uint32_t, 3>>& T, double h,
                           double margin, const std::vector<uint32_t>* only, Fill fill) {
  if (P.empty() || T.empty()) throw UsageError("SolidColumns: an empty mesh bounds no solid");
  setUp(P, h, margin, only);
  auto scan = [&](size_t f, auto&& emit) {
    const double* v[3] = {&P[3 * T[f][0]], &P[3 * T[f][1]], &P[3 * T[f][2]]};
    const double area2 = (v[1][1] - v[0][1]) * (v[2][2] - v[0][2]) - (v[1][2] - v[0][2]) * (v[2][1] - v[0][1]);
    if (area2 == 0) return;  // seen edge-on: the neighbours' edges take its crossings
    const bool enters = area2 < 0;           // area2 is twice the x component of the face normal
    if (area2 < 0) std::swap(v[1], v[2]);  // counter-clockwise in (y, z)
    const double ylo = std::min({v[0][1], v[1][1], v[2][1]}), yhi = std::max({v[0][1], v[1][1], v[2][1]});
    const double zlo = std::min({v[0][2], v[1][2], v[2][2]}), zhi = std::max({v[0][2], v[1][2], v[2][2]});
    const long jlo = long(std::ceil((ylo - y0_) / h - 0.5)), jhi = long(std::floor((yhi - y0_) / h - 0.5));
    const long klo = long(std::ceil((zlo - z0_) / h - 0.5)), khi = long(std::floor((zhi - z0_) / h - 0.5));
    const EdgeFunction edge[3] = {{v[1], v[2]}, {v[2], v[0]}, {v[0], v[1]}};  // edge e faces vertex e
    const double x[3] = {v[0][0], v[1][0], v[2][0]};
    for (long j = std::max(jlo, 0L); j <= jhi && j < long(ny_); ++j)
      for (long k = std::max(klo, 0L); k <= khi && k < long(nz_); ++k) {
        const int64_t tile = tileOf_[size_t(j) / kTile * tz_ + size_t(k) / kTile];
        if (tile < 0) continue;
        const uint64_t id = uint64_t(tile) * kTileRows + (size_t(j) % kTile) * kTile + size_t(k) % kTile;
        const double y = y0_ + (double(j) + 0.5) * h, z = z0_ + (double(k) + 0.5) * h;
        double w[3];
        bool inside = true;
        for (int e = 0; e < 3 && inside; ++e) {
          w[e] = edge[e].value(y, z);
          inside = w[e] > 0 || (w[e] == 0 && edge[e].owns);
        }
        if (!inside) continue;
        const double s = w[0] + w[1] + w[2];
        emit(id, Crossing{(w[0] * x[0] + w[1] * x[1] + w[2] * x[2]) / s, enters, 0.0f});
      }
  };
  if (fill == Fill::Parity) {
    gatherPairs(T.size(), scan);
  } else {
    gather(T.size(), scan);
    assemble(0.0);
  }
}

SolidColumns::SolidColumns(const std::vector<double>& P, const std::vector<float>& N, double surfel, double h,
                           double margin, const std::vector<uint32_t>* only) {
  if (P.empty() || N.size() != P.size()) throw UsageError("SolidColumns: oriented points needed");
  setUp(P, h, margin, only);
  // Each point is a disk of radius `surfel` in its tangent plane; a row crosses it where the
  // row meets the plane within the disk. Grazing disks count too: near a silhouette a row's two
  // crossings both graze, and dropping one of them would fill the row to infinity.
  auto scan = [&](size_t i, auto&& emit) {
    const double* p = &P[3 * i];
    const double n[3] = {N[3 * i], N[3 * i + 1], N[3 * i + 2]};
    if (!(std::fabs(n[0]) > 1e-6)) return;
    const long jlo = long(std::ceil((p[1] - surfel - y0_) / h_ - 0.5)), jhi = long(std::floor((p[1] + surfel - y0_) / h_ - 0.5));
    const long klo = long(std::ceil((p[2] - surfel - z0_) / h_ - 0.5)), khi = long(std::floor((p[2] + surfel - z0_) / h_ - 0.5));
    for (long j = std::max(jlo, 0L); j <= jhi && j < long(ny_); ++j)
      for (long k = std::max(klo, 0L); k <= khi && k < long(nz_); ++k) {
        const int64_t tile = tileOf_[size_t(j) / kTile * tz_ + size_t(k) / kTile];
        if (tile < 0) continue;
        const uint64_t id = uint64_t(tile) * kTileRows + (size_t(j) % kTile) * kTile + size_t(k) % kTile;
        const double dy = y0_ + (double(j) + 0.5) * h_ - p[1], dz = z0_ + (double(k) + 0.5) * h_ - p[2];
        const double dx = -(n[1] * dy + n[2] * dz) / n[0];
        if (dx * dx + dy * dy + dz * dz > surfel * surfel) continue;
        emit(id, Crossing{p[0] + dx, n[0] < 0, float(dx * dx + dy * dy + dz * dz)});
      }
  };
  gather(P.size() / 3, scan);
  // Overlapping disks of one sheet cross a row at nearly the same x with the same direction:
  // runs closer than 4 radii become one crossing, that of the disk whose centre is nearest (a
  // disk leaves a curved surface by d^2 / 2R at distance d from its centre; the mean of the run
  // put the sheet ~rho^2/4R outside, 3% of H on a sphere at r = R/5).
  assemble(4 * surfel);
}

void SolidColumns::assemble(double mergeWithin) {
  const size_t rows = tiles_.size() * kTileRows;
  // Row id -> lattice (j, k).
  auto jk = [&](uint64_t id) {
    const auto& t = tiles_[id / kTileRows];
    const size_t in = id % kTileRows;
    return std::array<size_t, 2>{size_t(t[0]) * kTile + in / kTile, size_t(t[1]) * kTile + in % kTile};
  };
  Crossing* sorted = crossings_.get();
  const std::vector<uint64_t> count = start_;  // row r's crossings: [count[r], count[r + 1])
  tbb::parallel_for(size_t(0), rows, [&](size_t r) {
    if (count[r + 1] - count[r] > 1) std::sort(sorted + count[r], sorted + count[r + 1]);
  });
  // Intervals from the crossings' directions; +-kFar stands for "beyond the
  // row's crossings" (the ball's chord clips it). A row without crossings takes the state its
  // nearest crossed row has far from its crossings (before the first one): outside next to a
  // convex sheet, inside next to a concave one (a multi-source breadth-first pass over the
  // lattice of rows, in a fixed order).
  constexpr double kFar = 1e300;
  std::vector<double> x;
  std::vector<uint8_t> undefinedRow(rows, 0);
  std::vector<int8_t> farInside(rows, -1);
  std::vector<uint64_t> queue;
  for (size_t r = 0; r < rows; ++r)
    if (count[r + 1] > count[r]) farInside[r] = !sorted[count[r]].enters, queue.push_back(r);
  for (size_t head = 0; head < queue.size(); ++head) {
    const uint64_t r = queue[head];
    const auto [j, k] = jk(r);
    const long nj[4] = {long(j) - 1, long(j) + 1, long(j), long(j)}, nk[4] = {long(k), long(k), long(k) - 1, long(k) + 1};
    for (int q = 0; q < 4; ++q) {  // neighbours within stored tiles
      if (nj[q] < 0 || nk[q] < 0 || nj[q] >= long(ny_) || nk[q] >= long(nz_)) continue;
      const int64_t t = tileOf_[size_t(nj[q]) / kTile * tz_ + size_t(nk[q]) / kTile];
      if (t < 0) continue;
      const uint64_t n = uint64_t(t) * kTileRows + (size_t(nj[q]) % kTile) * kTile + size_t(nk[q]) % kTile;
      if (farInside[n] < 0) farInside[n] = farInside[r], queue.push_back(n);
    }
  }
  for (size_t r = 0; r < rows; ++r) {
    const uint64_t b0 = count[r], b1 = count[r + 1];
    bool inside = farInside[r] == 1;
    if (inside) x.push_back(-kFar);
    for (uint64_t i = b0; i < b1; ++i) {
      const bool enters = sorted[i].enters;
      if (mergeWithin > 0) {  // a run of one direction within mergeWithin: its nearest disk
        uint64_t e = i + 1, best = i;
        while (e < b1 && sorted[e].enters == enters && sorted[e].x - sorted[e - 1].x < mergeWithin) {
          if (sorted[e].centre < sorted[best].centre) best = e;
          ++e;
        }
        if (enters != inside) x.push_back(sorted[best].x), inside = enters;
        else undefinedRow[r] = 1;
        i = e - 1;
        continue;
      }
      if (enters == inside) {  // two entries or two exits in a row
        undefinedRow[r] = 1;
        continue;
      }
      x.push_back(sorted[i].x);
      inside = enters;
    }
    if (inside) x.push_back(kFar);
    start_[r + 1] = x.size();
  }
  crossings_.reset();
  store(x, undefinedRow);
}

/// From the CSR (start_, x) to the first interval per row plus the rare further ones.
void SolidColumns::store(const std::vector<double>& x, const std::vector<uint8_t>& undefinedRows) {
  const size_t rows = tiles_.size() * kTileRows;
  crossingCount_ = x.size();
  lo_.clear(), hi_.clear();
  resizeInParallel(lo_, rows);
  resizeInParallel(hi_, rows);
  more_.assign(tiles_.size(), 0);
  undefined_.assign(tiles_.size(), 0);
  tbb::parallel_for(size_t(0), tiles_.size(), [&](size_t t) {
    for (size_t i = 0; i < kTileRows; ++i) {
      const size_t r = t * kTileRows + i;
      if (start_[r + 1] - start_[r] >= 2) lo_[r] = x[start_[r]], hi_[r] = x[start_[r] + 1];
      if (start_[r + 1] - start_[r] > 2) more_[t] |= uint64_t(1) << i;
      if (!undefinedRows.empty() && undefinedRows[r]) undefined_[t] |= uint64_t(1) << i;
    }
  });
  moreStart_.assign(1, 0);
  for (size_t r = 0; r < rows; ++r)
    if (start_[r + 1] - start_[r] > 2) {
      moreRow_.push_back(r);
      moreX_.insert(moreX_.end(), x.begin() + long(start_[r] + 2), x.begin() + long(start_[r + 1]));
      moreStart_.push_back(moreX_.size());
    }
  std::vector<uint64_t>().swap(start_);
  indexMore();
}

std::pair<const double*, const double*> SolidColumns::moreIntervals(size_t j, size_t k) const {
  const int64_t t = tileOf_[(j / kTile) * tz_ + k / kTile];
  if (t < 0) return {nullptr, nullptr};
  const unsigned bit = unsigned((j % kTile) * kTile + k % kTile);
  const uint64_t flags = more_[size_t(t)];
  if (!((flags >> bit) & 1)) return {nullptr, nullptr};
  const size_t i = moreTileStart_[size_t(t)] + size_t(__builtin_popcountll(flags & ((uint64_t(1) << bit) - 1)));
  return {moreX_.data() + moreStart_[i], moreX_.data() + moreStart_[i + 1]};
}

}  // namespace mscale::volume
