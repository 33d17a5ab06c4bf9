// GLS and APSS: the one-pass scale sweep against L separate fits (30 scales), and a one-scale
// APSS projection against PCL MovingLeastSquares (polynomial order 2, same radius, same points).
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "bench_common.h"
#include "mscale/fit/gls.h"
#include "mscale/multiscale/projection.h"
#include "mscale/spatial/kd_tree.h"
#include "mscale/spatial/spacing.h"

using namespace mscale;

namespace {
constexpr uint64_t kPoints = 1000000;
constexpr size_t kQueries = 20000;
constexpr size_t kStride = kPoints / kQueries;  // queries spread over the whole cloud

struct Cloud {
  std::vector<double> xyz;
  std::vector<float> n;
  std::vector<double> unitN;  // fit::unitNormals(n), what the projection reads
  double spacing = 0;
  std::unique_ptr<spatial::KdTree> tree;
};

const Cloud& cloud() {
  static const Cloud c = [] {
    Cloud c;
    const auto p = bench::benchShape(kPoints);
    c.xyz.resize(3 * kPoints);
    c.n.resize(3 * kPoints);
    for (uint64_t i = 0; i < kPoints; ++i) {
      const auto s = synth::sampleAt(p, i);
      for (int k = 0; k < 3; ++k) c.xyz[3 * i + size_t(k)] = s.p[k], c.n[3 * i + size_t(k)] = s.n[k];
    }
    c.spacing = spatial::spacingOfPoints(c.xyz.data(), kPoints);
    // Points in tree (leaf) order, as the engine's Morton-sorted tiles are: neighbours are
    // close in memory. The synthetic order is random, which would measure cache misses.
    {
      spatial::KdTree t(c.xyz.data(), nullptr, kPoints);
      std::vector<double> xyz(3 * kPoints);
      std::vector<float> n(3 * kPoints);
      for (size_t j = 0; j < kPoints; ++j)
        for (int k = 0; k < 3; ++k) {
          xyz[3 * j + size_t(k)] = c.xyz[3 * size_t(t.treeOrder()[j]) + size_t(k)];
          n[3 * j + size_t(k)] = c.n[3 * size_t(t.treeOrder()[j]) + size_t(k)];
        }
      c.xyz.swap(xyz);
      c.n.swap(n);
    }
    c.tree = std::make_unique<spatial::KdTree>(c.xyz.data(), nullptr, kPoints);
    c.unitN = fit::unitNormals(c.n.data(), kPoints);
    return c;
  }();
  return c;
}

std::vector<double> scales() { return fit::logScales(2 * cloud().spacing, 30 * cloud().spacing, 30); }

void BM_GlsSweep30Scales(benchmark::State& state) {
  const Cloud& c = cloud();
  const fit::ScaleSweep sweep(scales());
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  std::vector<spatial::Neighbor> nb;
  std::vector<fit::GlsSample> out;
  double neighbours = 0;
  for (auto _ : state)
    for (size_t i = 0; i < kQueries; ++i) {
      c.tree->radiusUnsorted(&c.xyz[3 * i * kStride], sweep.scales()[0], nb);
      sweep.compute(c.xyz.data(), c.n.data(), &c.xyz[3 * i * kStride], nb, out);
      neighbours += double(nb.size());
      benchmark::DoNotOptimize(out.data());
    }
  state.counters["points_per_s"] = benchmark::Counter(double(kQueries), benchmark::Counter::kIsIterationInvariantRate);
  // The cost per neighbour of the coarsest scale (query, ring sort, sums, 30 fits).
  state.counters["neighbours_per_point"] = neighbours / double(kQueries) / double(state.iterations());
  state.counters["neighbours_per_s"] = benchmark::Counter(neighbours, benchmark::Counter::kIsRate);
}

void BM_GlsSeparateFits30Scales(benchmark::State& state) {
  const Cloud& c = cloud();
  const auto t = scales();
  std::vector<spatial::Neighbor> nb;
  double neighbours = 0;
  for (auto _ : state)
    for (size_t i = 0; i < kQueries; ++i)
      for (double tl : t) {  // one query and one fit (with derivatives) per scale
        c.tree->radiusUnsorted(&c.xyz[3 * i * kStride], tl, nb);
        auto g = fit::glsFit(c.xyz.data(), c.n.data(), &c.xyz[3 * i * kStride], nb, tl);
        neighbours += double(nb.size());
        benchmark::DoNotOptimize(g.nu);
      }
  state.counters["points_per_s"] = benchmark::Counter(double(kQueries), benchmark::Counter::kIsIterationInvariantRate);
  // Every scale's neighbours: what 30 separate fits visit.
  state.counters["neighbours_per_point"] = neighbours / double(kQueries) / double(state.iterations());
  state.counters["neighbours_per_s"] = benchmark::Counter(neighbours, benchmark::Counter::kIsRate);
}

double projectionRadius() { return 6 * cloud().spacing; }

void BM_MscaleApssProjection(benchmark::State& state) {
  const Cloud& c = cloud();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  multiscale::ProjectionParams p;
  std::vector<double> out(3 * kQueries);
  for (auto _ : state)
    tbb::parallel_for(size_t(0), kQueries, [&](size_t i) {
      multiscale::projectOntoSurface(*c.tree, c.xyz.data(), c.unitN.data(), &c.xyz[3 * i * kStride], projectionRadius(), p, &out[3 * i]);
    });
  state.counters["points_per_s"] = benchmark::Counter(double(kQueries), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PclMovingLeastSquares(benchmark::State& state) {
  const Cloud& c = cloud();
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
  pc->resize(kPoints);
  for (size_t i = 0; i < kPoints; ++i)
    (*pc)[i] = pcl::PointXYZ(float(c.xyz[3 * i]), float(c.xyz[3 * i + 1]), float(c.xyz[3 * i + 2]));
  pcl::IndicesPtr idx(new pcl::Indices(kQueries));
  for (size_t i = 0; i < kQueries; ++i) (*idx)[i] = int(i * kStride);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(pc);  // built once, outside the timing, as mscale's tree is
  for (auto _ : state) {
    pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointXYZ> mls;
    mls.setInputCloud(pc);
    mls.setIndices(idx);
    mls.setSearchMethod(tree);
    mls.setPolynomialOrder(2);
    mls.setSearchRadius(projectionRadius());
    mls.setNumberOfThreads(unsigned(state.range(0)));
    pcl::PointCloud<pcl::PointXYZ> out;
    mls.process(out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points_per_s"] = benchmark::Counter(double(kQueries), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_GlsSweep30Scales)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_GlsSeparateFits30Scales)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_MscaleApssProjection)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_PclMovingLeastSquares)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK_MAIN();
