// mscale simplify MESH --faces F [--saliency OUT.h5 | --plain] -o OUT.ply: quadric-error
// simplification, weighted by the IGSS saliency (seed 000 §4.1, Eq. 20).
#include <cstdio>

#include "command_line.h"
#include "commands.h"
#include "mscale/app/igss_store.h"
#include "mscale/core/error.h"
#include "mscale/core/param_text.h"
#include "mscale/igss/saliency.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/simplify/quadric_simplify.h"
#include "mscale/simplify/simplify_params.h"
#include "output_claim.h"

namespace mscale::cli {

CommandLine simplifyCommandLine() {
  CommandLine o("simplify", "MESH --faces F [--saliency OUT.h5 | --plain] -o OUT.ply",
            "Simplifies a triangle mesh to at most F faces by quadric-error edge collapses (Garland and\n"
            "Heckbert's QSlim: area-weighted face quadrics, boundary planes weighted 1000 |e|^2, no collapse\n"
            "that makes the mesh non-manifold or turns a face over). With --saliency, each vertex quadric is\n"
            "multiplied by 1 + lambda S(v) / max S from an `mscale igss` output of the same mesh (seed 000\n"
            "Eq. 20), so salient regions keep more of their detail; --plain is QSlim alone.");
  o.positional("MESH", "a triangle mesh (PLY, OBJ, OFF)")
      .value("output", "OUT", "output .ply (-o)")
      .value("faces", "F", "face budget")
      .value("saliency", "FILE", "an `mscale igss` output of MESH")
      .value("lambda", "L", "saliency amplification lambda", shortestNumber(simplify::SimplifyParams().lambda))
      .configFlag(simplify::SimplifyParams::kTable)
      .flag("plain", "plain QSlim (no saliency)")
      .flag("quiet", "print nothing");
  return o;
}

int cmdSimplify(int argc, char** argv) {
  CommandLine o = simplifyCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o OUT.ply is required");
  // Values: a flag the user gave, else the --config file's [simplify] table, else the default.
  simplify::SimplifyParams params = o.has("config") ? simplify::SimplifyParams::fromConfig(simplify::SimplifyParams::loadConfig(o.get("config")))
                                                    : simplify::SimplifyParams();
  if (!o.has("faces") && params.faces == 0) throw UsageError("--faces F is required");
  if (o.has("saliency") == o.on("plain")) throw UsageError("give exactly one of --saliency FILE and --plain");
  if (o.given("faces")) {
    const long long F = o.getInt("faces");
    if (F < 4) throw UsageError("--faces must be >= 4");
    params.faces = size_t(F);
  }
  if (o.given("lambda")) params.lambda = o.getDouble("lambda");
  params.validate();
  const std::string input = o.get("MESH"), output = o.get("output");
  requireExtension("-o", output, ".ply", "a PLY mesh");
  const auto claim = claimOutputs({{"-o", output}}, {input, o.get("saliency"), o.get("config")});
  const PointSet p = io::readScan(input);
  if (p.faces.empty()) throw InputError(input, "no faces: `mscale simplify` needs a triangle mesh");
  const mesh::SurfaceMesh m(p.size(), p.faces, input, mesh::SurfaceMesh::Isolated::Ignore);
  simplify::SimplifyOptions opt;
  opt.targetFaces = params.faces;
  if (o.has("saliency")) opt.vertexWeights = igss::simplificationWeights(app::readSaliency(o.get("saliency"), p.size()), params.lambda);
  const auto r = simplify::simplifyByQuadrics(p.positions, m, opt);
  PointSet out;
  out.positions = r.positions;
  out.faces = r.faces;
  const std::vector<std::string> comments = {
      "mscale simplify of " + input + (o.has("saliency") ? " weighted by " + o.get("saliency") : ""),
      "command: " + o.commandLine()};
  io::writeScanAtomically(output, out, comments);
  if (!o.on("quiet"))
    std::fprintf(stderr, "simplify: %zu -> %zu faces (%zu vertices), %zu collapses, %zu refused\n", p.faces.size(), r.faces.size(),
                out.size(), r.collapses, r.rejected);
  return 0;
}

}  // namespace mscale::cli
