#include "mscale/spatial/kd_tree.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "mscale/core/huge_pages.h"

namespace mscale::spatial {

KdTree::KdTree(const double* xyz, const uint64_t* ids, size_t n) : n_(n), ids_(ids) {
  if (n == 0) return;
  // Not a vector: every slot is written below, and zeroing 32 MB first cost its page faults.
  std::unique_ptr<BuildPoint[]> pts(new BuildPoint[n]);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 14), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) pts[i] = {{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}, uint32_t(i)};
  });
  nodes_.reserve(4 * (n / kLeafSize + 1));
  nodes_.resize(1);
  // The top of the tree level by level, down to about 4 subtrees per thread: the nodes of a
  // level split their own ranges of points side by side (the root's alone). Then the subtrees
  // in parallel, each into its own nodes, spliced in afterwards. Every range is split by the
  // same nth_element over the same points as in a serial depth-first build, so the points'
  // order is that build's whatever the threads, and the searches (which never depend on where a
  // node is stored) are too.
  constexpr size_t kParallelPoints = 1 << 16;
  std::vector<Subtree> cut;
  const size_t subtrees = 4 * size_t(std::max(1, tbb::this_task_arena::max_concurrency()));
  const uint32_t cutPoints = n >= kParallelPoints ? uint32_t(std::max<size_t>(kLeafSize + 1, n / subtrees)) : 0;
  std::vector<Subtree> level;
  if (cutPoints) level.push_back({0, 0, uint32_t(n)});
  else build(nodes_, 0, 0, uint32_t(n), pts.get());
  while (!level.empty()) {
    std::vector<Split> splits(level.size());
    tbb::parallel_for(size_t(0), level.size(), [&](size_t i) {
      const Subtree& t = level[i];
      if (t.end - t.begin > cutPoints) splits[i] = splitRange(t.begin, t.end, pts.get());
    });
    std::vector<Subtree> next;
    for (size_t i = 0; i < level.size(); ++i) {
      const Subtree& t = level[i];
      if (t.end - t.begin <= cutPoints) {
        cut.push_back(t);
      } else if (splits[i].leaf) {
        nodes_[t.slot] = {0.0, t.begin, t.end - t.begin, 0};
      } else {
        const uint32_t left = uint32_t(nodes_.size());
        nodes_.resize(left + 2);
        nodes_[t.slot] = {splits[i].value, left, 0, splits[i].axis};
        next.push_back({left, t.begin, splits[i].mid});
        next.push_back({left + 1, splits[i].mid, t.end});
      }
    }
    level.swap(next);
  }
  std::vector<std::vector<Node>> sub(cut.size());
  tbb::parallel_for(size_t(0), cut.size(), [&](size_t i) {
    sub[i].reserve(4 * ((cut[i].end - cut[i].begin) / kLeafSize + 1));
    sub[i].resize(1);
    build(sub[i], 0, cut[i].begin, cut[i].end, pts.get());
  });
  for (size_t i = 0; i < cut.size(); ++i) {
    // Local node j > 0 goes to base + j - 1, the local root to the slot left for it.
    const uint32_t base = uint32_t(nodes_.size());
    auto place = [&](Node nd) {
      if (!nd.count) nd.first = base + nd.first - 1;
      return nd;
    };
    nodes_[cut[i].slot] = place(sub[i][0]);
    for (size_t j = 1; j < sub[i].size(); ++j) nodes_.push_back(place(sub[i][j]));
  }
  resizeInParallel(perm_, n);
  resizeInParallel(xyz_, 3 * n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1 << 14), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      perm_[i] = pts[i].index;
      std::copy_n(pts[i].p, 3, &xyz_[3 * i]);
    }
  });
}

KdTree::Split KdTree::splitRange(uint32_t begin, uint32_t end, BuildPoint* pts) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (uint32_t i = begin; i < end; ++i)
    for (int k = 0; k < 3; ++k) {
      const double v = pts[i].p[k];
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  uint32_t axis = 0;
  for (uint32_t k = 1; k < 3; ++k)
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  if (!(hi[axis] > lo[axis])) return {true, 0, 0, 0.0};  // all points coincide: one leaf, however large
  const uint32_t mid = begin + (end - begin) / 2;
  // The same comparisons at the same positions as a permutation sorted by coordinate: the
  // tree is the one an index-based build makes.
  std::nth_element(pts + begin, pts + mid, pts + end,
                   [axis](const BuildPoint& a, const BuildPoint& b) { return a.p[axis] < b.p[axis]; });
  // Left child: coordinates <= split; right child: >= split.
  return {false, axis, mid, pts[mid].p[axis]};
}

