// mscale normals IN -o OUT: PCA normals through the streaming engine (.h5 or .ply output).
#include <cstdio>

#include "commands.h"
#include "engine_options.h"
#include <cmath>
#include <optional>

#include "mscale/core/config.h"
#include "mscale/core/error.h"
#include "mscale/core/units.h"
#include "mscale/fit/normals.h"
#include "command_line.h"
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
  CommandLine o = normalsCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT is required");
  // Values: a flag the user gave, else the --config file's [normals] table, else the default.
  Config cfg;
  if (o.has("config"))
    cfg = Config::load(o.get("config"), "normals", "k,radius,max_radius,max_radius_spacings,orient_cell,recompute");
  auto number = [&](const char* flag, const char* key) -> std::optional<double> {
    if (o.given(flag)) return o.getDouble(flag);
    if (auto v = cfg.number(key)) return v;
    if (o.has(flag)) return o.getDouble(flag);
    return std::nullopt;
  };
  fit::NormalParams p;
  const double k = *number("k", "k");
  if (k < 3 || k > 1000 || k != std::floor(k)) throw UsageError("k must be an integer between 3 and 1000");
  p.k = unsigned(k);
  if (auto r = number("radius", "radius"); r && *r != 0) {
    if (!(*r > 0)) throw UsageError("--radius must be > 0");
    p.radius = *r;
  }
  // On the command line R must be > 0 (omitting it gives the default); in a --config file
  // max_radius = 0 means max_radius_spacings x spacing, as configs/normals.toml documents.
  if (o.given("max-radius") && !(o.getDouble("max-radius") > 0))
    throw UsageError("--max-radius " + o.get("max-radius") + ": must be > 0 (omit it for the default, 10 x the spacing)");
  if (auto r = number("max-radius", "max_radius"); r && *r != 0) {
    if (p.radius > 0) throw UsageError("--radius and --max-radius exclude each other");
    if (!(*r > 0)) throw UsageError("max_radius must be >= 0 (0: max_radius_spacings x the spacing)");
    p.maxRadius = *r;
  }
  if (auto s = cfg.number("max_radius_spacings")) {
    if (!(*s > 0)) throw UsageError("max_radius_spacings must be > 0");
    p.maxRadiusSpacings = *s;
  }
  if (o.has("viewpoint")) {
    const auto v = parseDoubleList(o.get("viewpoint"), "--viewpoint", 3);
    p.viewpoint = std::array<double, 3>{v[0], v[1], v[2]};
  }
  p.cellSpacings = *number("orient-cell", "orient_cell");
  if (p.cellSpacings < 0) throw UsageError("--orient-cell must be >= 0");
  p.recompute = o.on("recompute") || cfg.boolean("recompute").value_or(false);
  const std::string out = o.get("output");
  const auto eopt = engineOptions(o, out);
  const auto claim = claimOutputs({{"-o", out}}, {o.get("IN"), o.get("config")});
  const auto rep = fit::runNormals(o.get("IN"), out, p, eopt, o.commandLine());
  if (!o.on("quiet")) {
    std::fprintf(stderr,
                 "normals: %llu points -> %s\n  spacing %.6g, support %.6g, orientation %s (%zu cells, %zu components)\n"
                 "  status: %llu stable, %llu unstable, %llu undefined, %llu kept from input\n"
                 "  tiles: %llu (%llu resumed), edge %.6g, largest %llu points, %llu halo copies\n"
                 "  time: scan %.2f s, tiling %.2f s, compute %.2f s, orientation %.2f s, write %.2f s\n",
                 (unsigned long long)rep.points, out.c_str(), rep.spacing, rep.support, rep.orientation.c_str(),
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
