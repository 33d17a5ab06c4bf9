// Keypoint repeatability under noise (seed 000 §4.2, Fig. 4 and 5): the mesh's vertices are
// moved along their normals by uniform noise in [-a, a], a = 0, 5, 7.5 and 10% of the bounding
// ball radius; a keypoint of the clean mesh repeats when the noisy mesh has a keypoint within
// its support radius (geodesic, on the clean metric) at a saved scale at most one step away.
// "chance": the same test against the noisy keypoints moved to random interior vertices.
// Usage: igss_repeatability MESH [DT [STEPS [TOL [LEVELS]]]] (defaults: those of `mscale igss`;
// TOL, the tolerance as a fraction of the support radius, 1; LEVELS, noise in % of the bounding
// radius, "0,5,7.5,10"). Prints a table.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "mscale/igss/keypoints.h"
#include "noisy_mesh.h"
#include "mscale/igss/scale_space.h"
#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "mscale/mesh/geodesic_ball.h"

using namespace mscale;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: igss_repeatability MESH\n");
    return 2;
  }
  const PointSet p = io::readScan(argv[1]);
  const mesh::SurfaceMesh m(p.size(), p.faces, argv[1], mesh::SurfaceMesh::Isolated::Ignore);
  const size_t V = p.size();
  const bench::NoiseFrame frame = bench::noiseFrame(p);
  const double radius = frame.radius;
  igss::ScaleSpaceOptions o;  // the `mscale igss` defaults
  if (argc > 2) o.dt = std::stod(argv[2]);
  if (argc > 3) o.steps = size_t(std::stoul(argv[3]));
  const double tolerance = argc > 4 ? std::stod(argv[4]) : 1.0;  // fraction of the support radius
  std::vector<double> levels = {0.0, 0.05, 0.075, 0.10};         // the seed's (Fig. 4 and 5)
  if (argc > 5) {
    levels.clear();
    for (std::string list = argv[5]; !list.empty();) {
      const size_t comma = list.find(',');
      levels.push_back(std::stod(list.substr(0, comma)) / 100);
      list = comma == std::string::npos ? "" : list.substr(comma + 1);
    }
  }
  const double tBig = 0.25 * o.dt * double(o.steps), tHuge = 0.5 * o.dt * double(o.steps);
  const auto l0 = mesh::edgeLengths(m, p.positions);
  const auto clean = igss::detectKeypoints(m, igss::buildScaleSpace(m, l0, o, Interrupter()));
  const mesh::IntrinsicGeometry g(m, l0);
  mesh::GeodesicBall ball(g);
  std::printf("%s: %zu vertices, bounding radius %.4g, %zu clean keypoints, tolerance %g x support radius\n", argv[1], V,
              radius, clean.size(), tolerance);
  std::printf("dt %g, %zu steps; noise %%R | keypoints | repeated all | repeated t >= %g | repeated t >= %g | chance (all)\n", o.dt,
              o.steps, tBig, tHuge);
  for (double level : levels) {
    std::mt19937_64 rng(7);
    const std::vector<double> xyz = bench::noisyPositions(p, frame, level, rng);
    const auto noisy = igss::detectKeypoints(m, igss::buildScaleSpace(m, mesh::edgeLengths(m, xyz), o, Interrupter()));
    // The chance baseline: the noisy keypoints moved to vertices drawn at random (interior
    // vertices, scales kept), i.e. what a detector that ignored the shape would repeat.
    std::vector<uint32_t> interior;
    for (size_t v = 0; v < V; ++v)
      if (!m.isBoundaryVertex(v) && !m.isIsolated(v)) interior.push_back(uint32_t(v));
    std::vector<std::vector<uint32_t>> scalesAt(V), chanceAt(V);
    std::uniform_int_distribution<size_t> pick(0, interior.size() - 1);
    for (const auto& k : noisy) scalesAt[k.vertex].push_back(k.scaleIndex), chanceAt[interior[pick(rng)]].push_back(k.scaleIndex);
    size_t rep[3] = {0, 0, 0}, tot[3] = {0, 0, 0}, chance = 0;
    for (const auto& k : clean) {
      bool found = false, lucky = false;
      for (const auto& [v, d] : ball.compute(k.vertex, tolerance * k.radius)) {
        for (uint32_t s : scalesAt[v]) found = found || (s + 1 >= k.scaleIndex && s <= k.scaleIndex + 1);
        for (uint32_t s : chanceAt[v]) lucky = lucky || (s + 1 >= k.scaleIndex && s <= k.scaleIndex + 1);
      }
      const bool cls[3] = {true, k.t >= tBig, k.t >= tHuge};
      for (int c = 0; c < 3; ++c)
        if (cls[c]) ++tot[c], rep[c] += found;
      chance += lucky;
    }
    std::printf("%7.1f%% | %9zu | %5.1f%% of %zu | %5.1f%% of %zu | %5.1f%% of %zu | %5.1f%%\n", 100 * level, noisy.size(),
                100.0 * double(rep[0]) / double(std::max<size_t>(tot[0], 1)), tot[0],
                100.0 * double(rep[1]) / double(std::max<size_t>(tot[1], 1)), tot[1],
                100.0 * double(rep[2]) / double(std::max<size_t>(tot[2], 1)), tot[2],
                100.0 * double(chance) / double(std::max<size_t>(tot[0], 1)));
  }
  return 0;
}
