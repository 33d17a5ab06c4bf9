#include "mscale/fit/normal_orientation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <tuple>

#include <absl/container/flat_hash_map.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace mscale::fit {

namespace {
constexpr double kFixed = double(1 << 30);  // fixed-point scale of the n n^T sums

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  bool unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
};
}  // namespace

// Open addressing (abseil's Swiss tables): a point's cell is a probe of a flat array, where
// std::unordered_map chased a node per point (110 ns a point, 1M points in random order).
struct CellOrienter::Cells {
  using Sums = std::array<int64_t, 6>;  // n n^T in fixed point: xx, xy, xz, yy, yz, zz
  /// Inline hash and equality of the three integers: abseil's own hash of the array ran its
  /// byte hash (LowLevelHash) and the equality a memcmp, two calls per probe. The murmur3
  /// finaliser mixes every bit into the low (control) and high (slot) bits abseil takes.
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint64_t h = uint64_t(k[0]) * 0x9E3779B97F4A7C15ull ^ uint64_t(k[1]) * 0xC2B2AE3D27D4EB4Full ^
                   uint64_t(k[2]) * 0x165667B19E3779F9ull;
      h ^= h >> 33, h *= 0xff51afd7ed558ccdull, h ^= h >> 33, h *= 0xc4ceb9fe1a85ec53ull, h ^= h >> 33;
      return size_t(h);
    }
  };
  struct KeyEq {
    bool operator()(const Key& a, const Key& b) const { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }
  };
  absl::flat_hash_map<Key, Sums, KeyHash, KeyEq> sums;
  absl::flat_hash_map<Key, uint32_t, KeyHash, KeyEq> index;  // after solve(): the cell's axis in axis_
};

CellOrienter::CellOrienter(const std::array<double, 3>& origin, double cellSize)
    : origin_(origin), cell_(cellSize), cells_(std::make_unique<Cells>()) {}

CellOrienter::~CellOrienter() = default;

CellOrienter::Key CellOrienter::keyOf(const double* p) const {
  return {int64_t(std::floor((p[0] - origin_[0]) / cell_)), int64_t(std::floor((p[1] - origin_[1]) / cell_)),
          int64_t(std::floor((p[2] - origin_[2]) / cell_))};
}

void CellOrienter::add(const double* xyz, const float* normals, size_t n) {
  // Scans are spatially coherent in file order: most points fall in the previous point's cell.
  const Cells::KeyEq same;
  Key last{INT64_MIN, 0, 0};
  Cells::Sums* cell = nullptr;
  for (size_t i = 0; i < n; ++i) {
    const float* v = normals + 3 * i;
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) continue;
    const Key key = keyOf(xyz + 3 * i);
    if (!cell || !same(key, last)) {
      cell = &cells_->sums[key];
      last = key;
    }
    auto& s = *cell;
    int k = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) s[size_t(k++)] += int64_t(std::llround(double(v[a]) * double(v[b]) * kFixed));
  }
}

