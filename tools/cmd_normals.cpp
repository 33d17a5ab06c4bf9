// mscale normals IN -o OUT: PCA normals through the streaming engine (.h5 or .ply output).
#include <array>
#include <cstdio>

#include "cli_context.h"
#include "large_allocations.h"
#include "command_line.h"
#include "commands.h"
#include "engine_options.h"
#include "mscale/app/normals_run.h"
#include "mscale/core/error.h"
#include "mscale/core/units.h"
#include "mscale/fit/normals.h"
#include "mpi_ranks.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine normalsCommandLine() {
  CommandLine o("normals", "IN -o OUT [options]",
            "Estimates a unit normal per point by PCA of its k nearest neighbours (or of a radius),\n"
            "streaming IN through the tiled engine, and writes OUT (.h5: /points/position, /points/normal,\n"
            "/points/normal_status; .ply: x y z nx ny nz normal_status). Orientation: toward --viewpoint,\n"
            "or the file's sensor origin (PCD VIEWPOINT), else consistent by MST propagation (Hoppe 1992).\n"
            "Normals already in IN are kept unless --recompute.");
  o.positional("IN", "input scan")
      .value("output", "OUT", "output .h5 or .ply (-o)")
      .value("k", "K", "neighbours per point", "16")
      .value("radius", "R", "use all neighbours within R instead of k nearest")
      .value("max-radius", "R", "k-NN: neighbours farther than R > 0 are not used (default: omit it for 10 x spacing)")
      .value("viewpoint", "X,Y,Z", "orient normals toward this point")
      .value("orient-cell", "C", "MST orientation cell, in multiples of the spacing (0: no orientation)", "4")
      .flag("recompute", "recompute normals the input already has")
      .engineFlags();
  return o;
}

int cmdNormals(int argc, char** argv) {
  keepLargeAllocations();
  CommandLine o = normalsCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT is required");
  // Values: a flag the user gave, else the --config file's [normals] table, else the default.
  fit::NormalParams p = o.has("config") ? fit::NormalParams::fromConfig(fit::NormalParams::loadConfig(o.get("config")))
                                        : fit::NormalParams();
  if (o.given("k")) p.k = fit::NormalParams::checkedK(o.getDouble("k"));
  if (o.given("radius")) {
    p.radius = o.getDouble("radius");
    if (!(p.radius > 0) && p.radius != 0) throw UsageError("--radius must be > 0");
  }
  // On the command line R must be > 0 (omitting it gives the default); in a --config file
  // max_radius = 0 means max_radius_spacings x spacing, as configs/normals.toml documents.
  if (o.given("max-radius")) {
    p.maxRadius = o.getDouble("max-radius");
    if (!(p.maxRadius > 0))
      throw UsageError("--max-radius " + o.get("max-radius") + ": must be > 0 (omit it for the default, 10 x the spacing)");
  }
  if (o.has("viewpoint")) {
    const auto v = parseDoubleList(o.get("viewpoint"), "--viewpoint", 3);
    p.viewpoint = std::array<double, 3>{v[0], v[1], v[2]};
  }
  if (o.given("orient-cell")) p.cellSpacings = o.getDouble("orient-cell");
  if (o.on("recompute")) p.recompute = true;
  // A flag that the values (the --config file's too) would make ignored is refused: the
  // neighbourhood is the k nearest or a radius, and a viewpoint orients without the MST.
  if (o.given("k") && p.radius > 0) throw UsageError("-k and a radius (--radius or the config's) choose the neighbourhood two ways: give one");
  if (o.given("orient-cell") && p.viewpoint && p.cellSpacings != 0)
    throw UsageError("--orient-cell sets the MST orientation, which a viewpoint replaces: give one");
  p.validate();
  const std::string out = o.get("output");
  const auto eopt = engineOptions(o, out);
  const bool quiet = o.on("quiet") || !speaksForRun();
  if (const int ranks = planOnlyRanks(o)) {
    const CliContext ctx(threadsFlag(o), quiet);
    std::printf("%s\n", app::planNormals(ctx, o.get("IN"), p, eopt, ranks).json().c_str());
    return 0;
  }
  const auto claim = claimOutputsForRun({{"-o", out}}, {o.get("IN"), o.get("config")});
  const CliContext ctx(threadsFlag(o), quiet);
  const auto rep = app::runNormals(ctx, o.get("IN"), out, p, eopt, o.commandLine());
  if (!quiet) {
    std::fprintf(stderr,
                 "normals: %llu points -> %s\n  spacing %.6g%s, support %.6g, orientation %s (%zu cells, %zu components)\n"
                 "  status: %llu stable, %llu unstable, %llu undefined, %llu kept from input\n"
                 "  tiles: %llu (%llu resumed), edge %.6g, largest %llu points, %llu halo copies\n"
                 "  time: scan %.2f s, tiling %.2f s, compute %.2f s, orientation %.2f s, write %.2f s\n",
                 (unsigned long long)rep.points, out.c_str(), rep.spacing,
                 rep.spacingFromBounds ? kSpacingFromBounds : "", rep.support, rep.orientation.c_str(),
                 rep.orientationCells, rep.orientationComponents, (unsigned long long)rep.stable,
                 (unsigned long long)rep.unstable, (unsigned long long)rep.undefined, (unsigned long long)rep.kept,
                 (unsigned long long)rep.engine.tiles, (unsigned long long)rep.engine.tilesResumed, rep.engine.tileEdge,
                 (unsigned long long)rep.engine.maxTilePoints, (unsigned long long)rep.engine.haloPoints,
                 rep.engine.scanSeconds, rep.engine.tileSeconds, rep.engine.computeSeconds, rep.orientSeconds,
                 rep.writeSeconds);
  }
  return 0;
}

}  // namespace mscale::cli
