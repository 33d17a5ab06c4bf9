// Viewpoint selection (seed 001 §4.2): viewpoints spread uniformly on a sphere around the
// model, the vertices each one sees (a software depth buffer, headless), and the score of a
// view, the summed saliency of the vertices it sees.
#pragma once
#include <cstddef>
#include <array>
#include <cstdint>
#include <vector>

#include "mscale/core/point_set.h"

namespace mscale::salient {

/// n unit directions on the Fibonacci spiral (the seed's [30] is not named; the spiral covers
/// the sphere with nearly equal areas per point). Deterministic.
std::vector<std::array<double, 3>> fibonacciSphere(size_t n);

/// The camera of a view from direction d (unit, from the model's centre towards the eye):
/// orthographic (a view from far away), looking at the bounding ball (centre, radius), the
/// image's up the world z axis projected (y when d is near z).
struct Camera {
  std::array<double, 3> centre, right, up, forward;  // forward = -d
  double radius;
  int resolution;
  Camera(const std::array<double, 3>& centre, double radius, const std::array<double, 3>& d, int resolution);
  /// Pixel coordinates (x right, y down) and depth along forward.
  std::array<double, 3> project(const double* p) const;
};

/// Depth buffer of the mesh seen by `camera` (+infinity where no face covers a pixel centre).
std::vector<double> depthBuffer(const PointSet& mesh, const Camera& camera);

/// Vertex v is visible when its depth is within `tolerance` pixels' size of the depth buffer at
/// its pixel (the depth-buffer test of the seed's OpenGL implementation).
std::vector<uint8_t> visibleVertices(const PointSet& mesh, const Camera& camera, double tolerance = 2.0);

/// The vertices each of n views (fibonacciSphere(n), looking at boundingBall) sees. It does
/// not depend on the scale: the pipeline computes it once for all radii.
struct ViewVisibility {
  std::vector<std::array<double, 3>> directions;
  std::vector<std::vector<uint8_t>> visible;  // [view][vertex]
};
ViewVisibility viewVisibility(const PointSet& mesh, size_t viewpoints = 128, int resolution = 256);

struct ViewRanking {
  std::vector<std::array<double, 3>> directions;
  std::vector<double> score;  // sum of the saliency of the visible vertices
  std::vector<uint32_t> order;  // views by decreasing score (ties: lower index)
};

ViewRanking rankViewpoints(const ViewVisibility& views, const std::vector<double>& vertexSaliency);

/// An RGB image of the mesh from `camera`: flat Lambert shading (light from the eye) of each
/// face's mean vertex colour (3 bytes per vertex); background white.
std::vector<uint8_t> renderView(const PointSet& mesh, const std::vector<uint8_t>& vertexRgb, const Camera& camera);

/// The bounding ball used for views: the bounding-box centre and the farthest vertex from it.
std::pair<std::array<double, 3>, double> boundingBall(const PointSet& mesh);

}  // namespace mscale::salient