void CellOrienter::solve() {
  // Cells in lexicographic (z, y, x) order: indices that do not depend on hashing.
  std::vector<Key> keys;
  auto& sums = cells_->sums;
  auto& index = cells_->index;
  keys.reserve(sums.size());
  for (const auto& kv : sums) keys.push_back(kv.first);
  tbb::parallel_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
  });
  axis_.resize(keys.size());
  index.reserve(keys.size());
  for (uint32_t i = 0; i < keys.size(); ++i) index[keys[i]] = i;
  tbb::parallel_for(size_t(0), keys.size(), [&](size_t i) {
    const auto& s = sums.at(keys[i]);
    Eigen::Matrix3d m;
    m << double(s[0]), double(s[1]), double(s[2]), double(s[1]), double(s[3]), double(s[4]), double(s[2]), double(s[4]),
        double(s[5]);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
    const Eigen::Vector3d a = es.eigenvectors().col(2);
    axis_[i] = {float(a[0]), float(a[1]), float(a[2])};
  });
  // Graph over the 13 "forward" neighbours of each cell; Kruskal on (weight, i, j). The edges
  // are gathered by whichever thread, then sorted by that total order: one list.
  // An edge's (w, i) packed into one integer that sorts as the pair does (w as an order-keeping
  // integer: sign bit flipped for w >= 0, all bits for w < 0, as |a.b| may round past 1).
  struct Edge {
    uint64_t wi;
    uint32_t j;
    uint32_t i() const { return uint32_t(wi); }
  };
  auto pack = [](float w, uint32_t i) {
    uint32_t bits;
    std::memcpy(&bits, &w, 4);
    bits = bits >> 31 ? ~bits : bits | 0x80000000u;
    return uint64_t(bits) << 32 | i;
  };
  tbb::enumerable_thread_specific<std::vector<Edge>> found;
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, uint32_t(keys.size()), 1024), [&](const tbb::blocked_range<uint32_t>& r) {
    auto& mine = found.local();
    for (uint32_t i = r.begin(); i < r.end(); ++i)
      // Offsets o = 9 (dz + 1) + 3 (dy + 1) + dx + 1 above 13 are the neighbours after this cell
      // in (z, y, x) order, the ones with a larger index: each edge is found once, from i.
      for (int o = 14; o < 27; ++o) {
        const Key nk{keys[i][0] + o % 3 - 1, keys[i][1] + o / 3 % 3 - 1, keys[i][2] + o / 9 - 1};
        const auto it = index.find(nk);
        if (it == index.end()) continue;
        const auto& a = axis_[i];
        const auto& b = axis_[it->second];
        mine.push_back({pack(1.0f - std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]), i), it->second});
      }
  });
  std::vector<Edge> edges;
  for (const auto& part : found) edges.insert(edges.end(), part.begin(), part.end());
  found.clear();
  // In place: a radix sort's second array of the edges was 180 MB more at the peak of a
  // 20M-point run (16 bytes an edge, about six edges a cell).
  tbb::parallel_sort(edges.begin(), edges.end(),
                     [](const Edge& a, const Edge& b) { return a.wi != b.wi ? a.wi < b.wi : a.j < b.j; });
  UnionFind uf(keys.size());
  std::vector<std::array<uint32_t, 2>> accepted;
  accepted.reserve(keys.size());
  for (const auto& e : edges)
    if (uf.unite(e.i(), e.j)) accepted.push_back({e.i(), e.j});
  // The tree as adjacency lists in one array (CSR), each cell's in the order Kruskal took them.
  std::vector<uint32_t> first(keys.size() + 1, 0), next(keys.size(), 0), tree(2 * accepted.size());
  for (const auto& e : accepted) ++first[e[0] + 1], ++first[e[1] + 1];
  for (size_t c = 0; c < keys.size(); ++c) first[c + 1] += first[c];
  std::copy(first.begin(), first.end() - 1, next.begin());
  for (const auto& e : accepted) tree[next[e[0]]++] = e[1], tree[next[e[1]]++] = e[0];
  // Roots: per component, the cell with the largest z (then largest y, x): keys are sorted
  // ascending, so walk from the end.
  std::vector<char> seen(keys.size(), 0);
  std::vector<uint32_t> stack;
  components_ = 0;
  for (size_t r = keys.size(); r-- > 0;) {
    if (seen[r]) continue;
    ++components_;
    if (axis_[r][2] < 0) axis_[r] = {-axis_[r][0], -axis_[r][1], -axis_[r][2]};
    seen[r] = 1;
    stack.assign(1, uint32_t(r));
    while (!stack.empty()) {
      const uint32_t c = stack.back();
      stack.pop_back();
      for (uint32_t t = first[c]; t < first[c + 1]; ++t) {
        const uint32_t nb = tree[t];
        if (seen[nb]) continue;
        seen[nb] = 1;
        auto& a = axis_[nb];
        const auto& p = axis_[c];
        if (a[0] * p[0] + a[1] * p[1] + a[2] * p[2] < 0) a = {-a[0], -a[1], -a[2]};
        stack.push_back(nb);
      }
    }
  }
  sums.clear();
}

void CellOrienter::orient(const double* xyz, float* normals, size_t n) const {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    Key last{INT64_MIN, 0, 0};
    uint32_t cell = UINT32_MAX;
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const Key key = keyOf(xyz + 3 * i);
      if (key != last) {
        const auto it = cells_->index.find(key);
        last = key;
        cell = it == cells_->index.end() ? UINT32_MAX : it->second;
      }
      if (cell == UINT32_MAX) continue;
      const auto& a = axis_[cell];
      float* v = normals + 3 * i;
      if (a[0] * v[0] + a[1] * v[1] + a[2] * v[2] < 0) v[0] = -v[0], v[1] = -v[1], v[2] = -v[2];
    }
  });
}

}  // namespace mscale::fit
