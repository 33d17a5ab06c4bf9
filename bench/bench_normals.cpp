// Normals for 1M points, k = 16: mscale (PCA, in core, 1 and 2 threads) against PCL
// NormalEstimationOMP with the same k on the same points (float copy, as PCL needs).
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "bench_common.h"
#include "mscale/fit/normals.h"
#include "mscale/spatial/spacing.h"

using namespace mscale;

namespace {
constexpr uint64_t kPoints = 1000000;

const PointSet& points() {
  static const PointSet p = bench::benchPoints(kPoints);
  return p;
}

double spacing() {
  static const double s = spatial::spacingOfPoints(points().positions.data(), points().size());
  return s;
}

void mscaleNormals(benchmark::State& state, bool orient) {
  const RunContext context(unsigned(state.range(0)));
  fit::NormalParams p;
  p.k = 16;
  p.cellSpacings = orient ? 4 : 0;  // 0: PCA only, like PCL (which flips toward a viewpoint)
  const Bounds3 b = points().bounds();
  for (auto _ : state) {
    auto r = fit::estimateNormals(context, points(), p, spacing(), b);
    benchmark::DoNotOptimize(r.normals.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations() * kPoints));
  state.counters["points_per_s"] = benchmark::Counter(double(kPoints), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_MscaleNormalsPca(benchmark::State& s) { mscaleNormals(s, false); }
void BM_MscaleNormalsPcaMstOriented(benchmark::State& s) { mscaleNormals(s, true); }

void BM_PclNormalEstimationOMP(benchmark::State& state) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(kPoints);
  for (size_t i = 0; i < kPoints; ++i)
    (*cloud)[i] = pcl::PointXYZ(float(points().positions[3 * i]), float(points().positions[3 * i + 1]),
                                float(points().positions[3 * i + 2]));
  for (auto _ : state) {
    // The tree build is part of the job, as it is for mscale.
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(unsigned(state.range(0)));
    ne.setInputCloud(cloud);
    ne.setSearchMethod(tree);
    ne.setKSearch(16);
    pcl::PointCloud<pcl::Normal> out;
    ne.compute(out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations() * kPoints));
  state.counters["points_per_s"] = benchmark::Counter(double(kPoints), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_MscaleNormalsPca)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_PclNormalEstimationOMP)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_MscaleNormalsPcaMstOriented)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
