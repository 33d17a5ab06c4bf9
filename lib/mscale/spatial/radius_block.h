// RadiusBlock: radius queries for a run of nearby query points, served by one tree query
// around the run and one filter pass per point.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mscale/spatial/kd_tree.h"

namespace mscale::spatial {

/// For points visited in a space-filling-curve order (the engine's Morton-sorted tiles),
/// consecutive queries of the same radius overlap almost entirely. gather() queries the tree
/// once around the first point of a run with r + the run's extent and copies the candidates
/// into compact arrays; query() then filters those. Each query returns exactly the set
/// KdTree::radiusUnsorted returns (distances computed with the same expression, the same
/// inclusive bound), in another order, as indices into the candidates: callers must not
/// depend on the order (the fixed-point fits do not). Reading the compact candidates instead
/// of the tile's arrays keeps the per-point work in cache.
class RadiusBlock {
 public:
  /// `treeXyz` are the points the tree was built on. The run starts at query point `begin`
  /// of `queries` and takes the consecutive ones before `end` that lie within `extent` of it,
  /// at most kMaxRun. Returns the run's end.
  size_t gather(const KdTree& tree, const double* treeXyz, const double* queries, size_t begin, size_t end, double r,
                double extent);
  /// The points within r of q (a point of the run), as indices into candidates().
  void query(const double q[3], std::vector<Neighbor>& out) const;
  /// The run's candidates: their indices in the tree's points, and their positions (3 each).
  const std::vector<uint32_t>& candidates() const { return index_; }
  const std::vector<double>& positions() const { return xyz_; }

  static constexpr size_t kMaxRun = 64;

 private:
  double r_ = 0;
  std::vector<double> x_, y_, z_, xyz_;
  std::vector<uint32_t> index_;
  std::vector<Neighbor> scratch_;
};

}  // namespace mscale::spatial
