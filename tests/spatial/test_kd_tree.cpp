// KdTree against a brute-force oracle, including exact ties; spacing on a known grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include <tbb/task_arena.h>

#include "mscale/spatial/kd_tree.h"
#include "mscale/spatial/radius_block.h"
#include "mscale/spatial/spacing.h"

using namespace mscale::spatial;

namespace {
std::vector<Neighbor> bruteForce(const std::vector<double>& xyz, const std::vector<uint64_t>& ids, const double* q,
                                 size_t k, double r) {
  std::vector<Neighbor> all;
  for (size_t i = 0; i < xyz.size() / 3; ++i) {
    const double dx = xyz[3 * i] - q[0], dy = xyz[3 * i + 1] - q[1], dz = xyz[3 * i + 2] - q[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 <= r * r) all.push_back({d2, uint32_t(i)});
  }
  std::sort(all.begin(), all.end(), [&](const Neighbor& a, const Neighbor& b) {
    return a.d2 != b.d2 ? a.d2 < b.d2 : ids[a.index] < ids[b.index];
  });
  if (all.size() > k) all.resize(k);
  return all;
}

void expectEqual(const std::vector<Neighbor>& a, const std::vector<Neighbor>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].index, b[i].index) << i;
    EXPECT_EQ(a[i].d2, b[i].d2) << i;
  }
}
}  // namespace

TEST(KdTree, KnnEqualsBruteForceOnAGridFullOfTies) {
  // A 12^3 grid: every query has many neighbours at exactly equal distances.
  std::vector<double> xyz;
  for (int z = 0; z < 12; ++z)
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) xyz.insert(xyz.end(), {x * 0.5, y * 0.5, z * 0.5});
  const size_t n = xyz.size() / 3;
  std::vector<uint64_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = (i * 7919) % n;  // ids unrelated to the array order
  KdTree tree(xyz.data(), ids.data(), n);
  std::vector<Neighbor> got;
  for (size_t qi = 0; qi < n; qi += 37)
    for (size_t k : {1u, 6u, 7u, 16u, 27u}) {
      tree.knn(&xyz[3 * qi], k, INFINITY, got);
      expectEqual(got, bruteForce(xyz, ids, &xyz[3 * qi], k, INFINITY));
      tree.knn(&xyz[3 * qi], k, 0.6, got);  // capped by a radius
      expectEqual(got, bruteForce(xyz, ids, &xyz[3 * qi], k, 0.6));
    }
}

TEST(KdTree, RadiusEqualsBruteForceOnRandomPoints) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> xyz(3 * 5000);
  for (double& v : xyz) v = u(rng);
  std::vector<uint64_t> ids(5000);
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  KdTree tree(xyz.data(), ids.data(), 5000);
  std::vector<Neighbor> got;
  for (int t = 0; t < 200; ++t) {
    const double q[3] = {u(rng), u(rng), u(rng)};
    tree.radius(q, 0.2, got);
    expectEqual(got, bruteForce(xyz, ids, q, SIZE_MAX, 0.2));
    tree.knn(q, 10, INFINITY, got);
    expectEqual(got, bruteForce(xyz, ids, q, 10, INFINITY));
  }
}

TEST(KdTree, ATreeBuiltInParallelIsTheSerialTreeAndAnswersAsBruteForce) {
  // 200k points: above 65536 the subtrees below the top are built in parallel and spliced.
  // A grid with duplicated points too, so that leaves of coincident points occur in subtrees.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const size_t n = 200000;
  std::vector<double> xyz(3 * n);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) xyz[3 * i + size_t(k)] = i % 5 == 0 ? std::floor(u(rng) * 8) / 8 : u(rng);
  std::vector<uint64_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = (i * 104729) % n;
  auto build = [&](int threads) {
    std::unique_ptr<KdTree> t;
    tbb::task_arena(threads).execute([&] { t = std::make_unique<KdTree>(xyz.data(), ids.data(), n); });
    return t;
  };
  // The serial top stops at 4 subtrees per thread: 4, 8 and 12 subtrees, one tree.
  const auto one = build(1), two = build(2), three = build(3);
  EXPECT_EQ(one->treeOrder(), two->treeOrder());
  EXPECT_EQ(one->treeOrder(), three->treeOrder());
  std::vector<Neighbor> got, again;
  for (int t = 0; t < 60; ++t) {
    const double q[3] = {u(rng), u(rng), u(rng)};
    two->knn(q, 16, INFINITY, got);
    expectEqual(got, bruteForce(xyz, ids, q, 16, INFINITY));
    two->radius(q, 0.03, got);
    expectEqual(got, bruteForce(xyz, ids, q, SIZE_MAX, 0.03));
    one->radius(q, 0.03, again);
    expectEqual(again, got);
  }
}

