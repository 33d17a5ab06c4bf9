// Integral-invariant curvature of a closed mesh at several radii (seed 001 §3.1): column solids
// per radius (spacing r / voxelsPerRadius, so every radius costs the same number of rows per
// ball), one per axis, each vertex's ball moments from the rows closest to its normal, in parallel.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/core/run_context.h"
#include "mscale/volume/curvature_params.h"
#include "mscale/volume/integral_invariants.h"

namespace mscale::volume {

struct CurvatureField {
  std::vector<double> radii;  // absolute (input units)
  double unitScale = 1;       // input length per unit-box length: r_abs = r_unit * unitScale
  bool normalisedRadii = true;  // the radii were given in the unit box (CurvatureOptions)
  size_t vertices = 0;
  std::vector<CurvatureEstimate> estimates;  // [v * radii.size() + r], curvatures in 1 / input unit
  std::vector<double> seconds;               // per radius: lattice and balls
  std::vector<size_t> crossings;             // per radius: size of the column solid
};

/// Throws InputError (naming `name`) when the mesh has no faces or is not manifold and
/// consistently oriented (mesh::SurfaceMesh's checks). A closed mesh bounds its solid; an open
/// one bounds the side its normals point away from (Fill::Oriented), and a vertex whose ball
/// reaches past the mesh's boundary gets CurvatureStatus::Unreliable (values still computed).
/// Before any work: UsageError for a unit-box radius above 2 or a lattice of more than
/// SolidColumns::kMaxRows rows; InputError for Engine::OpenVdb on an open mesh or a cloud.
/// `onRadius(done)` reports progress. Results do not depend on the thread count: each vertex's
/// moments are summed by one task in a fixed row order. Runs in `context`'s arena and polls its
/// interrupter once per ball (the context is a parameter, not an option: core/run_context.h).
CurvatureField integralInvariantCurvature(const RunContext& context, const PointSet& mesh, const std::string& name,
                                          const CurvatureOptions& options,
                                          const std::function<void(size_t)>& onRadius = {});

}  // namespace mscale::volume
