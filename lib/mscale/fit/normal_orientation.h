// Consistent normal orientation by propagation over a minimum spanning tree (Hoppe et al.
// 1992, §3.3), on a grid of cells so that it streams and never depends on tiling.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace mscale::fit {

/// Hoppe et al. propagate orientation over the minimum spanning tree of a neighbour graph
/// weighted by 1 - |n_i . n_j|. mscale runs that propagation on cells of a global grid
/// (edge `cellSize`, fixed origin) instead of on points: each cell's axis is the principal
/// eigenvector of sum(n n^T) over its points, cells are linked to their 26 neighbours, the
/// MST is taken with Kruskal's algorithm (ties by cell order), and every connected component
/// starts from its topmost cell, whose axis is turned to +z (Hoppe's rule for the root).
/// A point then takes the side of its cell's axis.
/// Determinism: the per-cell sums are accumulated in 64-bit fixed point, so they do not
/// depend on the order in which points arrive (tiles, threads, chunks).
/// Limitation: surfaces closer than a cell (thin sheets) can be mis-oriented; choose the
/// cell below the thickness of the thinnest part.
class CellOrienter {
 public:
  CellOrienter(const std::array<double, 3>& origin, double cellSize);
  /// Adds oriented-or-not unit normals; points with a zero normal are ignored.
  void add(const double* xyz, const float* normals, size_t n);
  /// Builds the MST over cells and propagates orientation.
  void solve();
  /// +1 or -1: the factor that orients normal n of a point at p. Not thread-safe (it keeps
  /// the last cell looked up): call it from one thread, as the writer does.
  float sign(const double* p, const float* n) const;
  size_t cells() const { return axis_.size(); }
  size_t components() const { return components_; }

 private:
  using Key = std::array<int64_t, 3>;
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return size_t(k[0] * 73856093) ^ size_t(k[1] * 19349663) ^ size_t(k[2] * 83492791);
    }
  };
  Key keyOf(const double* p) const;
  std::array<double, 3> origin_;
  double cell_;
  std::unordered_map<Key, std::array<int64_t, 6>, KeyHash> sums_;
  std::unordered_map<Key, uint32_t, KeyHash> index_;
  std::vector<std::array<float, 3>> axis_;
  size_t components_ = 0;
  mutable Key lastKey_{INT64_MIN, 0, 0};
  mutable uint32_t lastIndex_ = UINT32_MAX;
};

}  // namespace mscale::fit
