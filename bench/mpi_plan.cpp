// The plan of a distributed analyze of a synthetic 1-billion-point aerial survey, computed
// without running the work (issue 17): load balance, halo overhead, and the wall time projected
// from per-point costs measured on this machine.
//
//   mpi_plan --ranks 64 --threads 32 --memory 32G [--points 1e9]
//            [--scan-us S --spill-us S --compute-us S --write-us S --assemble-us S] [--json FILE]
//
// The survey: 10 km x 10 km of terrain (two scales of relief, 160 m in all), sampled at 10
// points per m^2, twice that where flight lines overlap (a 400 m strip every 2 km). Its points
// are never made: their counts go into the engine's fine occupancy directly, 8 x 8 samples of
// the surface per column of fine cells, and the engine's own planning runs on it (tile size
// from the memory budget, tiles from the occupancy, ranks from the tiles' estimated cost).
// The per-point costs (microseconds, one thread) come from a run here (bench/mpi_bench.sh
// measures them). The survey is a binary LAS, so each rank reads its own slice on one thread
// (a text input would be read by rank 0 alone: points x scan); each rank spills its share;
// pass 3 ends with the dearest rank's compute on its threads. Then every rank writes its share
// of the store (io::ChunkShare: write-us per point, its writer compressing up to 8 chunks at
// once, io::StoreWriter's chunks in flight, the rest of its pass taken as parallel too: an
// optimistic bound), and rank 0 copies the other ranks' compressed chunks into the one output,
// alone (assemble-us per point of theirs).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "mscale/engine/engine.h"
#include "mscale/engine/rank_plan.h"
#include "mscale/engine/tile_grid.h"
#include "mscale/multiscale/analyze.h"

using namespace mscale;

namespace {

double terrain(double x, double y) {
  return 60 * std::sin(x / 1500) * std::cos(y / 1100) + 20 * std::sin(x / 230 + y / 310);
}

double density(double x) {  // points per m^2
  return std::fmod(x, 2000.0) < 400 ? 20.0 : 10.0;
}

}  // namespace

int main(int argc, char** argv) {
  int ranks = 64;
  unsigned threads = 32;
  double points = 1e9, memory = 32.0 * (1ull << 30);
  double scanUs = 0, spillUs = 0, computeUs = 0, writeUs = 0, assembleUs = 0;
  const char* json = nullptr;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (a == "--ranks") ranks = int(v);
    else if (a == "--threads") threads = unsigned(v);
    else if (a == "--points") points = v;
    else if (a == "--memory") memory = v * (1ull << 30);  // GiB
    else if (a == "--scan-us") scanUs = v;
    else if (a == "--spill-us") spillUs = v;
    else if (a == "--compute-us") computeUs = v;
    else if (a == "--write-us") writeUs = v;
    else if (a == "--assemble-us") assembleUs = v;
    else if (a == "--json") json = argv[i + 1];
    else {
      std::fprintf(stderr, "mpi_plan: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const double side = 10000;
  Bounds3 bounds;
  {
    double lo[3] = {0, 0, 1e9}, hi[3] = {side, side, -1e9};
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 200; ++j) {
        const double z = terrain(side * i / 200, side * j / 200);
        lo[2] = std::min(lo[2], z), hi[2] = std::max(hi[2], z);
      }
    bounds.extend(lo), bounds.extend(hi);
  }
  // The mean spacing of the survey (the analyze scales are multiples of it): 1/sqrt(density).
  double meanDensity = 0;
  for (int i = 0; i < 1000; ++i) meanDensity += density(side * (i + 0.5) / 1000) / 1000;
  engine::ScanSummary summary;
  summary.points = uint64_t(points);
  summary.bounds = bounds;
  summary.spacing = 1 / std::sqrt(meanDensity * points / 1e9);
  multiscale::AnalyzeStage stage{multiscale::AnalyzeParams()};
  stage.configure(summary);
  const double halo = stage.needs().supportRadius;

  engine::OccupancyCounter occ(bounds);
  const int fine = 1 << engine::OccupancyCounter::kFineLevels;
  const double cell = occ.cellSize(), scale = points / (meanDensity * side * side);
  const int sub = 8;
  for (int i = 0; i < fine && cell * i < side; ++i)
    for (int j = 0; j < fine && cell * j < side; ++j)
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          const double x = occ.origin()[0] + cell * (i + (a + 0.5) / sub), y = occ.origin()[1] + cell * (j + (b + 0.5) / sub);
          if (x > side || y > side) continue;
          const double n = density(x) * scale * (cell / sub) * (cell / sub);
          const int k = int(std::floor((terrain(x, y) - occ.origin()[2]) / cell));
          occ.addToCell(uint32_t(i), uint32_t(j), uint32_t(std::max(0, k)), uint64_t(std::llround(n)));
        }
  const uint64_t tilePoints = engine::tilePointsFor(uint64_t(memory), threads, stage.recordBytes());
  const int cells = occ.chooseTileCells(tilePoints, std::max(1, int(std::ceil(halo / cell))));
  const engine::TileGrid grid = engine::TileGrid::cover(bounds, occ.origin(), cell * cells);
  const auto estimates = occ.estimateTiles(grid, cells, halo);
  const std::vector<int> owner = engine::assignTilesOfGrid(grid, estimates, ranks);
  const engine::PlanFigures f =
      engine::planFigures(estimates, owner, ranks, occ.estimateRankHalo(grid, cells, halo, owner, ranks));

  uint64_t maxOwned = 0;
  for (uint64_t o : f.owned) maxOwned = std::max(maxOwned, o);
  const double scanS = points / ranks * scanUs * 1e-6, spillS = points / ranks * spillUs * 1e-6;
  const double computeS = f.balance * points / ranks * computeUs * 1e-6 / threads;
  const double writeS = points / ranks * writeUs * 1e-6 / std::min(threads, 8u) +
                        points * (ranks - 1) / ranks * assembleUs * 1e-6;
  const double total = scanS + spillS + computeS + writeS;
  char text[2048];
  std::snprintf(text, sizeof text,
                "{\"survey\": \"10 km x 10 km terrain, %.3g points\", \"ranks\": %d, \"threads_per_rank\": %u, "
                "\"memory_gib\": %.0f, \"spacing\": %.4f, \"support\": %.4f, \"record_bytes\": %zu, \"tile_points\": %llu, "
                "\"tile_edge\": %.2f, \"tiles\": %llu, \"load_balance\": %.4f, \"halo_overhead\": %.4f, \"tile_halo_overhead\": %.4f, "
                "\"owned_max\": %llu, \"projected_seconds\": {\"scan\": %.0f, \"spill\": %.0f, \"compute\": %.0f, "
                "\"write_rank0\": %.0f, \"total\": %.0f}}",
                points, ranks, threads, memory / double(1ull << 30), summary.spacing, halo, stage.recordBytes(),
                (unsigned long long)tilePoints, grid.edge, (unsigned long long)f.tiles, f.balance, f.haloOverhead, f.tileHaloOverhead,
                (unsigned long long)maxOwned, scanS, spillS, computeS, writeS, total);
  std::printf("%s\n", text);
  if (json) {
    FILE* out = std::fopen(json, "w");
    if (!out || std::fprintf(out, "%s\n", text) < 0 || std::fclose(out) != 0) {
      std::fprintf(stderr, "mpi_plan: cannot write %s\n", json);
      return 1;
    }
  }
  return 0;
}
