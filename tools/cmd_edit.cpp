// mscale edit OUT.h5 --gains g0,...,gk [--roi ROI --falloff W] -o OUT.ply: equalizer editing
// of surface features (seed 002 §5).
#include <cstdio>

#include "cli_context.h"
#include "command_line.h"
#include "commands.h"
#include "mscale/app/analysis_file.h"
#include "mscale/app/edit_output.h"
#include "mscale/core/error.h"
#include "mscale/core/units.h"
#include "mscale/io/scan_writer.h"
#include "mscale/multiscale/edit.h"
#include "output_claim.h"

namespace mscale::cli {

void printScales(const multiscale::Analysis& a, const multiscale::RegionScales& r, FILE* out);
multiscale::ScaleClusterParams clusterParams(const CommandLine& o);

CommandLine editCommandLine() {
  const multiscale::ScaleClusterParams d;  // the defaults shown are the library's
  CommandLine o("edit", "FILE.h5 (--gains g0,...,gk | --levels a0,...,aL-1) [--roi ROI [--falloff W]] [--bands FILE.json] -o OUT.ply [--h5 FILE.h5]",
            "Edits the surface features of an analyze output with an equalizer (seed 002 §5): each gain g_b\n"
            "scales the displacement levels of band b (b_0 = coarsest), and the points are rebuilt by Eq. 3,\n"
            "P = P^0 + sum_l a_l D^l. The bands are those `mscale scales` finds on the region (or on the whole\n"
            "cloud), or the ones of --bands FILE.json (its --json output); --levels sets every a_l directly.\n"
            "With --roi the edit applies inside the region and fades smoothly to nothing within --falloff\n"
            "outside it (default: the coarsest scale t_0). The edited points get recomputed normals.\n"
            "Writes a PLY with nx ny nz, the scalar fields edit_weight and edit_offset, the input's own per-point\n"
            "attributes (colours, intensity, confidence, ...) and, when the analysed input was a mesh, its faces;\n"
            "header comments record the command, the gains with each band's levels and t, and the region.\n"
            "--h5 also writes an HDF5 store (/points/attributes/NAME, /mesh/faces).");
  o.positional("FILE", "an `mscale analyze` output")
      .value("output", "OUT.ply", "output PLY (-o)")
      .value("gains", "G", "one gain per band, coarsest first (1 = unchanged, 0 = remove, 2 = double)")
      .value("levels", "A", "one coefficient a_l per level instead of --gains")
      .value("bands", "FILE.json", "band layout from `mscale scales --json` (default: detected on the region)")
      .value("roi", "ROI", "region where the edit applies (see `mscale scales --help`); default everywhere")
      .value("falloff", "W", "distance over which a local edit fades out (default: the coarsest scale)")
      .value("h5", "FILE.h5", "also write the edited points as an HDF5 store")
      .value("k-max", "K", "largest number of scales searched when detecting the bands", std::to_string(d.kMax))
      .value("seed", "S", "k-means++ seed when detecting the bands", std::to_string(d.seed))
      .configFlag("edit")
      .flag("no-normals", "do not recompute normals")
      .flag("quiet", "print nothing");
  return o;
}

int cmdEdit(int argc, char** argv) {
  CommandLine o = editCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT.ply is required");
  if (o.has("gains") == o.has("levels")) throw UsageError("give exactly one of --gains and --levels");
  if (o.has("levels") && o.has("bands")) throw UsageError("--levels sets every level; --bands does not apply");
  if (o.has("falloff") && !o.has("roi")) throw UsageError("--falloff needs --roi");
  requireExtension("-o", o.get("output"), ".ply", "PLY");
  if (o.has("h5")) requireExtension("--h5", o.get("h5"), ".h5", "an HDF5 store");
  std::vector<std::pair<std::string, std::string>> outputs{{"-o", o.get("output")}};
  if (o.has("h5")) outputs.emplace_back("--h5", o.get("h5"));
  const auto cluster = clusterParams(o);  // a bad --config is refused before any work
  const auto claim = claimOutputs(outputs, {o.get("FILE"), o.get("bands"), regionFile(o.get("roi")), o.get("config")});
  refuseTheScanOfTheStore(outputs, o.get("FILE"));
  const auto a = app::openAnalysis(o.get("FILE"));
  multiscale::EditRequest q;
  q.region = multiscale::Region::parse(o.has("roi") ? o.get("roi") : "");
  q.falloff = o.has("falloff") ? o.getDouble("falloff") : a.t.front();
  if (!(q.falloff >= 0)) throw UsageError("--falloff must be >= 0");
  q.normals = !o.on("no-normals");
  if (o.has("levels")) {
    q.gains = parseDoubleList(o.get("levels"), "--levels", a.t.size());
    q.bands = multiscale::levelBands(a.t.size());
  } else {
    q.gains = parseDoubleList(o.get("gains"), "--gains");
    if (o.has("bands")) {
      q.bands = multiscale::readBandsJson(o.get("bands"));
    } else {
      const auto r = app::regionScales(a, q.region, cluster);
      if (!o.on("quiet")) printScales(a, r, stdout);
      q.bands = r.clusters.bands;
    }
  }
  const auto e = app::editSurface(CliContext(0, o.on("quiet")), a, q);
  app::writeEditPly(o.get("output"), a, q, e, o.commandLine());
  if (o.has("h5")) app::writeEditStore(o.get("h5"), a, q, e, o.commandLine());
  if (!o.on("quiet"))
    std::fprintf(stderr, "edit: %zu points (%zu in %s), %zu %s%s -> %s (equalizer pass %.1f ms)\n", a.points(), e.regionPoints,
                q.region.describe().c_str(), q.bands.size(), o.has("levels") ? "level" : "band", q.bands.size() == 1 ? "" : "s",
                o.get("output").c_str(), 1e3 * e.applySeconds);
  return 0;
}

}  // namespace mscale::cli
