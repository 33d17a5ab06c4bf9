// Where the time of the Ricci flow of a noisy mesh goes (issue 18): the armadillo with its
// vertices moved along their normals by uniform noise of 7.5% of the bounding radius (seed 000
// §4.2, as bench/igss_repeatability makes it), flowed as `mscale igss` flows it (dt 0.01 to
// t = 2; scheduled step k aims at t = k dt, and steps the step control shortened are made up),
// two ways side by side:
// - "controlled": `mscale igss`'s step control (local error tolerance 3e-5, faces that
//   degenerate go onto the extension at once), to t = 2;
// - "halvefirst", for BUDGET_S seconds: the flow of rounds 1 and 2 (every step dt, halved up
//   to 6 times before a face may degenerate), whose time to t = 2 is projected from the part
//   it reached.
// For each: how far it got, the steps, the retries per step, the CG iterations per solve and
// the seconds per solve.
// Usage: ricci_noisy_flow MESH [BUDGET_S [LEVEL]] (defaults 60 s and 0.075). Prints CSV rows
// name,value,unit.
#include <chrono>
#include <cstdio>
#include <string>

#include "mscale/igss/scale_space.h"
#include "mscale/io/scan_reader.h"
#include "mscale/ricci/circle_packing.h"
#include "mscale/ricci/ricci_flow.h"
#include "noisy_mesh.h"

using namespace mscale;

namespace {

bool flow(const char* name, const mesh::SurfaceMesh& m, const std::vector<double>& lengths, ricci::Degeneration d,
          double tolerance, double budget) {
  const double dt = 0.01, end = 200 * dt;  // `mscale igss` defaults: 200 steps of 0.01
  ricci::RicciFlow flow(m, ricci::initialMetric(m, lengths));
  flow.setDegeneration(d);
  flow.setLocalErrorTolerance(tolerance);
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  size_t steps = 0, retries = 0, iterations = 0, maxIterations = 0, degenerate = 0;
  for (size_t k = 1; k <= 200 && seconds() < budget; ++k) {
    const double goal = double(k) * dt;
    while (flow.time() < goal * (1 - 1e-12) && seconds() < budget) {
      const ricci::StepReport r = flow.step(goal - flow.time());
      if (r.dt == 0) {
        std::fprintf(stderr, "ricci_noisy_flow: %s: no valid step at t = %g\n", name, flow.time());
        return false;
      }
      ++steps, retries += r.halvings, iterations += r.cgIterations, degenerate = r.degenerateFaces;
      maxIterations = std::max(maxIterations, r.cgIterations / (r.halvings + 1));
    }
  }
  const double s = seconds(), solves = double(std::max<size_t>(steps + retries, 1));
  std::printf("ricci_noisy_flow_%s_seconds,%.4g,s\n", name, s);
  std::printf("ricci_noisy_flow_%s_reached_t,%.4g,t\n", name, flow.time());
  std::printf("ricci_noisy_flow_%s_steps,%zu,count\n", name, steps);
  std::printf("ricci_noisy_flow_%s_retries_per_step,%.3g,count\n", name, double(retries) / double(std::max<size_t>(steps, 1)));
  std::printf("ricci_noisy_flow_%s_cg_iterations_per_solve,%.3g,count\n", name, double(iterations) / solves);
  std::printf("ricci_noisy_flow_%s_cg_iterations_per_solve_max,%zu,count\n", name, maxIterations);
  std::printf("ricci_noisy_flow_%s_seconds_per_solve,%.3g,s\n", name, s / solves);
  std::printf("ricci_noisy_flow_%s_degenerate_faces,%zu,count\n", name, degenerate);
  std::printf("ricci_noisy_flow_%s_projected_to_t2,%.4g,s\n", name, flow.time() > 0 ? s * end / flow.time() : 0.0);
  std::fflush(stdout);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ricci_noisy_flow MESH [BUDGET_S [LEVEL]]\n");
    return 2;
  }
  const double budget = argc > 2 ? std::stod(argv[2]) : 60, level = argc > 3 ? std::stod(argv[3]) : 0.075;
  const PointSet p = io::readScan(argv[1]);
  const mesh::SurfaceMesh m(p.size(), p.faces, argv[1], mesh::SurfaceMesh::Isolated::Ignore);
  const auto lengths = bench::noisyLengths(m, p, level);
  const igss::ScaleSpaceOptions defaults;
  // The controlled flow runs whole (its figure is its time to t = 2); a 600 s budget only
  // keeps a broken build from running for ever.
  const bool ok = flow("controlled", m, lengths, defaults.degeneration, defaults.stepTolerance, 600) &&
                  flow("halvefirst", m, lengths, ricci::Degeneration::HalveFirst, 0, budget);
  return ok ? 0 : 1;
}
