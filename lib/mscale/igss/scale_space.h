// The intrinsic geometric scale space (seed 000 §3, Eq. 11 and 15): the vertex curvatures of
// the Ricci flow at saved steps, and the scale-normalised Laplacian t * Delta K at each.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mscale/core/run_context.h"
#include "mscale/mesh/surface_mesh.h"
#include "mscale/ricci/ricci_flow.h"

namespace mscale::igss {

struct ScaleSpaceOptions {
  size_t steps = 200;      // flow steps
  double dt = 0.01;        // flow time per step (the seed's t of Eq. 7: dimensionless)
  size_t saveEvery = 5;    // save every S-th step; step 0 (the input) is always saved
  ricci::TimeScheme scheme = ricci::TimeScheme::LinearlyImplicit;
  size_t partitions = 1;   // > 1: the partitioned flow (ricci/partitioned_flow.h)
  /// The flow's local error tolerance (ricci::RicciFlow::setLocalErrorTolerance): steps of dt
  /// are shortened where the estimate passes it. 0: every step is dt, on the extension (round 2
  /// also halved before a face degenerated: Degeneration::HalveFirst).
  double stepTolerance = 3e-5;
  ricci::Degeneration degeneration = ricci::Degeneration::Extend;
};

struct ScaleSpace {
  std::vector<double> t;                       // per saved step, increasing, t[0] = 0
  std::vector<std::vector<double>> curvature;  // [step][vertex]: K_i (Eq. 5)
  std::vector<std::vector<double>> response;   // [step][vertex]: t * Delta K (Eq. 13 to 15)
  double meanVertexArea = 0;  // mean mixed area of the input metric (radius normalisation)
  size_t stepsTaken = 0;  // the flow's steps, with those the step control shortened
  size_t halvings = 0, degenerateFaces = 0;
  std::string initialisation;  // of the circle-packing radii (CirclePackingMetric)
  double seconds = 0;  // flow time in seconds, for reports
};

/// (Delta K)_i = 1/2 sum_{j ~ i} (cot alpha_ij + cot beta_ij)(K_i - K_j), Eq. 14 as printed (its
/// sign: positive at a peak of K; no area normalisation, so t Delta K is invariant under
/// uniform scaling), with the cotangents of the current intrinsic lengths. Boundary vertices get 0
/// (their K is the geodesic curvature of the fixed boundary). Faces on the degenerate-angle
/// extension contribute no weight.
std::vector<double> curvatureLaplacian(const mesh::IntrinsicGeometry& geometry, const std::vector<double>& K);

/// Runs the flow from the edge lengths of the input (initial metric: ricci::initialMetric)
/// and saves every options.saveEvery steps. `onStep(done)` is called after each step (progress);
/// Interrupted is thrown between steps once `interrupter` is requested.
ScaleSpace buildScaleSpace(const mesh::SurfaceMesh& mesh, const std::vector<double>& lengths,
                           const ScaleSpaceOptions& options, const Interrupter& interrupter,
                           const std::function<void(size_t)>& onStep = {});

}  // namespace mscale::igss
