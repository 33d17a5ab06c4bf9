// KdTree: exact k-nearest and radius neighbour search over 3-D double points (FLANN inside).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace mscale::spatial {

struct Neighbor {
  double d2;       // squared distance, computed as dx*dx + dy*dy + dz*dz in double
  uint32_t index;  // index into the points the tree was built on
};

/// Exact searches whose results are a pure function of the point set: neighbours come
/// sorted by (squared distance, id), where id is the caller's stable point id (the input
/// index), so that ties never depend on the tree's layout, the tile or the thread.
/// Queries are const and may run concurrently.
class KdTree {
 public:
  /// `xyz` (3 per point) and `ids` must outlive the tree; ids may be null (index = id).
  KdTree(const double* xyz, const uint64_t* ids, size_t n);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  size_t size() const { return n_; }
  /// The k nearest points within distance rmax of q (all of them if fewer).
  void knn(const double q[3], size_t k, double rmax, std::vector<Neighbor>& out) const;
  /// All points within distance r of q (inclusive).
  void radius(const double q[3], double r, std::vector<Neighbor>& out) const;

 private:
  void sortByDistanceThenId(std::vector<Neighbor>& v) const;
  void radiusSquared(const double q[3], double r2, std::vector<Neighbor>& out) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const double* xyz_;
  const uint64_t* ids_;
  size_t n_;
};

}  // namespace mscale::spatial
