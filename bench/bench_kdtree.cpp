// mscale's k-d tree against the two trees of the user's package list (issue 18): FLANN's
// KDTreeSingleIndex (as PCL's KdTreeFLANN calls it, one query at a time) and nanoflann's
// KDTreeSingleIndexAdaptor (leaves of 10 points; mscale's hold 12), on one thread (mscale's build
// on two as well), over the same 1M points
// (the benchmarks' jittered bumpy sphere), in one run:
//   - build;
//   - k-NN, k = 16, every 10th point as the query, neighbours sorted by distance;
//   - radius, r = 2.5 x the spacing (about 20 neighbours), sorted by distance.
// The counter `neighbours` is the sum over the queries: equal between the trees (radius ties
// at exactly r aside), so that the three answer the same question.
#include <benchmark/benchmark.h>
#include <flann/flann.hpp>
#include <nanoflann.hpp>
#include <tbb/task_arena.h>

#include <cmath>
#include <memory>

#include "bench_common.h"
#include "mscale/spatial/kd_tree.h"

using namespace mscale;

namespace {

constexpr uint64_t kPoints = 1000000;
constexpr size_t kK = 16, kQueryStride = 10;

const PointSet& cloud() {
  static const PointSet p = bench::benchPoints(kPoints);
  return p;
}
double searchRadius() { return 2.5 * std::sqrt(4 * M_PI / double(kPoints)); }  // unit sphere

struct NanoCloud {
  const std::vector<double>* xyz;
  size_t kdtree_get_point_count() const { return xyz->size() / 3; }
  double kdtree_get_pt(size_t i, size_t k) const { return (*xyz)[3 * i + k]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using NanoTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, NanoCloud>, NanoCloud, 3, size_t>;

std::unique_ptr<flann::Index<flann::L2_Simple<double>>> flannTree() {
  auto& p = const_cast<PointSet&>(cloud());
  auto t = std::make_unique<flann::Index<flann::L2_Simple<double>>>(flann::Matrix<double>(p.positions.data(), p.size(), 3),
                                                                     flann::KDTreeSingleIndexParams(10));
  t->buildIndex();
  return t;
}

/// mscale builds the subtrees below the top of its tree in parallel: on one thread as the
/// peers, and on two.
void BM_Build_mscale(benchmark::State& st) {
  tbb::task_arena arena(int(st.range(0)));
  for (auto _ : st)
    arena.execute([] { benchmark::DoNotOptimize(spatial::KdTree(cloud().positions.data(), nullptr, cloud().size()).size()); });
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(kPoints));
}
void BM_Build_flann(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(flannTree()->size());
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(kPoints));
}
void BM_Build_nanoflann(benchmark::State& st) {
  NanoCloud c{&cloud().positions};
  for (auto _ : st) {
    NanoTree t(3, c, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    t.buildIndex();
    benchmark::DoNotOptimize(t.vAcc.size());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(kPoints));
}

template <class Query>
void runQueries(benchmark::State& st, const Query& query) {
  const auto& xyz = cloud().positions;
  size_t neighbours = 0, queries = 0;
  for (auto _ : st) {
    neighbours = 0, queries = 0;
    for (size_t i = 0; i < kPoints; i += kQueryStride, ++queries) neighbours += query(&xyz[3 * i]);
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * int64_t(queries));
  st.counters["neighbours"] = double(neighbours);
}

void BM_Knn16_mscale(benchmark::State& st) {
  const spatial::KdTree t(cloud().positions.data(), nullptr, cloud().size());
  std::vector<spatial::Neighbor> out;
  runQueries(st, [&](const double* q) { return t.knn(q, kK, INFINITY, out), out.size(); });
}
void BM_Knn16_flann(benchmark::State& st) {
  const auto t = flannTree();
  std::vector<size_t> idx(kK);
  std::vector<double> d(kK);
  flann::Matrix<size_t> mi(idx.data(), 1, kK);
  flann::Matrix<double> md(d.data(), 1, kK);
  const flann::SearchParams params(-1, 0.0f, true);
  runQueries(st, [&](const double* q) {
    return size_t(t->knnSearch(flann::Matrix<double>(const_cast<double*>(q), 1, 3), mi, md, kK, params));
  });
}
void BM_Knn16_nanoflann(benchmark::State& st) {
  NanoCloud c{&cloud().positions};
  NanoTree t(3, c, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  t.buildIndex();
  std::vector<size_t> idx(kK);
  std::vector<double> d(kK);
  runQueries(st, [&](const double* q) { return size_t(t.knnSearch(q, kK, idx.data(), d.data())); });
}

void BM_Radius_mscale(benchmark::State& st) {
  const spatial::KdTree t(cloud().positions.data(), nullptr, cloud().size());
  std::vector<spatial::Neighbor> out;
  const double r = searchRadius();
  runQueries(st, [&](const double* q) { return t.radius(q, r, out), out.size(); });
}
void BM_Radius_flann(benchmark::State& st) {
  const auto t = flannTree();
  std::vector<std::vector<size_t>> idx;
  std::vector<std::vector<double>> d;
  flann::SearchParams params(-1, 0.0f, true);
  params.max_neighbors = -1;
  const double r2 = searchRadius() * searchRadius();  // FLANN takes the squared radius
  runQueries(st, [&](const double* q) {
    return size_t(t->radiusSearch(flann::Matrix<double>(const_cast<double*>(q), 1, 3), idx, d, float(r2), params));
  });
}
void BM_Radius_nanoflann(benchmark::State& st) {
  NanoCloud c{&cloud().positions};
  NanoTree t(3, c, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  t.buildIndex();
  std::vector<std::pair<size_t, double>> out;
  const double r2 = searchRadius() * searchRadius();  // nanoflann's L2 adaptor: squared too
  nanoflann::SearchParams params;
  params.sorted = true;
  runQueries(st, [&](const double* q) { return size_t(t.radiusSearch(q, r2, out, params)); });
}

}  // namespace

BENCHMARK(BM_Build_mscale)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Build_flann)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Build_nanoflann)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Knn16_mscale)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Knn16_flann)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Knn16_nanoflann)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Radius_mscale)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Radius_flann)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Radius_nanoflann)->Unit(benchmark::kMillisecond);
int main(int argc, char** argv) {
  (void)cloud();  // the points are made before any timing
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
