// mscale salient MESH -o OUTDIR [--radii ...]: multi-scale salient features, their
// classification and the best viewpoints (seed 001 §3-§4).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include <tbb/global_control.h>

#include "commands.h"
#include "mscale/core/config.h"
#include "mscale/core/error.h"
#include "mscale/io/scan_reader.h"
#include "mscale/salient/pipeline.h"
#include "mscale/salient/surface_descriptors.h"
#include "command_line.h"
#include "large_allocations.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine salientCommandLine() {
  CommandLine o("salient", "MESH -o OUTDIR [--radii r1,r2,...] [--config salient.toml]",
            "Multi-scale salient features (seed 001): integral-invariant curvature at each radius (unit box unless\n"
            "--absolute), local surface descriptors grown by the osculating-paraboloid test (Eq. 1), salient\n"
            "features as graded clusters of descriptors (concave ones suppressed; the grade is this project's, see\n"
            "configs/salient.toml), spin images of the salient features, classical MDS to 2-D and k-means with\n"
            "Pham's f(K), and viewpoints ranked by visible saliency. Writes OUTDIR/curvature.h5, salient.json and,\n"
            "per radius index s, features_s.json, embedding_s.svg (the 2-D embedding with axes and a legend),\n"
            "classes_s.ply, viewpoints_s.json, viewpoints_s.ply and view_s.png (the best view, upright by --up,\n"
            "with a legend of the classes and a caption giving the radius and the viewpoint).\n"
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
  salient::SalientOptions opt;
  Config cfg;
  if (o.has("config"))
    cfg = Config::load(o.get("config"), "salient",
                       "w_curvature,w_variance,w_size,size_radii,max_salient,min_gain,concave_factor,top_fraction,min_grade,threshold_ratio,"
                       "max_extent_radii,spin_width,k_max,voxels_per_radius,view_resolution,render_resolution");
  auto num = [&](const char* key, double fallback) { return cfg.number(key).value_or(fallback); };
  opt.features.wCurvature = num("w_curvature", opt.features.wCurvature);
  opt.features.wVariance = num("w_variance", opt.features.wVariance);
  opt.features.wSize = num("w_size", opt.features.wSize);
  opt.features.minGain = num("min_gain", opt.features.minGain);
  opt.features.sizeRadii = num("size_radii", opt.features.sizeRadii);
  opt.features.maxSalient = size_t(num("max_salient", double(opt.features.maxSalient)));
  if (opt.features.maxSalient < 1) throw UsageError("max_salient must be >= 1");
  if (!(opt.features.sizeRadii > 0)) throw UsageError("size_radii must be > 0");
  opt.features.concaveFactor = num("concave_factor", opt.features.concaveFactor);
  opt.features.topFraction = num("top_fraction", opt.features.topFraction);
  opt.features.minGrade = num("min_grade", opt.features.minGrade);
  opt.descriptors.thresholdRatio = num("threshold_ratio", opt.descriptors.thresholdRatio);
  opt.descriptors.maxExtentRadii = num("max_extent_radii", opt.descriptors.maxExtentRadii);
  opt.spin.width = size_t(num("spin_width", double(opt.spin.width)));
  opt.kMax = size_t(num("k_max", double(opt.kMax)));
  opt.curvature.voxelsPerRadius = num("voxels_per_radius", opt.curvature.voxelsPerRadius);
  opt.viewResolution = int(num("view_resolution", opt.viewResolution));
  opt.renderResolution = int(num("render_resolution", opt.renderResolution));
  if (!(opt.features.topFraction > 0 && opt.features.topFraction <= 1)) throw UsageError("top_fraction must be in (0, 1]");
  if (opt.spin.width < 2 || opt.spin.width > 256) throw UsageError("spin_width must be in [2, 256]");
  if (opt.kMax < 1 || opt.kMax > 64) throw UsageError("k_max must be in [1, 64]");
  if (opt.viewResolution < 16 || opt.viewResolution > 4096 || opt.renderResolution < 16 || opt.renderResolution > 4096)
    throw UsageError("view_resolution and render_resolution must be in [16, 4096]");
  if (!(opt.curvature.voxelsPerRadius >= 2 && opt.curvature.voxelsPerRadius <= 256))
    throw UsageError("voxels_per_radius must be in [2, 256]");
  opt.curvature.radii = o.getPositiveList("radii");
  opt.curvature.normalisedRadii = !o.on("absolute");
  const std::string curv = o.get("curvature");
  if (curv != "gaussian" && curv != "principal") throw UsageError("--curvature must be gaussian or principal");
  opt.descriptors.curvature =
      curv == "gaussian" ? salient::CurvatureFunction::AbsGaussian : salient::CurvatureFunction::MaxAbsPrincipal;
  const long long views = o.getInt("viewpoints"), threads = o.getInt("threads");
  if (views < 1 || views > 100000) throw UsageError("--viewpoints must be in [1, 100000]");
  if (threads < 0) throw UsageError("--threads must be >= 0");
  opt.viewpoints = size_t(views);
  opt.up = salient::parseUpAxis(o.get("up"));
  opt.quiet = o.on("quiet");
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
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
  const auto run = salient::runSalient(mesh, input, opt);
  io::StoreInfo info;
  info.command = o.commandLine();
  // Every value used, the [salient] keys after the flags, so that the text is a valid --config.
  auto g = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  info.config = "radii = [" + o.get("radii") + "]\nabsolute = " + (o.on("absolute") ? "true" : "false") +
                "\ncurvature = \"" + curv + "\"\nviewpoints = " + std::to_string(views) + "\n\n[salient]\n" +
                "w_curvature = " + g(opt.features.wCurvature) + "\nw_variance = " + g(opt.features.wVariance) +
                "\nw_size = " + g(opt.features.wSize) + "\nsize_radii = " + g(opt.features.sizeRadii) +
                "\nmin_gain = " + g(opt.features.minGain) + "\nconcave_factor = " + g(opt.features.concaveFactor) +
                "\ntop_fraction = " + g(opt.features.topFraction) + "\nmax_salient = " + std::to_string(opt.features.maxSalient) +
                "\nmin_grade = " + g(opt.features.minGrade) + "\nthreshold_ratio = " + g(salient::thresholdRatioFor(opt.descriptors, mesh.faces.size())) +
                "\nmax_extent_radii = " + g(opt.descriptors.maxExtentRadii) + "\nspin_width = " + std::to_string(opt.spin.width) +
                "\nk_max = " + std::to_string(opt.kMax) + "\nvoxels_per_radius = " + g(opt.curvature.voxelsPerRadius) +
                "\nview_resolution = " + std::to_string(opt.viewResolution) +
                "\nrender_resolution = " + std::to_string(opt.renderResolution) + "\n";
  info.input = input;
  info.pointCount = mesh.size();
  salient::writeSalientOutputs(dir, info, mesh, run, opt);
  if (!opt.quiet) {
    std::printf("salient: visibility from %zu viewpoints %.2f s\n", opt.viewpoints, run.visibilitySeconds);
    for (size_t s = 0; s < run.scales.size(); ++s) {
      const auto& r = run.scales[s];
      std::printf("salient r = %.5g: curvature %.2f s, features %.2f s; %zu descriptors, %zu features, %zu salient, %zu classes, "
                  "best view %u\n",
                  r.radius, run.curvature.seconds[s], r.seconds, r.descriptors.size(), r.features.size(), r.salient.size(),
                  r.classes.k, r.views.order.front());
    }
  }
  return 0;
}

}  // namespace mscale::cli
