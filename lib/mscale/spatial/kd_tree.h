// KdTree: exact k-nearest and radius neighbour search over 3-D double points.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mscale::spatial {

struct Neighbor {
  double d2;       // squared distance, computed as dx*dx + dy*dy + dz*dz in double
  uint32_t index;  // index into the points the tree was built on
  /// Left unset: the searches grow their output by a leaf, write it and shrink it, and
  /// zeroing what is about to be written was 5% of a radius query.
  Neighbor() {}
  Neighbor(double d2_, uint32_t index_) : d2(d2_), index(index_) {}
};

/// Exact searches whose results are a pure function of the point set: neighbours come
/// sorted by (squared distance, id), where id is the caller's stable point id (the input
/// index), and ties are decided by that order inside the search itself, so that results never
/// depend on the tree's layout, the tile or the thread. Queries are const and may run
/// concurrently.
///
/// A 3-D tree written for this job (FLANN's generic KDTreeSingleIndex with its virtual
/// result sets was 1.6x slower than PCL on k-NN normals): median splits on the widest axis,
/// leaves of at most kLeafSize points stored contiguously, and the incremental cell distance
/// of Arya and Mount for pruning.
class KdTree {
 public:
  /// `xyz` (3 per point) is copied in tree order; `ids` must outlive the tree and may be null
  /// (then id = index).
  KdTree(const double* xyz, const uint64_t* ids, size_t n);

  size_t size() const { return n_; }
  /// The k points with the smallest (distance, id) within distance rmax of q (inclusive).
  void knn(const double q[3], size_t k, double rmax, std::vector<Neighbor>& out) const;
  /// All points within distance r of q (inclusive), sorted by (distance, id).
  void radius(const double q[3], double r, std::vector<Neighbor>& out) const;
  /// The same set in traversal order: for callers whose sums do not depend on order.
  void radiusUnsorted(const double q[3], double r, std::vector<Neighbor>& out) const;

  /// The points in tree order (leaf by leaf): querying in this order keeps caches warm.
  const std::vector<uint32_t>& treeOrder() const { return perm_; }

  static constexpr uint32_t kLeafSize = 12;

 private:
  struct Node {
    double split;
    uint32_t first;  // inner: index of the left child (right = first + 1); leaf: first point
    uint32_t count;  // 0 for inner nodes
    uint32_t axis;
  };
  /// A point while the tree is built: moved with its position, so that the build reads memory
  /// in order instead of through the permutation.
  struct BuildPoint {
    double p[3];
    uint32_t index;
  };
  /// A subtree left by the top of the build for the parallel phase: points [begin, end), its
  /// root at nodes_[slot].
  struct Subtree {
    uint32_t slot, begin, end;
  };
  /// How points [begin, end) split: on the widest axis of their box, at the median, which
  /// nth_element moves to `mid`; `leaf` when they all coincide. Reorders only that range.
  struct Split {
    bool leaf;
    uint32_t axis, mid;
    double value;
  };
  static Split splitRange(uint32_t begin, uint32_t end, BuildPoint* pts);
  /// Builds the subtree of points [begin, end), depth first, with its root at nodes[node].
  static void build(std::vector<Node>& nodes, uint32_t node, uint32_t begin, uint32_t end, BuildPoint* pts);
  template <class Visit>
  void descend(uint32_t node, const double* q, double cellDist, double off[3], Visit& visit, const double& bound) const;
  bool before(double d2a, uint32_t a, double d2b, uint32_t b) const {
    return d2a != d2b ? d2a < d2b : id(a) < id(b);
  }
  uint64_t id(uint32_t i) const { return ids_ ? ids_[i] : i; }

  size_t n_;
  const uint64_t* ids_;
  std::vector<uint32_t> perm_;  // tree order -> caller's index
  std::vector<double> xyz_;     // positions in tree order
  std::vector<Node> nodes_;
};

}  // namespace mscale::spatial
