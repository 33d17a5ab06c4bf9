// Shared inputs of the benchmarks: synthetic scans generated once per process.
#pragma once
#include <cstdlib>
#include <string>

#include "mscale/core/point_set.h"
#include "mscale/synth/shapes.h"

namespace mscale::bench {

/// Folder for generated inputs: $MSCALE_BENCH_DIR or /tmp/mscale-bench.
inline std::string benchDir() {
  const char* d = std::getenv("MSCALE_BENCH_DIR");
  std::string dir = d ? d : "/tmp/mscale-bench";
  std::string cmd = "mkdir -p '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) std::abort();
  return dir;
}

/// A jittered, slightly noisy bumpy sphere of n points (the benchmark's default scan).
inline synth::ShapeParams benchShape(uint64_t n) {
  synth::ShapeParams p;
  p.shape = "bumpy-sphere";
  p.points = n;
  p.sampling = synth::Sampling::Jittered;
  p.noise = 0.0005;
  return p;
}

inline PointSet benchPoints(uint64_t n) {
  PointSet pts;
  const auto p = benchShape(n);
  pts.positions.resize(3 * n);
  pts.ids.resize(n);
  for (uint64_t i = 0; i < n; ++i) {
    const auto s = synth::sampleAt(p, i);
    for (int k = 0; k < 3; ++k) pts.positions[3 * i + size_t(k)] = s.p[k];
    pts.ids[i] = i;
  }
  return pts;
}

}  // namespace mscale::bench
