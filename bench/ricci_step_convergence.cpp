// How close the Ricci flow's steps come to the converged flow (issue 18): the scale space of a
// mesh (optionally with the noise of seed 000 §4.2) built as `mscale igss` builds it, with the
// step dt = 0.01 / 2^j for j = 0..J and each way of meeting a degenerating face
// (ricci::Degeneration), against the converged flow: the Richardson extrapolation
// 2 K(0.01 / 2^J) - K(0.01 / 2^(J-1)) of the two finest runs with Degeneration::Extend. The
// first row is the finest run, its error against the extrapolation.
// The saved times are the same in every run (every 0.05 of flow time, the `mscale igss`
// default), so every run's curvatures, responses and keypoints compare with the reference's:
// - K error: max over saved times of |K - K_ref|_2 / |K_ref - K_0|_2 (the change the flow made);
// - response error: the same for t Delta K;
// - keypoints: the share of the finest run's that the run has at the same vertex and scale, and
//   within one ring and one saved scale.
// Usage: ricci_step_convergence MESH LEVEL T_END J [POLICIES [BUDGET_S]]. LEVEL is a fraction of
// the bounding radius, 0 for the mesh as it is. POLICIES, default "extend,halve", each
// "extend", "halve" or "tol=E" (extend with local error control E), and ":j" after one runs it
// for dt = 0.01 down to 0.01 / 2^j only. A run that would pass BUDGET_S, default 600, is stopped
// and reported as such. Prints CSV rows.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "mscale/igss/keypoints.h"
#include "mscale/igss/scale_space.h"
#include "mscale/io/scan_reader.h"
#include "noisy_mesh.h"

using namespace mscale;

namespace {

struct Run {
  std::string policy;
  double dt = 0;
  igss::ScaleSpace space;
  std::vector<igss::Keypoint> keypoints;
  bool finished = false;
};

double relativeError(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& ref) {
  double worst = 0;
  for (size_t s = 1; s < ref.size() && s < a.size(); ++s) {
    double d = 0, n = 0;
    for (size_t v = 0; v < ref[s].size(); ++v) {
      d += (a[s][v] - ref[s][v]) * (a[s][v] - ref[s][v]);
      n += (ref[s][v] - ref[0][v]) * (ref[s][v] - ref[0][v]);
    }
    if (n > 0) worst = std::max(worst, std::sqrt(d / n));
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: ricci_step_convergence MESH LEVEL T_END J [POLICIES [BUDGET_S]]\n");
    return 2;
  }
  const double level = std::stod(argv[2]), tEnd = std::stod(argv[3]);
  const int J = std::stoi(argv[4]);
  const std::string policies = argc > 5 ? argv[5] : "extend,halve";
  const double budget = argc > 6 ? std::stod(argv[6]) : 600;
  const PointSet p = io::readScan(argv[1]);
  const mesh::SurfaceMesh m(p.size(), p.faces, argv[1], mesh::SurfaceMesh::Isolated::Ignore);
  const auto lengths = bench::noisyLengths(m, p, level);
  const double base = 0.01;
  const size_t baseSteps = size_t(std::llround(tEnd / base));

  auto build = [&](const std::string& policy, int j) {
    Run r;
    r.policy = policy;
    r.dt = base / double(1 << j);
    igss::ScaleSpaceOptions o;
    o.dt = r.dt;
    o.steps = baseSteps << j;
    o.saveEvery = size_t(5) << j;
    o.degeneration = policy == "halve" ? ricci::Degeneration::HalveFirst : ricci::Degeneration::Extend;
    o.stepTolerance = policy.rfind("tol=", 0) == 0 ? std::stod(policy.substr(4)) : 0;
    const auto start = std::chrono::steady_clock::now();
    Interrupter stop;
    try {
      r.space = igss::buildScaleSpace(m, lengths, o, stop, [&](size_t) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > budget) stop.request();
      });
      r.finished = true;
      r.keypoints = igss::detectKeypoints(m, r.space);
    } catch (const Interrupted&) {
    }
    if (!r.finished) r.space.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };

  // The finest run, and the one of twice its step: the step's first-order error cancels in
  // 2 K(dt) - K(2 dt) (Richardson extrapolation), the converged flow the errors are measured
  // from. The keypoints, being discrete, are the finest run's.
  const Run ref = build("extend", J), coarse = build("extend", J - 1);
  if (!ref.finished || !coarse.finished) {
    std::fprintf(stderr, "ricci_step_convergence: the reference runs did not finish in %g s\n", budget);
    return 1;
  }
  auto extrapolate = [](const std::vector<std::vector<double>>& fine, const std::vector<std::vector<double>>& twice) {
    std::vector<std::vector<double>> x = fine;
    for (size_t s = 0; s < x.size(); ++s)
      for (size_t v = 0; v < x[s].size(); ++v) x[s][v] = 2 * fine[s][v] - twice[s][v];
    return x;
  };
  const auto convergedK = extrapolate(ref.space.curvature, coarse.space.curvature);
  const auto convergedResponse = extrapolate(ref.space.response, coarse.space.response);
  std::printf("policy,dt,finished,seconds,halvings,degenerate_faces,k_error,response_error,keypoints,keypoints_same,keypoints_near\n");
  std::printf("extend,%g,1,%.4g,%zu,%zu,%.4g,%.4g,%zu,1,1\n", ref.dt, ref.space.seconds, ref.space.halvings,
              ref.space.degenerateFaces, relativeError(ref.space.curvature, convergedK),
              relativeError(ref.space.response, convergedResponse), ref.keypoints.size());
  std::fflush(stdout);
  for (size_t at = 0; at < policies.size();) {
    const size_t comma = policies.find(',', at);
    std::string policy = policies.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    at = comma == std::string::npos ? policies.size() : comma + 1;
    int last = J;
    if (const size_t colon = policy.find(':'); colon != std::string::npos)
      last = std::min(J, std::stoi(policy.substr(colon + 1))), policy.resize(colon);
    for (int j = 0; j <= last; ++j) {
      if (policy == "extend" && j == J) continue;  // the reference
      const Run r = policy == "extend" && j == J - 1 ? coarse : build(policy, j);
      if (!r.finished) {
        std::printf("%s,%g,0,%.4g,,,,,,,\n", policy.c_str(), r.dt, r.space.seconds);
        std::fflush(stdout);
        continue;
      }
      size_t same = 0, near = 0;
      std::set<std::pair<uint32_t, uint32_t>> keys;
      for (const auto& k : r.keypoints) keys.insert({k.vertex, k.scaleIndex});
      for (const auto& k : ref.keypoints) {
        same += keys.count({k.vertex, k.scaleIndex});
        bool found = false;
        for (uint32_t s = k.scaleIndex == 0 ? 0 : k.scaleIndex - 1; s <= k.scaleIndex + 1 && !found; ++s) {
          found = keys.count({k.vertex, s}) > 0;
          for (uint32_t e : m.vertexEdges(k.vertex)) found = found || keys.count({m.opposite(e, k.vertex), s}) > 0;
        }
        near += found;
      }
      const double n = double(std::max<size_t>(ref.keypoints.size(), 1));
      std::printf("%s,%g,1,%.4g,%zu,%zu,%.4g,%.4g,%zu,%.4f,%.4f\n", policy.c_str(), r.dt, r.space.seconds, r.space.halvings,
                  r.space.degenerateFaces, relativeError(r.space.curvature, convergedK),
                  relativeError(r.space.response, convergedResponse), r.keypoints.size(), double(same) / n, double(near) / n);
      std::fflush(stdout);
    }
  }
  return 0;
}