TEST(Spacing, SquareGridGivesItsStep) {
  // On a grid of step h the 6th neighbour is at h sqrt(2): spacing = sqrt(pi 2 h^2 / 6) = 1.0233 h.
  std::vector<double> xyz;
  const double h = 0.01;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) xyz.insert(xyz.end(), {x * h, y * h, 3.0});
  EXPECT_NEAR(spacingOfPoints(xyz.data(), xyz.size() / 3), std::sqrt(M_PI / 3) * h, 1e-9);
  // Streaming sampler with a small budget: every 4th point, rescaled by sqrt(1/4).
  SpacingSampler s(12000);
  for (size_t i = 0; i < xyz.size() / 3; i += 1000) s.add(&xyz[3 * i], std::min<size_t>(1000, xyz.size() / 3 - i));
  EXPECT_NEAR(s.spacing() / h, std::sqrt(M_PI / 3), 0.25);
}

TEST(Spacing, TheSampleOfSlicesIsTheSamplersBitForBit) {
  // Ranks that read slices of a scan gather the points whose index is a multiple of
  // samplerStride: the same sample, hence the same spacing, as one sampler over all points.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (const uint64_t n : {7ull, 1000ull, 4097ull, 25000ull}) {
    std::vector<double> xyz(3 * n);
    for (double& v : xyz) v = u(rng);
    SpacingSampler sampler(1000);
    for (uint64_t i = 0; i < n; i += 333) sampler.add(&xyz[3 * i], size_t(std::min<uint64_t>(333, n - i)));
    const uint64_t s = samplerStride(n, 1000);
    std::vector<double> sample;
    for (uint64_t i = 0; i < n; i += s) sample.insert(sample.end(), &xyz[3 * i], &xyz[3 * i + 3]);
    const double gathered = spacingOfPoints(sample.data(), sample.size() / 3, double(sample.size() / 3) / double(n));
    const double direct = sampler.spacing();
    EXPECT_EQ(std::memcmp(&gathered, &direct, sizeof direct), 0) << n << ": " << gathered << " vs " << direct;
  }
}

TEST(RadiusBlock, EveryQueryOfARunReturnsTheTreesRadiusSet) {
  // Points along a Morton-like run (a jittered line through a cloud) share one query.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> xyz;
  for (int i = 0; i < 20000; ++i) xyz.insert(xyz.end(), {u(rng), u(rng), 0.1 * u(rng)});
  std::vector<double> queries;
  for (int i = 0; i < 200; ++i) queries.insert(queries.end(), {-0.9 + 0.009 * i, 0.3 + 0.001 * u(rng), 0.0});
  KdTree tree(xyz.data(), nullptr, xyz.size() / 3);
  RadiusBlock block;
  std::vector<Neighbor> got, want;
  size_t runs = 0;
  for (size_t i = 0, runEnd = 0; i < 200; ++i) {
    if (i == runEnd) runEnd = block.gather(tree, xyz.data(), queries.data(), i, 200, 0.2, 0.02), ++runs;
    block.query(&queries[3 * i], got);
    for (auto& n : got) {
      for (int k = 0; k < 3; ++k) ASSERT_EQ(block.positions()[3 * n.index + size_t(k)], xyz[3 * block.candidates()[n.index] + size_t(k)]);
      n.index = block.candidates()[n.index];
    }
    tree.radiusUnsorted(&queries[3 * i], 0.2, want);
    auto byIndex = [](const Neighbor& a, const Neighbor& b) { return a.index < b.index; };
    std::sort(got.begin(), got.end(), byIndex);
    std::sort(want.begin(), want.end(), byIndex);
    expectEqual(got, want);
  }
  EXPECT_GT(runs, 50u);  // runs of at most 0.02 along a 1.8 line: about 90
  EXPECT_LT(runs, 200u);
}
