// Viewpoint selection (seed 001 §4.2): viewpoints spread uniformly on a sphere around the
// model, the vertices each one sees (a software depth buffer, headless), and the score of a
// view, the summed saliency of the vertices it sees.
#pragma once
#include <cstddef>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"

namespace mscale::salient {

/// n unit directions on the Fibonacci spiral (the seed's [30] is not named; the spiral covers
/// the sphere with nearly equal areas per point). Deterministic.
std::vector<std::array<double, 3>> fibonacciSphere(size_t n);

/// The up direction of rendered views: a signed coordinate axis (mscale salient --up).
struct UpAxis {
  int axis = 1;  // 0 x, 1 y, 2 z
  int sign = 1;  // +1 or -1
  std::array<double, 3> vector() const;
  std::string name() const;  // "+y", "-z"
};

/// --up: "x", "y", "z" (optionally signed, "-y") or "auto" (returns nullopt: autoUpAxis decides).
/// UsageError naming the choices otherwise.
std::optional<UpAxis> parseUpAxis(const std::string& spec);

/// The up axis of a model that does not say. +y, the convention of the repositories the scans
/// come from (Stanford, Cyberware, AIM@SHAPE) and of OBJ, unless the model clearly stands on
/// another side: the support of a signed axis u is the convex hull of the vertices within 2% of
/// the extent of the lowest along u, projected on the other two axes, as a fraction of the
/// bounding box's cross-section; a side is "stable" when the solid's centroid projects inside
/// its support. Auto picks the stable side of largest support if that is more than 3 times the
/// support under +y, else +y. Measured on the shared data (support: +y against the best other
/// stable side): armadillo 0.20 (+y is the best), bunny 0.36 (best), gargoyle 0.29 against
/// +z 0.48 (its flat back: kept +y), igea 0.05 against 0.04, horse 0.013 against +z 0.34 (the
/// Cyberware horse is z-up: +z), fandisk 0.05 against -z 0.68 (lies on its flat face). The
/// major principal axis would stand the horse on its nose and does not tell the sign (the
/// armadillo's centroid is above its box centre: heavier head and arms).
struct AutoUp {
  UpAxis up;
  double support = 0;       // of the chosen side
  double supportY = 0;      // under +y
  bool convention = true;   // +y kept
};
AutoUp autoUpAxis(const PointSet& mesh);

/// The camera of a view from direction d (unit, from the model's centre towards the eye):
/// orthographic (a view from far away), looking at the bounding ball (centre, radius), the
/// image's up the world direction `up` projected; seen along `up` itself (within 8 degrees),
/// the next axis back (z -> y -> x -> z) is projected instead. Visibility uses the default
/// (z, then y), which only turns the depth buffer's pixel grid.
struct Camera {
  std::array<double, 3> centre, right, up, forward;  // forward = -d
  double radius;
  int resolution;
  Camera(const std::array<double, 3>& centre, double radius, const std::array<double, 3>& d, int resolution,
         const std::array<double, 3>& worldUp = {0, 0, 1});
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
