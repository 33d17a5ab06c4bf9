// mscale scales OUT.h5 [--roi ROI] [--json FILE] [--plot FILE.png|.svg|.pdf]: pertinent scales of a
// region of an analyze output (seed 002 §4.3).
#include <cstdio>

#include "command_line.h"
#include "commands.h"
#include "mscale/app/analysis_file.h"
#include "mscale/core/error.h"
#include "mscale/io/scan_writer.h"
#include "mscale/multiscale/pertinent_scales.h"
#include "mscale/plot/figure.h"
#include "output_claim.h"

namespace mscale::cli {

void printScales(const multiscale::Analysis& a, const multiscale::RegionScales& r, FILE* out) {
  const auto& c = r.clusters;
  std::fprintf(out, "scales: %s, %zu of %zu points, %zu levels (t %.6g .. %.6g)\n", r.region.c_str(), r.regionPoints,
               a.points(), a.t.size(), a.t.front(), a.t.back());
  if (r.maxMatchDistance > 0) std::fprintf(out, "  selection matched to input points within %.6g\n", r.maxMatchDistance);
  if (c.k == 0) {
    double mass = 0;
    for (double b : r.beta) mass += b;
    std::fprintf(out, "  no pertinent structure in the region (beta sums to %.3g, at most 1e-9 per point): k = 0, one band\n", mass);
    return;
  }
  std::fprintf(out, "  k = %d pertinent scale%s:", c.k, c.k > 1 ? "s" : "");
  for (double v : c.centres) {
    if (a.spacing > 0) std::fprintf(out, " %.6g (%.3gx spacing)", v, v / a.spacing);
    else std::fprintf(out, " %.6g", v);
  }
  std::fprintf(out, "\n  bands (levels, 0 = coarsest):");
  for (size_t b = 0; b < c.bands.size(); ++b) {
    if (c.bands[b].empty()) std::fprintf(out, " b%zu = (empty)", b);
    else std::fprintf(out, " b%zu = %d-%d", b, c.bands[b].first, c.bands[b].last);
  }
  std::fprintf(out, "\n  alpha_k (k = 1..%zu):", c.alpha.size());
  for (double v : c.alpha) std::fprintf(out, " %.3g", v);
  std::fprintf(out, "\n  pertinence summed and clustered in %.1f ms\n", 1e3 * r.seconds);
}

multiscale::ScaleClusterParams clusterParams(const CommandLine& o) {
  // Values: a flag the user gave, else the --config file's table ([scales] or [edit]), else the default.
  multiscale::ScaleClusterParams p =
      o.has("config") ? multiscale::ScaleClusterParams::fromConfig(multiscale::ScaleClusterParams::loadConfig(o.get("config"), o.command()))
                      : multiscale::ScaleClusterParams();
  if (o.given("k-max")) {
    const long long k = o.getInt("k-max");
    if (k < 1 || k > 20) throw UsageError("--k-max must be in [1, 20]");
    p.kMax = int(k);
  }
  if (o.given("seed")) {
    const long long seed = o.getInt("seed");
    if (seed < 0) throw UsageError("--seed must be >= 0");
    p.seed = uint64_t(seed);
  }
  p.validate();
  return p;
}

CommandLine scalesCommandLine() {
  const multiscale::ScaleClusterParams d;  // the defaults shown are the library's
  CommandLine o("scales", "FILE.h5 [--roi ROI] [--json FILE] [--plot FILE.png|.svg|.pdf]",
            "Pertinent scales of a region (seed 002 §4.3): the pertinence beta of the region's points summed\n"
            "per level (Eq. 6), weighted k-means++ on the scale axis for k = 1..k_max (Eq. 7), and k chosen\n"
            "by the smallest alpha_k = s_k / s_{k-1} (k = 1 when no k beats a structureless distribution by\n"
            "Pham et al.'s 0.85). Prints k, the scales c_1 > ... > c_k (absolute and in spacings), the bands\n"
            "b_0..b_k of Eq. 8 as level ranges, and alpha_k.\n"
            "ROI: sphere:x,y,z,r | box:x0,y0,z0,x1,y1,z1 | ids:FILE (a point index per line) |\n"
            "     ply:FILE (a selection saved from CloudCompare or MeshLab); default the whole cloud.");
  o.positional("FILE", "an `mscale analyze` output")
      .value("roi", "ROI", "region of interest (default: the whole cloud)")
      .value("json", "FILE", "write the result as JSON")
      .value("plot", "FILE", "write the figure (beta and median nu against t, bands, scales; alpha_k) as .png, .svg or .pdf")
      .value("k-max", "K", "largest number of scales searched (seed 002: 7)", std::to_string(d.kMax))
      .value("seed", "S", "k-means++ seed: the same seed, the same result", std::to_string(d.seed))
      .configFlag("scales")
      .flag("quiet", "print nothing");
  return o;
}

int cmdScales(int argc, char** argv) {
  CommandLine o = scalesCommandLine();
  if (!o.parse(argc, argv)) return 0;
  const auto params = clusterParams(o);
  if (o.has("plot")) {  // a bad extension is refused before any work
    try {
      plot::figureFormat(o.get("plot"));
    } catch (const UsageError& e) {
      throw UsageError(std::string("--plot ") + e.what());
    }
  }
  std::vector<std::pair<std::string, std::string>> outputs;
  if (o.has("json")) outputs.emplace_back("--json", o.get("json"));
  if (o.has("plot")) outputs.emplace_back("--plot", o.get("plot"));
  const auto claim = claimOutputs(outputs, {o.get("FILE"), regionFile(o.get("roi")), o.get("config")});
  const auto roi = multiscale::Region::parse(o.has("roi") ? o.get("roi") : "");
  const auto a = app::openAnalysis(o.get("FILE"));
  const auto r = app::regionScales(a, roi, params);
  if (o.has("json")) {
    io::writeTextFile(o.get("json"), multiscale::scalesJson(a, r));  // no half JSON under the name
  }
  if (o.has("plot")) app::writeScalesFigure(o.get("plot"), a, r);
  if (!o.on("quiet")) printScales(a, r, stdout);
  return 0;
}

}  // namespace mscale::cli
