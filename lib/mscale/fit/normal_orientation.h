// Consistent normal orientation by propagation over a minimum spanning tree (Hoppe et al.
// 1992, §3.3), on a grid of cells so that it streams and never depends on tiling.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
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
  ~CellOrienter();
  /// Adds oriented-or-not unit normals; points with a zero normal are ignored. The sums are in
  /// fixed point, so the order of the calls and of the points does not change them.
  void add(const double* xyz, const float* normals, size_t n);
  /// Builds the MST over cells and propagates orientation.
  void solve();
  /// Turns each of the n normals to its cell's side (a point outside every cell keeps its
  /// normal), in parallel: each point's factor depends on its own cell alone.
  void orient(const double* xyz, float* normals, size_t n) const;
  size_t cells() const { return axis_.size(); }
  size_t components() const { return components_; }

 private:
  using Key = std::array<int64_t, 3>;
  Key keyOf(const double* p) const;
  std::array<double, 3> origin_;
  double cell_;
  /// The per-cell sums and the cell index (abseil's flat tables), kept out of this header.
  struct Cells;
  std::unique_ptr<Cells> cells_;
  std::vector<std::array<float, 3>> axis_;
  size_t components_ = 0;
};

}  // namespace mscale::fit
