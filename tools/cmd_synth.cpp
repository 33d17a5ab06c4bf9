// mscale synth SHAPE -n N -o FILE: deterministic synthetic scans with a JSON truth sidecar.
#include <algorithm>
#include <cctype>
#include <cstdio>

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
      .flag("quiet", "no progress output");
  return o;
}

int cmdSynth(int argc, char** argv) {
  CommandLine o = synthCommandLine();
  if (!o.parse(argc, argv)) return 0;
  if (!o.has("output")) throw UsageError("-o FILE is required");
  synth::ShapeParams p;
  p.shape = o.get("SHAPE");
  const long long n = o.getInt("points");
  if (n <= 0) throw UsageError("-n must be positive");
  p.points = uint64_t(n);
  p.noise = o.getDouble("noise");
  p.seed = uint64_t(o.getInt("seed"));
  const std::string sampling = o.get("sampling");
  if (sampling == "uniform") p.sampling = synth::Sampling::Uniform;
  else if (sampling == "jittered") p.sampling = synth::Sampling::Jittered;
  else throw UsageError("--sampling must be uniform or jittered");
  const auto off = parseDoubleList(o.get("offset"), "--offset", 3);
  p.offset = {off[0], off[1], off[2]};
  p.radius = o.getDouble("radius");
  p.minorRadius = o.getDouble("minor-radius");
  p.size = o.getDouble("size");
  p.wavelengths = parseDoubleList(o.get("wavelengths"), "--wavelengths");
  p.amplitudes = parseDoubleList(o.get("amplitudes"), "--amplitudes");
  p.dimples = uint32_t(o.getInt("dimples"));
  p.dimpleRadius = o.getDouble("dimple-radius");
  p.dimpleDepth = o.getDouble("dimple-depth");
  p.bumpAmplitude = o.getDouble("bump-amplitude");
  p.bumpFrequency = o.getDouble("bump-frequency");
  const std::string out = o.get("output");
  std::string ext = out.substr(std::min(out.size(), out.find_last_of('.') + 1));
  for (char& ch : ext) ch = char(std::tolower((unsigned char)ch));
  if (ext == "las")  // a loss the user did not ask for: said even with --quiet
    std::fprintf(stderr, "synth: %s: LAS has no normal field, so the exact normals are dropped; write .ply or "
                         ".pcd to keep them\n", out.c_str());
  synth::writeSynthetic(p, out, o.on("quiet"));
  if (!o.on("quiet"))
    std::fprintf(stderr, "wrote %llu points of %s to %s (truth in %s.json)\n", (unsigned long long)p.points,
                 p.shape.c_str(), o.get("output").c_str(), o.get("output").c_str());
  return 0;
}

}  // namespace mscale::cli
