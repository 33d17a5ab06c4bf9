// Local surface descriptors (seed 001 §3.2): patches grown from vertices in decreasing order of
// a curvature function, each holding the vertices that its osculating paraboloid explains.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mscale/mesh/surface_mesh.h"
#include "mscale/volume/integral_invariants.h"

namespace mscale::salient {

enum class CurvatureFunction {
  AbsGaussian,      // |k1 k2|: the seed's default
  MaxAbsPrincipal,  // max(|k1|, |k2|): for CAD models (seed 001 §3.2, after Gal and Cohen-Or)
};

struct DescriptorOptions {
  CurvatureFunction curvature = CurvatureFunction::AbsGaussian;
  /// The growth stops when the accumulated error reaches ratio x max|K| x mean vertex area.
  /// < 0: the seed's rule, 0.3 below 100k faces and 1.0 from there on.
  double thresholdRatio = -1;
  /// An mscale bound, not the seed's: no patch reaches farther than this many radii from its
  /// centre (a paraboloid is no model of the surface there, and flat regions, where the error
  /// never grows, would otherwise become one patch of the whole mesh).
  double maxExtentRadii = 3;
  /// Accumulate Area(q) (K_hat - K) and stop on |sum| > threshold, instead of Area(q) |K_hat - K|
  /// (REFERENCE §c: which one the seed uses is unconfirmed).
  bool signedError = false;
};

/// The threshold ratio used for a mesh of `faces` triangles: thresholdRatio, or the seed's
/// rule (0.3 below 100k faces, 1.0 from there on) when it is < 0.
inline double thresholdRatioFor(const DescriptorOptions& o, size_t faces) {
  return o.thresholdRatio >= 0 ? o.thresholdRatio : (faces < 100000 ? 0.3 : 1.0);
}

struct SurfaceDescriptor {
  uint32_t centre;                 // the vertex it grew from
  double value;                    // Curv(centre): the descriptor's representative curvature
  std::vector<uint32_t> vertices;  // in order of growth, centre first
  double area;                     // sum of the vertices' areas
};

/// Area of each vertex: 1/3 of its one-ring's area (seed 001 §3.2).
std::vector<double> vertexAreas(const mesh::SurfaceMesh& mesh, const std::vector<double>& positions);

/// The curvature function of each estimate.
std::vector<double> curvatureFunction(const std::vector<volume::CurvatureEstimate>& estimates, CurvatureFunction f);

/// Eq. 1: vertices are visited in order of increasing distance from the centre p along mesh
/// edges (Dijkstra), each adding Area(q) |K_hat(q) - K(q)| with K_hat(q) = k1 k2 / (1 + (k1 q_x)^2
/// + (k2 q_y)^2)^2 (q_x, q_y: q - p in p's principal frame) and K(q) = k1(q) k2(q); the vertex that
/// would take the sum past the threshold stops the growth. A new descriptor starts at each vertex,
/// in decreasing Curv (ties: lower index), that no descriptor holds yet; descriptors may overlap.
/// `estimates[v]`: the curvature at one radius `r`. Deterministic.
std::vector<SurfaceDescriptor> growDescriptors(const mesh::SurfaceMesh& mesh, const std::vector<double>& positions,
                                               const std::vector<volume::CurvatureEstimate>& estimates, double r,
                                               const DescriptorOptions& options = {});

}  // namespace mscale::salient
