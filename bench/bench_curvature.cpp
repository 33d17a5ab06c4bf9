// Curvature of a real mesh (igea, 268k triangles): mscale's integral invariants at the seed's
// two radii (0.03 and 0.1 of the unit box) on 1 and 2 threads, against PCL's
// PrincipalCurvaturesEstimation (normals by NormalEstimationOMP, both with the same absolute
// radius, on the same vertices) in the same binary. The mesh: $MSCALE_BENCH_MESH or the shared
// data's igea_tristrips.ply.
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/principal_curvatures.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cstdlib>

#include "mscale/io/scan_reader.h"
#include "mscale/volume/curvature.h"

using namespace mscale;

namespace {
const PointSet& mesh() {
  static const PointSet p = [] {
    const char* path = std::getenv("MSCALE_BENCH_MESH");
    return io::readScan(path ? path : MSCALE_DATA_DIR "/meshes/igea_tristrips.ply");
  }();
  return p;
}

double unitScale() {
  const Bounds3 b = mesh().bounds();
  return std::max({b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]}) / 2;
}

const double kRadii[2] = {0.03, 0.1};

void BM_MscaleIntegralInvariants(benchmark::State& state) {
  const RunContext context(unsigned(state.range(1)));
  volume::CurvatureOptions o;
  o.radii = {kRadii[state.range(0)]};
  for (auto _ : state) {
    auto f = volume::integralInvariantCurvature(context, mesh(), "bench", o);
    benchmark::DoNotOptimize(f.estimates.data());
  }
  state.counters["vertices_per_s"] =
      benchmark::Counter(double(mesh().size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PclPrincipalCurvatures(benchmark::State& state) {
  const double r = kRadii[state.range(0)] * unitScale();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(mesh().size());
  for (size_t i = 0; i < mesh().size(); ++i)
    (*cloud)[i] = pcl::PointXYZ(float(mesh().positions[3 * i]), float(mesh().positions[3 * i + 1]),
                                float(mesh().positions[3 * i + 2]));
  for (auto _ : state) {
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(2);
    ne.setInputCloud(cloud);
    ne.setSearchMethod(tree);
    ne.setRadiusSearch(r);
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    ne.compute(*normals);
    pcl::PrincipalCurvaturesEstimation<pcl::PointXYZ, pcl::Normal, pcl::PrincipalCurvatures> pc;
    pc.setInputCloud(cloud);
    pc.setInputNormals(normals);
    pc.setSearchMethod(tree);
    pc.setRadiusSearch(r);
    pcl::PointCloud<pcl::PrincipalCurvatures> out;
    pc.compute(out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["vertices_per_s"] =
      benchmark::Counter(double(mesh().size()), benchmark::Counter::kIsIterationInvariantRate);
}
}  // namespace

BENCHMARK(BM_MscaleIntegralInvariants)->Args({0, 1})->Args({0, 2})->Args({1, 1})->Args({1, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_PclPrincipalCurvatures)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_MAIN();
