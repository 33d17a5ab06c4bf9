// Equalizer editing (seed 002 §5): one gain change on a 1.2M-point, 30-level decomposition
// (goal: <= 10 ms on 2 cores; the seed reports 76 ms), and the scale clustering of a region.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>

#include "mscale/multiscale/equalizer.h"
#include "mscale/multiscale/scale_clusters.h"

using namespace mscale;

namespace {
constexpr size_t kPoints = 1200000, kLevels = 30;

const multiscale::Equalizer& equalizer() {
  static const multiscale::Equalizer eq = [] {
    std::vector<double> input(3 * kPoints);
    std::vector<float> disp(kPoints * kLevels * 3);
    for (size_t i = 0; i < input.size(); ++i) input[i] = std::sin(0.001 * double(i));
    for (size_t i = 0; i < disp.size(); ++i) disp[i] = float(1e-3 * std::cos(0.37 * double(i)));
    // Four bands, as `mscale scales` finds k = 3 on the golf ball.
    return multiscale::Equalizer(std::move(input), disp, kLevels, {{0, 2}, {3, 15}, {16, 25}, {26, 29}});
  }();
  return eq;
}

void BM_EqualizerGainChange(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const auto& eq = equalizer();
  std::vector<double> out(3 * kPoints);
  double g = 0;
  for (auto _ : state) {
    g += 0.01;  // a slider move
    eq.apply({1.0, 1.0 + g, 0.5, 0.0}, nullptr, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["updates_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

/// Eq. 6 over a region of state.range(0) points of a 1.2M x 30 pertinence table in memory, then
/// the clustering: what `mscale scales` computes once the file is read.
void BM_RegionScales(benchmark::State& state) {
  static const std::vector<float> beta = [] {
    std::vector<float> b(kPoints * kLevels);
    for (size_t i = 0; i < b.size(); ++i) b[i] = float(std::max(0.0, std::sin(0.77 * double(i))));
    return b;
  }();
  std::vector<double> t(kLevels);
  for (size_t l = 0; l < kLevels; ++l) t[l] = 0.3 * std::pow(0.01 / 0.3, double(l) / 29.0);
  const size_t members = size_t(state.range(0)), stride = kPoints / members;
  for (auto _ : state) {
    std::vector<double> sum(kLevels, 0.0);
    for (size_t m = 0; m < members; ++m) {
      const float* b = &beta[m * stride * kLevels];
      for (size_t l = 0; l < kLevels; ++l) sum[l] += double(b[l]);
    }
    benchmark::DoNotOptimize(multiscale::findPertinentScales(t, sum).k);
  }
}

void BM_ScaleClustering30Levels(benchmark::State& state) {
  std::vector<double> t(kLevels), beta(kLevels);
  for (size_t l = 0; l < kLevels; ++l) {
    t[l] = 0.3 * std::pow(0.01 / 0.3, double(l) / 29.0);
    beta[l] = 1 + std::sin(0.9 * double(l)) + (l % 7 == 0 ? 5 : 0);
  }
  for (auto _ : state) benchmark::DoNotOptimize(multiscale::findPertinentScales(t, beta).k);
}
}  // namespace

BENCHMARK(BM_EqualizerGainChange)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_ScaleClustering30Levels)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegionScales)->Arg(10000)->Arg(450000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
