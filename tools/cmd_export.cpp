// mscale export OUT.h5 -o OUT.ply --field NAME[,NAME...] [--scale l]: HDF5 fields as PLY
// scalar properties that CloudCompare and MeshLab display.
#include "command_line.h"
#include "commands.h"
#include "mscale/app/export_fields.h"
#include "mscale/core/config.h"
#include "mscale/core/error.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine exportCommandLine() {
  CommandLine o("export", "FILE.h5 -o OUT.ply --field NAME[,NAME...] [--scale l]",
            "Writes the points of an mscale HDF5 file as a binary PLY with the chosen per-point fields as\n"
            "properties (float; integer datasets such as status bytes keep an integer type). Fields of shape\n"
            "N x L need --scale l (0 = coarsest) and are named by the scale's value: beta_t0.0123 (t of\n"
            "/scales/t), k1_r0.03 (the radius as given to `mscale curvature`: unit box or input units).\n"
            "N x 3 fields become three properties NAME_x, NAME_y, NAME_z (normals become nx ny nz).\n"
            "--field level --scale l writes the points of decomposition level l (P^l, seed 002 Eq. 3) of an\n"
            "analyze output. The input's own attributes (/points/attributes: colours, intensity, ...) and,\n"
            "for a mesh, its faces are always written; header comments give the command and each field's t\n"
            "or radius. Short names: normal, normal_status, tau, kappa, eta, variation, status, beta,\n"
            "displacement, and the input's attribute names.\n"
            "Of an `mscale igss` output: --field saliency (on the mesh, with its faces), --field curvature\n"
            "--scale s (saved step s), --field keypoints (the keypoints as points with radius, response, t).");
  o.positional("FILE", "an mscale .h5 file")
      .value("output", "OUT", "output .ply (-o)")
      .value("field", "NAMES", "comma-separated fields (default: normal if present)")
      .value("scale", "L", "scale index for N x L fields")
      .configFlag("export");
  return o;
}

int cmdExport(int argc, char** argv) {
  CommandLine o = exportCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT.ply is required");
  requireExtension("-o", o.get("output"), ".ply", "PLY");
  const std::string file = o.get("FILE");
  const auto claim = claimOutputs({{"-o", o.get("output")}}, {file, o.get("config")});
  refuseTheScanOfTheStore({{"-o", o.get("output")}}, file);
  // A flag the user gave, else the --config file's [export] table, else the default.
  app::ExportRequest q = o.has("config")
                             ? app::ExportRequest::fromConfig(Config::load(o.get("config"), "export", app::ExportRequest::configKeys()))
                             : app::ExportRequest();
  if (o.has("field")) {
    q.fields.clear();
    q.fieldsGiven = true;
    q.addFields(o.get("field"));
  }
  if (o.has("scale")) q.scale = o.getInt("scale");
  q.command = o.commandLine();
  app::exportFields(file, o.get("output"), q);
  return 0;
}

}  // namespace mscale::cli
