#include "mscale/spatial/kd_tree.h"

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>

#include <algorithm>
#include <cmath>

namespace mscale::spatial {
namespace {

/// Collects every point with squared distance <= r2; FLANN prunes with worstDist().
class CollectWithin : public flann::ResultSet<double> {
 public:
  CollectWithin(double r2, std::vector<Neighbor>& out) : r2_(r2), out_(out) {}
  bool full() const override { return true; }
  void addPoint(double dist, size_t index) override {
    if (dist <= r2_) out_.push_back({dist, uint32_t(index)});
  }
  double worstDist() const override { return r2_; }

 private:
  double r2_;
  std::vector<Neighbor>& out_;
};

}  // namespace

struct KdTree::Impl {
  flann::Matrix<double> data;
  std::unique_ptr<flann::KDTreeSingleIndex<flann::L2_Simple<double>>> index;
};

KdTree::KdTree(const double* xyz, const uint64_t* ids, size_t n) : impl_(new Impl), xyz_(xyz), ids_(ids), n_(n) {
  if (n == 0) return;
  impl_->data = flann::Matrix<double>(const_cast<double*>(xyz), n, 3);
  // reorder = false: the tree indexes the caller's array, no copy.
  impl_->index.reset(new flann::KDTreeSingleIndex<flann::L2_Simple<double>>(impl_->data,
                                                                            flann::KDTreeSingleIndexParams(12, false)));
  impl_->index->buildIndex();
}

KdTree::~KdTree() = default;

void KdTree::sortByDistanceThenId(std::vector<Neighbor>& v) const {
  // Recompute distances here so that they do not depend on FLANN's arithmetic.
  std::sort(v.begin(), v.end(), [this](const Neighbor& a, const Neighbor& b) {
    if (a.d2 != b.d2) return a.d2 < b.d2;
    return ids_ ? ids_[a.index] < ids_[b.index] : a.index < b.index;
  });
}

static inline double dist2(const double* q, const double* p) {
  const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
  return dx * dx + dy * dy + dz * dz;
}

void KdTree::radiusSquared(const double q[3], double r2, std::vector<Neighbor>& out) const {
  out.clear();
  if (n_ == 0) return;
  // A hair of slack for FLANN's own rounding; the exact test follows.
  CollectWithin collect(r2 * (1 + 1e-9) + 1e-300, out);
  impl_->index->findNeighbors(collect, q, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED, 0.0f, false));
  size_t w = 0;
  for (auto& nb : out) {
    nb.d2 = dist2(q, xyz_ + 3 * size_t(nb.index));
    if (nb.d2 <= r2) out[w++] = nb;
  }
  out.resize(w);
  sortByDistanceThenId(out);
}

void KdTree::radius(const double q[3], double r, std::vector<Neighbor>& out) const { radiusSquared(q, r * r, out); }

void KdTree::knn(const double q[3], size_t k, double rmax, std::vector<Neighbor>& out) const {
  out.clear();
  if (n_ == 0 || k == 0) return;
  const size_t want = std::min(k + 1, n_);
  thread_local std::vector<size_t> idx;
  thread_local std::vector<double> dst;
  idx.resize(want);
  dst.resize(want);
  flann::KNNSimpleResultSet<double> rs(want);
  impl_->index->findNeighbors(rs, q, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED, 0.0f, false));
  rs.copy(idx.data(), dst.data(), want, false);
  const size_t got = std::min(want, rs.size());
  for (size_t i = 0; i < got; ++i) out.push_back({dist2(q, xyz_ + 3 * idx[i]), uint32_t(idx[i])});
  sortByDistanceThenId(out);
  const double rmax2 = rmax * rmax;
  if (out.size() > k) {
    // All points closer than the (k+1)-th are in `out`. If the k-th and (k+1)-th distances
    // tie, which of the tied points FLANN kept is arbitrary: settle it by an exact radius query.
    if (!(out[k - 1].d2 < out[k].d2)) radiusSquared(q, std::min(out[k - 1].d2, rmax2), out);
    if (out.size() > k) out.resize(k);
  }
  while (!out.empty() && out.back().d2 > rmax2) out.pop_back();
}

}  // namespace mscale::spatial
