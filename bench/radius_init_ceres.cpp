// The circle-packing radii of seed 000 Eq. 8 under mscale's bounds (issue 18: Ceres is on the
// user's package list): least squares of gamma_i + gamma_j = l_ij, hi_i / 20 <= gamma_i <= hi_i,
// hi_i = min_j l_ij / sqrt 2. mscale solves it by projected Gauss-Seidel
// (ricci::initialMetric); here Ceres solves the same problem with the same bounds (one residual
// per edge, a 1-vector per vertex, sparse normal Cholesky, one thread), side by side: time,
// objective, and the largest difference of the radii relative to their upper bound.
// Usage: radius_init_ceres MESH... Prints CSV rows name,value,unit.
#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "mscale/ricci/circle_packing.h"

using namespace mscale;

namespace {

struct EdgeResidual {
  double l;
  template <class T>
  bool operator()(const T* gi, const T* gj, T* r) const {
    r[0] = gi[0] + gj[0] - T(l);
    return true;
  }
};

double objective(const mesh::SurfaceMesh& m, const std::vector<double>& l, const std::vector<double>& g) {
  double s = 0;
  for (size_t e = 0; e < m.edgeCount(); ++e) {
    const double r = g[m.edge(e)[0]] + g[m.edge(e)[1]] - l[e];
    s += r * r;
  }
  return 0.5 * s;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: radius_init_ceres MESH...\n");
    return 2;
  }
  for (int a = 1; a < argc; ++a) {
    const PointSet p = io::readScan(argv[a]);
    const mesh::SurfaceMesh m(p.size(), p.faces, argv[a], mesh::SurfaceMesh::Isolated::Ignore);
    const auto l = mesh::edgeLengths(m, p.positions);
    std::string name = argv[a];
    name = name.substr(name.find_last_of('/') + 1);
    name = name.substr(0, name.find('.'));

    auto t0 = std::chrono::steady_clock::now();
    const ricci::CirclePackingMetric metric = ricci::initialMetric(m, l);
    const double ours = secondsSince(t0);

    const size_t V = m.vertexCount();
    std::vector<double> hi(V, std::numeric_limits<double>::infinity()), g(V, 0.0), sum(V, 0.0);
    std::vector<size_t> degree(V, 0);
    for (size_t e = 0; e < m.edgeCount(); ++e)
      for (uint32_t v : m.edge(e)) hi[v] = std::min(hi[v], l[e] / std::sqrt(2.0)), sum[v] += l[e], ++degree[v];
    // Ceres starts where mscale starts: l-bar / 2, clamped into the box.
    for (size_t v = 0; v < V; ++v)
      g[v] = degree[v] ? std::clamp(sum[v] / (2 * double(degree[v])), hi[v] / 20, hi[v]) : metric.gamma[v];
    t0 = std::chrono::steady_clock::now();
    ceres::Problem problem;
    for (size_t e = 0; e < m.edgeCount(); ++e)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeResidual, 1, 1, 1>(new EdgeResidual{l[e]}), nullptr,
                               &g[m.edge(e)[0]], &g[m.edge(e)[1]]);
    for (size_t v = 0; v < V; ++v)
      if (degree[v]) problem.SetParameterLowerBound(&g[v], 0, hi[v] / 20), problem.SetParameterUpperBound(&g[v], 0, hi[v]);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.num_threads = 1;
    options.max_num_iterations = 200;
    options.function_tolerance = options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-14;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    const double theirs = secondsSince(t0);

    double gap = 0;
    for (size_t v = 0; v < V; ++v)
      if (degree[v]) gap = std::max(gap, std::fabs(g[v] - metric.gamma[v]) / hi[v]);
    std::printf("radius_init_%s_mscale_seconds,%.4g,s\n", name.c_str(), ours);
    std::printf("radius_init_%s_mscale_sweeps,%zu,count\n", name.c_str(), metric.sweeps);
    std::printf("radius_init_%s_ceres_seconds,%.4g,s\n", name.c_str(), theirs);
    std::printf("radius_init_%s_ceres_iterations,%zu,count\n", name.c_str(), summary.iterations.size());
    std::printf("radius_init_%s_objective_mscale,%.10g,length^2\n", name.c_str(), objective(m, l, metric.gamma));
    std::printf("radius_init_%s_objective_ceres,%.10g,length^2\n", name.c_str(), objective(m, l, g));
    std::printf("radius_init_%s_max_radius_gap,%.3g,of the upper bound\n", name.c_str(), gap);
  }
  return 0;
}
