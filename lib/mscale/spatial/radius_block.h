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
/// once around the first point of a run with r + the run's extent; query() then filters those
/// candidates. Each query returns exactly the set KdTree::radiusUnsorted returns (distances
/// computed with the same expression, the same inclusive bound), in another order: callers
/// must not depend on the order (the fixed-point fits do not).
class RadiusBlock {
 public:
  /// `treeXyz` are the points the tree was built on. The run starts at query point `begin`
  /// of `queries` and takes the consecutive ones before `end` that lie within `extent` of it,
  /// at most kMaxRun. Returns the run's end.
  size_t gather(const KdTree& tree, const double* treeXyz, const double* queries, size_t begin, size_t end, double r,
                double extent);
  /// The points within r of q (q one of the run's points, or any point within `extent` of the first).
  void query(const double q[3], std::vector<Neighbor>& out) const;

  static constexpr size_t kMaxRun = 32;

 private:
  double r_ = 0;
  std::vector<double> x_, y_, z_;
  std::vector<uint32_t> index_;
  std::vector<Neighbor> scratch_;
};

}  // namespace mscale::spatial
