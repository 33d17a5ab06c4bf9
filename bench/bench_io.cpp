// Reading binary PLY and LAS: MB/s through the streaming readers (chunks of 64k points).
#include <benchmark/benchmark.h>
#include <sys/stat.h>

#include <map>

#include "bench_common.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"

using namespace mscale;

namespace {
constexpr uint64_t kPoints = 2000000;

const std::string& input(const std::string& ext) {
  static std::map<std::string, std::string> made;
  auto it = made.find(ext);
  if (it != made.end()) return it->second;
  const std::string path = bench::benchDir() + "/io_" + std::to_string(kPoints) + "." + ext;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) synth::writeSynthetic(RunContext(), bench::benchShape(kPoints), path);
  return made[ext] = path;
}

void readAll(benchmark::State& state, const std::string& ext) {
  const std::string& path = input(ext);
  struct stat st;
  ::stat(path.c_str(), &st);
  PointSet chunk;
  for (auto _ : state) {
    auto r = io::openScan(path);
    uint64_t n = 0;
    while (size_t got = r->read(chunk, 1 << 16)) n += got;
    if (n != kPoints) state.SkipWithError("wrong point count");
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(st.st_size));
  state.counters["points_per_s"] = benchmark::Counter(double(kPoints), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ReadPlyBinary(benchmark::State& s) { readAll(s, "ply"); }
void BM_ReadLas(benchmark::State& s) { readAll(s, "las"); }
void BM_ReadPcdBinary(benchmark::State& s) { readAll(s, "pcd"); }

}  // namespace

BENCHMARK(BM_ReadPlyBinary)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_ReadLas)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_ReadPcdBinary)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