void KdTree::build(std::vector<Node>& nodes, uint32_t node, uint32_t begin, uint32_t end, BuildPoint* pts) {
  if (end - begin <= kLeafSize) {
    nodes[node] = {0.0, begin, end - begin, 0};
    return;
  }
  const Split s = splitRange(begin, end, pts);
  if (s.leaf) {
    nodes[node] = {0.0, begin, end - begin, 0};
    return;
  }
  const uint32_t left = uint32_t(nodes.size());
  nodes.resize(left + 2);
  nodes[node] = {s.value, left, 0, s.axis};
  build(nodes, left, begin, s.mid, pts);
  build(nodes, left + 1, s.mid, end, pts);
}

/// Depth-first, near child first. `cellDist` is the squared distance from q to the node's
/// cell, kept incrementally through the per-axis offsets `off` (Arya and Mount); a far cell
/// is entered when that distance is <= the bound, so that points tying with the current
/// worst are still seen and ties are settled by id.
template <class Visit>
void KdTree::descend(uint32_t node, const double* q, double cellDist, double off[3], Visit& visit,
                     const double& bound) const {
  const Node& nd = nodes_[node];
  if (nd.count) {
    visit(nd.first, nd.first + nd.count);
    return;
  }
  const double diff = q[nd.axis] - nd.split;
  const uint32_t nearChild = diff < 0 ? nd.first : nd.first + 1;
  const uint32_t farChild = diff < 0 ? nd.first + 1 : nd.first;
  descend(nearChild, q, cellDist, off, visit, bound);
  const double old = off[nd.axis];
  const double farDist = cellDist - old * old + diff * diff;
  if (farDist <= bound) {
    off[nd.axis] = diff;
    descend(farChild, q, farDist, off, visit, bound);
    off[nd.axis] = old;
  }
}

void KdTree::knn(const double q[3], size_t k, double rmax, std::vector<Neighbor>& out) const {
  out.clear();
  if (n_ == 0 || k == 0) return;
  double bound = rmax * rmax;
  auto visit = [&](uint32_t b, uint32_t e) {
    for (uint32_t j = b; j < e; ++j) {
      const double* p = &xyz_[3 * size_t(j)];
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 > bound) continue;
      const uint32_t idx = perm_[j];
      if (out.size() == k) {
        if (!before(d2, idx, out.back().d2, out.back().index)) continue;
        out.pop_back();
      }
      // Insertion into the sorted list of at most k. The new entry is written once, field by
      // field, where it lands (a whole-entry push_back first cost a failed store-to-load
      // forwarding per insertion, 11% of the search).
      size_t at = out.size();
      out.emplace_back();
      Neighbor* o = out.data();
      while (at > 0 && before(d2, idx, o[at - 1].d2, o[at - 1].index)) {
        o[at] = o[at - 1];
        --at;
      }
      o[at].d2 = d2;
      o[at].index = idx;
      if (out.size() == k) bound = out.back().d2;
    }
  };
  double off[3] = {0, 0, 0};
  descend(0, q, 0.0, off, visit, bound);
}

void KdTree::radius(const double q[3], double r, std::vector<Neighbor>& out) const {
  radiusUnsorted(q, r, out);
  std::sort(out.begin(), out.end(),
            [this](const Neighbor& a, const Neighbor& b) { return before(a.d2, a.index, b.d2, b.index); });
}

void KdTree::radiusUnsorted(const double q[3], double r, std::vector<Neighbor>& out) const {
  out.clear();
  if (n_ == 0) return;
  const double bound = r * r;
  // Branch-free: a leaf's points are all written past the end, the end advancing only for
  // hits. push_back built each entry on the stack and reloaded it whole, a failed
  // store-to-load forwarding per neighbour (half the query's time).
  auto visit = [&](uint32_t b, uint32_t e) {
    size_t n = out.size();
    out.resize(n + (e - b));
    Neighbor* o = out.data();
    for (uint32_t j = b; j < e; ++j) {
      const double* p = &xyz_[3 * size_t(j)];
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      o[n].d2 = d2;
      o[n].index = perm_[j];
      n += d2 <= bound ? 1 : 0;
    }
    out.resize(n);
  };
  double off[3] = {0, 0, 0};
  descend(0, q, 0.0, off, visit, bound);
}

}  // namespace mscale::spatial
