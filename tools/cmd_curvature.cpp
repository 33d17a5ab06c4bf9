// mscale curvature IN -o OUT.h5 [--radii r1,r2,...]: integral-invariant principal curvatures
// of a mesh (closed or open) or an oriented point cloud at several radii (seed 001 §3.1).
#include <cstdio>
#include <memory>

#include "cli_context.h"
#include "command_line.h"
#include "commands.h"
#include "large_allocations.h"
#include "mscale/app/curvature_store.h"
#include "mscale/core/error.h"
#include "mscale/core/param_text.h"
#include "mscale/core/progress.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "output_claim.h"

namespace mscale::cli {

namespace {
std::string radiiList(const std::vector<double>& radii) {
  std::string s;
  for (double r : radii) s += (s.empty() ? "" : ",") + shortestNumber(r);
  return s;
}
}  // namespace

CommandLine curvatureCommandLine() {
  const volume::CurvatureOptions d;  // the defaults shown are the library's
  CommandLine o("curvature", "IN -o OUT.h5 [--radii r1,r2,...] [--absolute]",
            "Integral invariants (seed 001 §3.1): for each vertex (or point) and each radius r, the volume and\n"
            "covariance of the ball B_r(vertex) intersected with the solid give k1 >= k2, their directions,\n"
            "the outward normal (covariance), the mean curvature (volume) and the Gaussian curvature k1 k2.\n"
            "IN is one of: a closed triangle mesh (the solid it bounds); an open mesh, manifold and consistently\n"
            "oriented (the solid on the side its normals point away from; balls reaching past its boundary get\n"
            "status 3, unreliable); an oriented point cloud, normals pointing out of the solid (`mscale normals`\n"
            "estimates them; a sheet of oriented disks, its boundary flagged like a mesh's). Meshes: PLY, OBJ, OFF;\n"
            "clouds: any format mscale reads. --engine vdb takes closed meshes only.\n"
            "Radii are in the unit box (the model's largest bounding-box side spans [-1, 1], seed 001 §4.3)\n"
            "unless --absolute. Curvatures are in 1 / (input length unit). `mscale export OUT.h5 -o C.ply\n"
            "--field k1,k2,mean --scale r` writes the mesh with the curvatures at radius index r.");
  o.positional("IN", "a closed or open triangle mesh (PLY, OBJ, OFF), or an oriented point cloud")
      .value("output", "OUT", "output .h5 (-o)")
      .value("radii", "LIST", "comma-separated ball radii", radiiList(d.radii))
      .flag("absolute", "radii in the input's length unit instead of the unit box")
      .value("voxels-per-radius", "N", "lattice rows per radius (spacing r / N)", shortestNumber(d.voxelsPerRadius))
      .value("engine", "NAME", "columns (exact rows) or vdb (OpenVDB level set, voxel sums: a slow cross-check)", d.engineName())
      .configFlag(volume::CurvatureOptions::kTable)
      .value("threads", "N", "worker threads (0: all cores)", "0")
      .flag("quiet", "no progress line");
  return o;
}

int cmdCurvature(int argc, char** argv) {
  keepLargeAllocations();
  CommandLine o = curvatureCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT.h5 is required");
  // Values: a flag the user gave, else the --config file's [curvature] table, else the default.
  volume::CurvatureOptions opt = o.has("config") ? volume::CurvatureOptions::fromConfig(volume::CurvatureOptions::loadConfig(o.get("config")))
                                                 : volume::CurvatureOptions();
  if (o.given("radii")) opt.radii = o.getPositiveList("radii");
  if (o.on("absolute")) opt.normalisedRadii = false;  // radii past the unit box: refused by the library
  if (o.given("voxels-per-radius")) opt.voxelsPerRadius = o.getDouble("voxels-per-radius");
  if (o.given("engine")) opt.engine = volume::CurvatureOptions::parseEngine(o.get("engine"));
  opt.validate();
  const long long threads = o.getInt("threads");
  if (threads < 0) throw UsageError("--threads must be >= 0");
  const CliContext ctx(unsigned(threads), o.on("quiet"));
  const std::string input = o.get("IN"), output = o.get("output");
  requireExtension("-o", output, ".h5", "an HDF5 store");
  const auto claim = claimOutputs({{"-o", output}}, {input, o.get("config")});
  const PointSet mesh = io::readScan(input);
  Progress progress(ctx, "curvature", opt.radii.size(), "radii");
  size_t reported = 0;
  const auto field = volume::integralInvariantCurvature(ctx, mesh, input, opt, [&](size_t done) {
    progress.add(done - reported);
    reported = done;
  });
  progress.finish();
  io::StoreInfo info;
  info.command = o.commandLine();
  info.config = opt.toToml();
  info.input = input;
  info.pointCount = mesh.size();
  // In the arena: --threads bounds the writer's compression tasks too.
  ctx.run([&] { app::writeCurvatureStore(output, info, mesh, field); });
  if (!o.on("quiet")) {
    std::fprintf(stderr, "curvature: %zu vertices, %zu faces; unit box scale %.6g\n", mesh.size(), mesh.faces.size(), field.unitScale);
    for (size_t r = 0; r < field.radii.size(); ++r)
      std::fprintf(stderr, "  r = %.6g (%.4g in the unit box): %.2f s, %zu crossings\n", field.radii[r], field.radii[r] / field.unitScale,
                  field.seconds[r], field.crossings[r]);
  }
  return 0;
}

}  // namespace mscale::cli
