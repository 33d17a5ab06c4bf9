// mscale used from C++: reads a scan, estimates its normals in memory, then runs the multi-scale
// analysis from file to file (what `mscale analyze SCAN -o OUT.h5` does).
#include <cstdint>
#include <cstdio>
#include <string>

#include "mscale/app/analyze_run.h"
#include "mscale/core/error.h"
#include "mscale/core/run_context.h"
#include "mscale/fit/normals.h"
#include "mscale/io/scan_reader.h"
#include "mscale/multiscale/analyze.h"
#include "mscale/spatial/spacing.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCAN OUT.h5\n", argv[0]);
    return 2;
  }
  const std::string input = argv[1], output = argv[2];
  try {
    // How the calls run: all cores, no progress, no messages (the library prints nothing itself).
    const mscale::RunContext context;
    const mscale::PointSet points = mscale::io::readScan(input);

    // The spacing estimate the library uses for its own runs; every length below defaults to a
    // multiple of it.
    mscale::spatial::SpacingSampler sampler;
    sampler.add(points.positions.data(), points.size());
    const double spacing = sampler.spacing();

    const mscale::fit::NormalResult normals =
        mscale::fit::estimateNormals(context, points, mscale::fit::NormalParams{}, spacing, points.bounds());
    size_t stable = 0;
    for (uint8_t s : normals.status) stable += s == uint8_t(mscale::fit::FitStatus::Stable);

    // The analysis streams the file through the engine, which keeps its tiles in workDir.
    mscale::engine::EngineOptions engine;
    engine.workDir = output + ".work";
    const mscale::multiscale::AnalyzeReport report =
        mscale::app::runAnalyze(context, input, output, mscale::multiscale::AnalyzeParams{}, engine,
                                       "mscale_consumer " + input + " " + output);

    std::printf("points %zu\nspacing %.6g\nstable normals %zu\n", points.size(), spacing, stable);
    std::printf("analysed points %llu\nscales %zu, from %.6g to %.6g\nstable fits %llu\n",
                (unsigned long long)report.points, report.scales.size(), report.scales.back(),
                report.scales.front(), (unsigned long long)report.statusCounts[0]);
    return 0;
  } catch (const mscale::Error& e) {
    std::fprintf(stderr, "mscale_consumer: %s\n", e.what());
    return e.exitCode();
  }
}
