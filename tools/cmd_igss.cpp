// mscale igss MESH -o OUT.h5 [--steps N --dt D --save-every S --partitions P]: the intrinsic
// geometric scale space of a mesh by Ricci flow, its keypoints and saliency (seed 000 §2-§4.1).
#include <algorithm>
#include <cstdio>
#include <memory>

#include <tbb/global_control.h>

#include "command_line.h"
#include "commands.h"
#include "mscale/app/igss_store.h"
#include "mscale/core/error.h"
#include "mscale/igss/pipeline.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine igssCommandLine() {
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
      .value("steps", "N", "flow steps", "200")
      .value("dt", "D", "flow time per step", "0.01")
      .value("save-every", "S", "save every S-th step (step 0 is always saved)", "5")
      .value("partitions", "P", "partitioned parallel flow over P METIS parts (1: sequential solver)", "1")
      .value("scheme", "NAME", "implicit (linearly implicit Euler) or explicit (Algorithm 1 as printed)", "implicit")
      .value("min-t", "T", "keypoints below this flow time are noise (seed 000 §4.2)", "0.005")
      .value("min-response", "R", "keypoints with |t Laplacian(K)| at or below R are dropped (feature strength, §3.2)",
             "1e-9")
      .value("threads", "N", "worker threads (0: all cores)", "0")
      .flag("quiet", "no progress line");
  return o;
}

int cmdIgss(int argc, char** argv) {
  CommandLine o = igssCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT.h5 is required");
  igss::IgssOptions opt;
  const long long steps = o.getInt("steps"), save = o.getInt("save-every"), parts = o.getInt("partitions");
  const long long threads = o.getInt("threads");
  // Counts below 1 are refused here: as size_t they would wrap before validate() sees them.
  if (steps < 2) throw UsageError("--steps must be >= 2");
  if (save < 1) throw UsageError("--save-every must be in [1, --steps]");
  if (parts < 1) throw UsageError("--partitions must be in [1, 1024]");
  if (threads < 0) throw UsageError("--threads must be >= 0");
  opt.flow.steps = size_t(steps);
  opt.flow.saveEvery = size_t(save);
  opt.flow.partitions = size_t(parts);
  opt.flow.dt = o.getDouble("dt");
  opt.flow.scheme = igss::IgssOptions::parseScheme(o.get("scheme"));
  opt.keypoints.minT = o.getDouble("min-t");
  opt.keypoints.minResponse = o.getDouble("min-response");
  opt.validate();
  opt.quiet = o.on("quiet");
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const std::string input = o.get("MESH"), output = o.get("output");
  requireExtension("-o", output, ".h5", "an HDF5 store");
  const auto claim = claimOutputs({{"-o", output}}, {input});
  const PointSet mesh = io::readScan(input);
  const igss::IgssRun run = igss::runIgss(mesh, input, opt);
  io::StoreInfo info;
  info.command = o.commandLine();
  info.config = opt.toToml();
  info.input = input;
  info.pointCount = mesh.size();
  app::writeIgssStore(output, info, mesh, run);
  if (!opt.quiet) {
    const auto& s = run.space;
    std::printf("igss: %zu vertices, %zu faces, %zu saved scales (t %.4g .. %.4g), flow %.2f s (%.3f s per step)\n",
                mesh.size(), mesh.faces.size(), s.t.size(), s.t.front(), s.t.back(), s.seconds,
                s.seconds / double(opt.flow.steps));
    std::printf("  radii: %s; step halvings %zu; faces on the degenerate-angle extension at the end: %zu\n",
                s.initialisation.c_str(), s.halvings, s.degenerateFaces);
    std::printf("  %zu keypoints; saliency > 0 on %zu vertices\n", run.keypoints.size(),
                size_t(std::count_if(run.saliency.begin(), run.saliency.end(), [](double x) { return x > 0; })));
  }
  return 0;
}

}  // namespace mscale::cli
