// Quadric-error edge-collapse simplification (Garland and Heckbert 1997, QSlim; REFERENCE.md
// §h), optionally weighted per vertex by saliency (seed 000 §4.1, Eq. 20).
#pragma once
#include <cstddef>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/mesh/surface_mesh.h"

namespace mscale::simplify {

struct SimplifyOptions {
  size_t targetFaces = 1000;
  /// Per-vertex multipliers W(v) of the vertex quadrics (empty: all 1, plain QSlim). Seed 000
  /// Eq. 20 multiplies Q(v) by the saliency S(v); igss::simplificationWeights turns a saliency
  /// map into such weights.
  std::vector<double> vertexWeights;
  /// Boundary edges get a constraint plane through the edge, perpendicular to its face,
  /// weighted by boundaryWeight |e|^2 (QSlim's defaults, with area-weighted quadrics).
  double boundaryWeight = 1000;
};

struct SimplifyResult {
  std::vector<double> positions;  // N x 3
  std::vector<Triangle> faces;
  size_t collapses = 0;
  size_t rejected = 0;  // candidate collapses refused (non-manifold result or a face flip)
};

/// Collapses the edge of least quadric cost Q_u + Q_v (placement: the minimiser of the summed
/// quadric, else the best of the endpoints and the midpoint) until at most targetFaces faces
/// remain or no collapse is allowed. A collapse is refused when it would make the mesh
/// non-manifold (the link condition: the common neighbours of u and v are exactly the apexes
/// of the faces on uv; an interior edge joining two boundary vertices) or turn a face over
/// (its normal's direction changes by more than 90 degrees). Works in a frame centred on the
/// mesh, so coordinates far from the origin lose nothing. Deterministic: ties in cost are
/// broken by edge order.
SimplifyResult simplifyByQuadrics(const std::vector<double>& positions, const mesh::SurfaceMesh& mesh,
                                  const SimplifyOptions& options);

/// Mean over `points` (N x 3) of the distance to the nearest point of the triangle mesh.
double meanDistanceToMesh(const std::vector<double>& points, const std::vector<double>& positions,
                          const std::vector<Triangle>& faces);

}  // namespace mscale::simplify
