// mscale salient MESH -o OUTDIR [--radii ...]: multi-scale salient features, their
// classification and the best viewpoints (seed 001 §3-§4).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli_context.h"
#include "command_line.h"
#include "commands.h"
#include "large_allocations.h"
#include "mscale/app/salient_outputs.h"
#include "mscale/core/error.h"
#include "mscale/io/scan_reader.h"
#include "mscale/salient/pipeline.h"
#include "mscale/salient/surface_descriptors.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine salientCommandLine() {
  CommandLine o("salient", "MESH -o OUTDIR [--radii r1,r2,...] [--config salient.toml]",
            "Multi-scale salient features (seed 001): integral-invariant curvature at each radius (unit box unless\n"
            "--absolute), local surface descriptors grown by the osculating-paraboloid test (Eq. 1), salient\n"
            "features as graded clusters of descriptors (concave ones suppressed; the grade is this project's, see\n"
            "configs/salient.toml), spin images of the salient features, classical MDS to 2-D and k-means with\n"
            "Pham's f(K), and viewpoints ranked by visible saliency. Writes OUTDIR/curvature.h5, salient.json and,\n"
            "per radius index N (0 for the first radius), features_sN.json, embedding_sN.svg (the 2-D\n"
            "embedding with axes and a legend), classes_sN.ply, viewpoints_sN.json, viewpoints_sN.ply and\n"
            "view_sN.png (the best view, upright by --up, with a legend of the classes and a caption giving\n"
            "the radius and the viewpoint). Into the folder of an earlier run, its files this run does not\n"
            "write (of a radius fewer) are removed; other files are left alone.\n"
            "MESH is a triangle mesh (PLY, OBJ, OFF), closed or open (manifold and consistently oriented; near an\n"
            "open mesh's boundary the curvature is flagged unreliable). Point clouds are refused: descriptors\n"
            "grow along mesh edges (`mscale curvature` takes oriented clouds).\n"
            "--up auto: +y (the convention of the Stanford, Cyberware and AIM@SHAPE scans and of OBJ) unless the\n"
            "model clearly stands on another side: its support there (the hull of the lowest 2% of its height,\n"
            "under which its centroid lies) more than 3 times the support under +y, e.g. the z-up Cyberware horse.");
  o.positional("MESH", "a closed or open triangle mesh (PLY, OBJ, OFF); not a point cloud")
      .value("output", "OUTDIR", "output folder (-o)")
      .value("radii", "LIST", "comma-separated ball radii", "0.03,0.1")
      .flag("absolute", "radii in the input's length unit instead of the unit box")
      .value("config", "FILE", "a TOML file with a [salient] table (configs/salient.toml lists every key)")
      .value("curvature", "NAME", "descriptor curvature function: gaussian (|k1 k2|) or principal (max |k|, for CAD)",
             "gaussian")
      .value("viewpoints", "N", "viewpoints on the sphere", "128")
      .value("up", "AXIS", "up in the rendered views: x, y, z, -x, -y, -z or auto (see above)", "auto")
      .value("threads", "N", "worker threads (0: all cores)", "0")
      .flag("quiet", "no progress line");
  return o;
}

int cmdSalient(int argc, char** argv) {
  keepLargeAllocations();
  CommandLine o = salientCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUTDIR is required");
  // Values: the --config file's [salient] table, else the defaults; the flags set the rest.
  salient::SalientOptions opt = o.has("config") ? salient::SalientOptions::fromConfig(salient::SalientOptions::loadConfig(o.get("config")))
                                                : salient::SalientOptions();
  opt.curvature.radii = o.getPositiveList("radii");
  opt.curvature.normalisedRadii = !o.on("absolute");
  opt.descriptors.curvature = salient::SalientOptions::parseCurvatureFunction(o.get("curvature"));
  const long long views = o.getInt("viewpoints"), threads = o.getInt("threads");
  if (views < 1 || views > 100000) throw UsageError("--viewpoints must be in [1, 100000]");
  if (threads < 0) throw UsageError("--threads must be >= 0");
  opt.viewpoints = size_t(views);
  opt.up = salient::parseUpAxis(o.get("up"));
  opt.validate();
  const bool quiet = o.on("quiet");
  const CliContext ctx(unsigned(threads), quiet);
  const std::string input = o.get("MESH"), dir = o.get("output");
  // The output folder: not a file, none of its files an input, locked against a second run
  // (OUTDIR.lock beside it). It is built as OUTDIR.part and appears only when complete
  // (writeSalientOutputs); the folders above it are made now, and removed again when still
  // empty after a failed run (declared before the lock, so that they go after the lock file).
  struct MadeFolders {
    std::vector<std::filesystem::path> paths;  // deepest first
    ~MadeFolders() {
      std::error_code ec;
      for (const auto& p : paths)
        if (std::filesystem::is_empty(p, ec)) std::filesystem::remove(p, ec);
    }
  } made;
  std::unique_ptr<io::OutputLock> lock;
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      throw UsageError("-o " + dir + ": not a folder (salient writes a folder of files)");
    std::string base = dir;  // "out/" and "out" name one folder
    while (base.size() > 1 && base.back() == '/') base.pop_back();
    const fs::path parent = fs::path(base).lexically_normal().parent_path();
    if (!parent.empty() && !fs::exists(parent, ec)) {
      for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
        made.paths.push_back(p);
        if (p == p.parent_path()) break;
      }
      if (!fs::create_directories(parent, ec)) throw IoError(dir, "cannot create the output's folder: " + ec.message());
    }
    io::checkWritable(base + ".lock");  // the folder beside which OUTDIR.part and OUTDIR.lock go
    if (fs::is_directory(dir, ec)) {
      io::checkWritable(dir + "/salient.json");
      for (const auto& e : fs::directory_iterator(dir, ec))
        io::refuseInputAsOutput("-o " + dir + ": its file", e.path().string(), {input, o.get("config")});
    }
    lock = std::make_unique<io::OutputLock>(base);
  }
  const PointSet mesh = io::readScan(input);
  const auto run = salient::runSalient(ctx, mesh, input, opt);
  io::StoreInfo info;
  info.command = o.commandLine();
  // Every value used, the threshold ratio as resolved for this mesh.
  salient::SalientOptions used = opt;
  used.descriptors.thresholdRatio = salient::thresholdRatioFor(opt.descriptors, mesh.faces.size());
  info.config = used.toToml();
  info.input = input;
  info.pointCount = mesh.size();
  // In the arena: --threads bounds the writer's compression tasks too.
  ctx.run([&] { app::writeSalientOutputs(dir, info, mesh, run, opt); });
  if (!quiet) {
    std::fprintf(stderr, "salient: visibility from %zu viewpoints %.2f s\n", opt.viewpoints, run.visibilitySeconds);
    for (size_t s = 0; s < run.scales.size(); ++s) {
      const auto& r = run.scales[s];
      std::fprintf(stderr, "salient r = %.5g: curvature %.2f s, features %.2f s; %zu descriptors, %zu features, %zu salient, %zu class%s, "
                  "best view %u\n",
                  r.radius, run.curvature.seconds[s], r.seconds, r.descriptors.size(), r.features.size(), r.salient.size(),
                  r.classes.k, r.classes.k == 1 ? "" : "es", r.views.order.front());
    }
  }
  return 0;
}

}  // namespace mscale::cli
