// mscale synth SHAPE -n N -o FILE: deterministic synthetic scans with a JSON truth sidecar.
#include <algorithm>
#include <cctype>
#include <cstdio>

#include "cli_context.h"
#include "command_line.h"
#include "commands.h"
#include "mscale/core/error.h"
#include "mscale/core/units.h"
#include "mscale/synth/shapes.h"

namespace mscale::cli {

CommandLine synthCommandLine() {
  CommandLine o("synth", "SHAPE -n N -o FILE [options]",
            "Writes N samples of SHAPE (plane-waves, sphere, torus, golfball, bumpy-sphere) with exact\n"
            "normals to FILE (.ply .pcd .las .xyz), and the ground truth to FILE.json. Sample i is a pure\n"
            "function of (parameters, seed, i): any N, chunking or thread count gives the same points.\n"
            "LAS has no normal field: a .las FILE has the points without their normals (says so on stderr).");
  o.positional("SHAPE", "plane-waves | sphere | torus | golfball | bumpy-sphere")
      .value("points", "N", "number of points (-n)", "100000")
      .value("output", "FILE", "output file (-o)")
      .value("noise", "S", "Gaussian noise along the normal, standard deviation", "0")
      .value("seed", "K", "random seed", "1")
      .value("sampling", "MODE", "uniform (lattice) or jittered (random)", "uniform")
      .value("offset", "X,Y,Z", "translate every point (UTM-like coordinates)", "0,0,0")
      .value("radius", "R", "sphere/golfball/bumpy-sphere radius, torus major radius", "1")
      .value("minor-radius", "r", "torus minor radius", "0.3")
      .value("size", "L", "plane-waves: side of the square", "1")
      .value("wavelengths", "L1,L2,..", "plane-waves: wavelengths", "0.05,0.25")
      .value("amplitudes", "A1,A2,..", "plane-waves: amplitudes", "0.004,0.02")
      .value("dimples", "D", "golfball: number of dimples", "300")
      .value("dimple-radius", "RD", "golfball: dimple radius (geodesic)", "0.08")
      .value("dimple-depth", "H", "golfball: dimple depth", "0.01")
      .value("bump-amplitude", "A", "bumpy-sphere: relative bump amplitude", "0.05")
      .value("bump-frequency", "F", "bumpy-sphere: bump frequency", "6")
      .configFlag(synth::ShapeParams::kTable)
      .flag("quiet", "no progress output");
  return o;
}

int cmdSynth(int argc, char** argv) {
  CommandLine o = synthCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o FILE is required");
  // Values: a flag the user gave, else the --config file's [synth] table, else the default.
  synth::ShapeParams p = o.has("config") ? synth::ShapeParams::fromConfig(synth::ShapeParams::loadConfig(o.get("config")))
                                         : synth::ShapeParams();
  p.shape = o.get("SHAPE");
  if (o.given("points")) {
    const long long n = o.getInt("points");
    if (n <= 0) throw UsageError("-n must be positive");
    p.points = uint64_t(n);
  }
  if (o.given("noise")) p.noise = o.getDouble("noise");
  if (o.given("seed")) p.seed = uint64_t(o.getInt("seed"));
  if (o.given("sampling")) p.sampling = synth::ShapeParams::parseSampling(o.get("sampling"));
  if (o.given("offset")) {
    const auto off = parseDoubleList(o.get("offset"), "--offset", 3);
    p.offset = {off[0], off[1], off[2]};
  }
  auto number = [&](const char* flag, double& into) {
    if (o.given(flag)) into = o.getDouble(flag);
  };
  number("radius", p.radius);
  number("minor-radius", p.minorRadius);
  number("size", p.size);
  if (o.given("wavelengths")) p.wavelengths = parseDoubleList(o.get("wavelengths"), "--wavelengths");
  if (o.given("amplitudes")) p.amplitudes = parseDoubleList(o.get("amplitudes"), "--amplitudes");
  if (o.given("dimples")) p.dimples = uint32_t(o.getInt("dimples"));
  number("dimple-radius", p.dimpleRadius);
  number("dimple-depth", p.dimpleDepth);
  number("bump-amplitude", p.bumpAmplitude);
  number("bump-frequency", p.bumpFrequency);
  p.validate();
  const std::string out = o.get("output");
  std::string ext = out.substr(std::min(out.size(), out.find_last_of('.') + 1));
  for (char& ch : ext) ch = char(std::tolower((unsigned char)ch));
  if (ext == "las")  // a loss the user did not ask for: said even with --quiet
    std::fprintf(stderr, "synth: %s: LAS has no normal field, so the exact normals are dropped; write .ply or "
                         ".pcd to keep them\n", out.c_str());
  synth::writeSynthetic(CliContext(0, o.on("quiet")), p, out);
  if (!o.on("quiet"))
    std::fprintf(stderr, "wrote %llu points of %s to %s (truth in %s.json)\n", (unsigned long long)p.points,
                 p.shape.c_str(), o.get("output").c_str(), o.get("output").c_str());
  return 0;
}

}  // namespace mscale::cli
