// mscale igss MESH -o OUT.h5 [--steps N --dt D --save-every S --partitions P]: the intrinsic
// geometric scale space of a mesh by Ricci flow, its keypoints and saliency (seed 000 §2-§4.1).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "cli_context.h"
#include "command_line.h"
#include "commands.h"
#include "mscale/app/igss_store.h"
#include "mscale/core/error.h"
#include "mscale/core/param_text.h"
#include "mscale/igss/pipeline.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine igssCommandLine() {
  const igss::IgssOptions d;  // the defaults shown are the library's
  CommandLine o("igss", "MESH -o OUT.h5 [--steps N] [--dt D] [--save-every S] [--partitions P]",
            "Intrinsic geometric scale space (seed 000): the circle-packing metric of the mesh (bounded\n"
            "least-squares radii), the discrete Ricci flow du/dt = K_hat - K with the boundary fixed (K_hat = 0\n"
            "on a surface with boundary; 2 pi chi A_i / A on a closed one), its curvature at every S-th step\n"
            "(/igss/curvature), keypoints as space-scale extrema of t * Laplacian(K) with the geodesic support\n"
            "radius sqrt(2 t A_bar) (/igss/keypoints; t < --min-t is noise), and the saliency map\n"
            "(/igss/saliency). Flow time t is the seed's (dimensionless). `mscale export OUT.h5 -o S.ply\n"
            "--field saliency` and `--field keypoints` write PLYs for MeshLab and CloudCompare.");
  o.positional("MESH", "a triangle mesh (PLY, OBJ, OFF)")
      .value("output", "OUT", "output .h5 (-o)")
      .value("steps", "N", "flow steps", std::to_string(d.flow.steps))
      .value("dt", "D", "flow time per step", shortestNumber(d.flow.dt))
      .value("save-every", "S", "save every S-th step (step 0 is always saved)", std::to_string(d.flow.saveEvery))
      .value("partitions", "P", "partitioned parallel flow over P METIS parts (1: sequential solver)",
             std::to_string(d.flow.partitions))
      .value("scheme", "NAME", "implicit (linearly implicit Euler) or explicit (Algorithm 1 as printed)", d.schemeName())
      .value("step-tolerance", "E",
             "local error of a flow step in u = ln radius; longer steps are shortened (0: every step of --dt)",
             shortestNumber(d.flow.stepTolerance))
      .value("min-t", "T", "keypoints below this flow time are noise (seed 000 §4.2)", shortestNumber(d.keypoints.minT))
      .value("min-response", "R", "keypoints with |t Laplacian(K)| at or below R are dropped (feature strength, §3.2)",
             shortestNumber(d.keypoints.minResponse))
      .configFlag(igss::IgssOptions::kTable)
      .value("threads", "N", "worker threads (0: all cores)", "0")
      .flag("quiet", "no progress line");
  return o;
}

int cmdIgss(int argc, char** argv) {
  CommandLine o = igssCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT.h5 is required");
  // Values: a flag the user gave, else the --config file's [igss] table, else the default.
  igss::IgssOptions opt = o.has("config") ? igss::IgssOptions::fromConfig(igss::IgssOptions::loadConfig(o.get("config")))
                                          : igss::IgssOptions();
  // Counts below their least value are refused here: as size_t they would wrap before validate().
  auto count = [&](const char* name, long long least, const char* message, size_t& into) {
    if (!o.given(name)) return;
    const long long v = o.getInt(name);
    if (v < least) throw UsageError(message);
    into = size_t(v);
  };
  count("steps", 2, "--steps must be >= 2", opt.flow.steps);
  count("save-every", 1, "--save-every must be in [1, --steps]", opt.flow.saveEvery);
  count("partitions", 1, "--partitions must be in [1, 1024]", opt.flow.partitions);
  const long long threads = o.getInt("threads");
  if (threads < 0) throw UsageError("--threads must be >= 0");
  if (o.given("dt")) opt.flow.dt = o.getDouble("dt");
  if (o.given("scheme")) opt.flow.scheme = igss::IgssOptions::parseScheme(o.get("scheme"));
  if (o.given("step-tolerance")) opt.flow.stepTolerance = o.getDouble("step-tolerance");
  if (o.given("min-t")) opt.keypoints.minT = o.getDouble("min-t");
  if (o.given("min-response")) opt.keypoints.minResponse = o.getDouble("min-response");
  opt.validate();
  const bool quiet = o.on("quiet");
  const CliContext ctx(unsigned(threads), quiet);
  const std::string input = o.get("MESH"), output = o.get("output");
  requireExtension("-o", output, ".h5", "an HDF5 store");
  const auto claim = claimOutputs({{"-o", output}}, {input, o.get("config")});
  const PointSet mesh = io::readScan(input);
  const igss::IgssRun run = igss::runIgss(ctx, mesh, input, opt);
  io::StoreInfo info;
  info.command = o.commandLine();
  info.config = opt.toToml();
  info.input = input;
  info.pointCount = mesh.size();
  // In the arena: --threads bounds the writer's compression tasks too.
  ctx.run([&] { app::writeIgssStore(output, info, mesh, run); });
  if (!quiet) {
    const auto& s = run.space;
    std::fprintf(stderr, "igss: %zu vertices, %zu faces, %zu saved scales (t %.4g .. %.4g), flow %.2f s (%.3f s per step taken)\n",
                mesh.size(), mesh.faces.size(), s.t.size(), s.t.front(), s.t.back(), s.seconds,
                s.seconds / double(std::max<size_t>(s.stepsTaken, 1)));
    std::fprintf(stderr, "  radii: %s; flow steps %zu (%zu retries); faces on the degenerate-angle extension at the end: %zu\n",
                s.initialisation.c_str(), s.stepsTaken, s.halvings, s.degenerateFaces);
    std::fprintf(stderr, "  %zu keypoints; saliency > 0 on %zu vertices\n", run.keypoints.size(),
                size_t(std::count_if(run.saliency.begin(), run.saliency.end(), [](double x) { return x > 0; })));
  }
  return 0;
}

}  // namespace mscale::cli
