// Where the time of the Ricci flow of a noisy mesh goes (issue 18): the armadillo with its
// vertices moved along their normals by uniform noise of 7.5% of the bounding radius (seed 000
// §4.2, as bench/igss_repeatability makes it), flowed as `mscale igss` flows it (dt 0.01;
// scheduled step k aims at t = k dt, and steps the step control shortened are made up), for
// BUDGET_S seconds. It reports how far the flow got, the steps it took, how often a step was
// halved (a face that would degenerate halves it, up to 6 times), the CG iterations per step,
// and the time the whole schedule (t = 2) would take at the rate measured.
// Usage: ricci_noisy_flow MESH [BUDGET_S [LEVEL]] (defaults 60 s and 0.075). Prints CSV rows
// name,value,unit.
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "mscale/ricci/circle_packing.h"
#include "mscale/ricci/ricci_flow.h"
#include "noisy_mesh.h"

using namespace mscale;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ricci_noisy_flow MESH [BUDGET_S [LEVEL]]\n");
    return 2;
  }
  const double budget = argc > 2 ? std::stod(argv[2]) : 60, level = argc > 3 ? std::stod(argv[3]) : 0.075;
  const double dt = 0.01, end = 200 * dt;  // `mscale igss` defaults: 200 steps of 0.01
  const PointSet p = io::readScan(argv[1]);
  const mesh::SurfaceMesh m(p.size(), p.faces, argv[1], mesh::SurfaceMesh::Isolated::Ignore);
  std::mt19937_64 rng(7);
  const auto lengths = mesh::edgeLengths(m, bench::noisyPositions(p, bench::noiseFrame(p), level, rng));
  ricci::RicciFlow flow(m, ricci::initialMetric(m, lengths));

  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  size_t steps = 0, halvings = 0, halvedToTheLimit = 0, iterations = 0, maxIterations = 0, degenerate = 0;
  for (size_t k = 1; k <= 200 && seconds() < budget; ++k) {
    const double goal = double(k) * dt;
    while (flow.time() < goal * (1 - 1e-12) && seconds() < budget) {
      const ricci::StepReport r = flow.step(goal - flow.time());
      if (r.dt == 0) {
        std::fprintf(stderr, "ricci_noisy_flow: no valid step at t = %g\n", flow.time());
        return 1;
      }
      ++steps, halvings += r.halvings, iterations += r.cgIterations, degenerate = r.degenerateFaces;
      halvedToTheLimit += r.halvings >= ricci::RicciFlow::kDegenerateHalvings;
      maxIterations = std::max(maxIterations, r.cgIterations / (r.halvings + 1));
    }
  }
  const double s = seconds(), per = double(std::max<size_t>(steps, 1));
  std::printf("ricci_noisy_flow_seconds,%.4g,s\n", s);
  std::printf("ricci_noisy_flow_reached_t,%.4g,t\n", flow.time());
  std::printf("ricci_noisy_flow_steps,%zu,count\n", steps);
  std::printf("ricci_noisy_flow_halvings_per_step,%.3g,count\n", double(halvings) / per);
  std::printf("ricci_noisy_flow_steps_halved_6_times,%.3g,ratio\n", double(halvedToTheLimit) / per);
  std::printf("ricci_noisy_flow_cg_iterations_per_solve,%.3g,count\n", double(iterations) / double(std::max<size_t>(steps + halvings, 1)));
  std::printf("ricci_noisy_flow_cg_iterations_per_solve_max,%zu,count\n", maxIterations);
  std::printf("ricci_noisy_flow_seconds_per_solve,%.3g,s\n", s / double(std::max<size_t>(steps + halvings, 1)));
  std::printf("ricci_noisy_flow_degenerate_faces,%zu,count\n", degenerate);
  std::printf("ricci_noisy_flow_projected_to_t2,%.4g,s\n", flow.time() > 0 ? s * end / flow.time() : 0.0);
  return 0;
}
