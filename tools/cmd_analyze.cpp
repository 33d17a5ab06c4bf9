// mscale analyze IN -o OUT.h5: GLS profiles, pertinence and the multi-scale decomposition.
#include <cstdio>

#include "cli_context.h"
#include "command_line.h"
#include "commands.h"
#include "engine_options.h"
#include "mpi_ranks.h"
#include "mscale/app/analyze_run.h"
#include "mscale/core/error.h"
#include "mscale/multiscale/analyze.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine analyzeCommandLine() {
  CommandLine o("analyze", "IN -o OUT.h5 [options]",
            "Multi-scale analysis of a point cloud (seed 002 §3-§4.2): APSS/GLS fits at L scales spread\n"
            "logarithmically between --scale-min and --scale-max (one pass over each point's neighbours), the\n"
            "geometric variation nu, the pertinence beta, and the decomposition into displacement levels\n"
            "by iterated projection. Inputs without normals get them from the normals stage first, with its\n"
            "defaults (`mscale normals IN -o N.ply` first, then `analyze N.ply`, to choose k or a viewpoint).\n"
            "Writes /points/*, /scales/t, /multiscale/{base,displacement}, /gls/{tau,eta,kappa,variation,\n"
            "status} and /pertinence/beta.");
  o.positional("IN", "input scan")
      .value("output", "OUT.h5", "output HDF5 store (-o)")
      .value("scales", "L", "number of scales", "30")
      .value("scale-min", "X", "smallest scale: a length, or a multiple of the spacing (2x)", "2x")
      .value("scale-max", "Y", "largest scale: a length, or a multiple of the spacing (30x)", "30x")
      .flag("exact", "project on all points at every scale (the default; overrides projection_min_neighbours of --config)")
      .value("keep-bits", "B",
             "smaller store: float32 fields keep B mantissa bits (BitRound, relative error <= 2^-(B+1); "
             "12 saves about 40%); 0 keeps every bit",
             "0")
      .engineFlags();
  return o;
}

int cmdAnalyze(int argc, char** argv) {
  CommandLine o = analyzeCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT.h5 is required");
  const std::string out = o.get("output");
  if (out.size() < 3 || out.substr(out.size() - 3) != ".h5") throw UsageError("the output must be a .h5 file");
  // Values: a flag the user gave, else the --config file's [analyze] table, else the default.
  multiscale::AnalyzeParams p = o.has("config")
                                    ? multiscale::AnalyzeParams::fromConfig(multiscale::AnalyzeParams::loadConfig(o.get("config")))
                                    : multiscale::AnalyzeParams();
  if (o.given("scales")) p.scales = multiscale::AnalyzeParams::checkedScales(o.getDouble("scales"));
  if (o.given("scale-min")) p.scaleMin = multiscale::ScaleBound::parse(o.get("scale-min"), "--scale-min");
  if (o.given("scale-max")) p.scaleMax = multiscale::ScaleBound::parse(o.get("scale-max"), "--scale-max");
  if (o.on("exact")) p.projectionMinNeighbours = 0;
  if (o.given("keep-bits")) p.keepBits = multiscale::AnalyzeParams::checkedKeepBits(o.getDouble("keep-bits"));
  p.validate();
  const auto eopt = engineOptions(o, out);
  const bool quiet = o.on("quiet") || !speaksForRun();
  if (const int ranks = planOnlyRanks(o)) {
    const CliContext ctx(threadsFlag(o), quiet);
    std::printf("%s\n", app::planAnalyze(ctx, o.get("IN"), p, eopt, ranks).json().c_str());
    return 0;
  }
  const auto claim = claimOutputsForRun({{"-o", out}}, {o.get("IN"), o.get("config")});
  const CliContext ctx(threadsFlag(o), quiet);
  const auto rep = app::runAnalyze(ctx, o.get("IN"), out, p, eopt, o.commandLine());
  if (!quiet) {
    const uint64_t total = rep.points * rep.scales.size();
    std::fprintf(stderr,
                 "analyze: %llu points x %zu scales -> %s\n  spacing %.6g%s, scales %.6g .. %.6g%s\n"
                 "  fits: %llu stable, %llu unstable, %llu undefined of %llu; projections: %llu not converged, "
                 "%llu kept (left support or no fit); %llu non-finite\n"
                 "  time: scan %.2f s, tiling %.2f s, compute %.2f s (%llu tile%s), write %.2f s\n",
                 (unsigned long long)rep.points, rep.scales.size(), out.c_str(), rep.spacing,
                 rep.spacingFromBounds ? kSpacingFromBounds : "", rep.scales.back(),
                 rep.scales.front(), rep.normalsEstimated ? " (normals estimated first)" : "",
                 (unsigned long long)rep.statusCounts[0], (unsigned long long)rep.statusCounts[1],
                 (unsigned long long)rep.statusCounts[2], (unsigned long long)total,
                 (unsigned long long)rep.statusCounts[3], (unsigned long long)rep.statusCounts[4],
                 (unsigned long long)rep.nonFinite, rep.engine.scanSeconds, rep.engine.tileSeconds,
                 rep.engine.computeSeconds, (unsigned long long)rep.engine.tiles, rep.engine.tiles == 1 ? "" : "s",
                 rep.writeSeconds);
  }
  return 0;
}

}  // namespace mscale::cli
