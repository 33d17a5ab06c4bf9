// The noise of seed 000 §4.2 (Fig. 4 and 5), shared by the benchmarks that flow noisy meshes:
// every vertex moved along its area-weighted normal by uniform noise in [-a, a], a = level x
// the bounding radius (centroid to the farthest vertex).
#pragma once
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/mesh/embedding.h"
#include "mscale/mesh/surface_mesh.h"

namespace mscale::bench {

struct NoiseFrame {
  std::vector<double> normals;  // unit, 3 per vertex (0 where no face has area)
  double radius = 0;            // bounding radius
};

inline NoiseFrame noiseFrame(const PointSet& p) {
  const size_t V = p.size();
  NoiseFrame f;
  f.normals.assign(3 * V, 0.0);
  for (const auto& t : p.faces) {
    const double* a = &p.positions[3 * t[0]];
    const double* b = &p.positions[3 * t[1]];
    const double* c = &p.positions[3 * t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double x[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (uint32_t v : t)
      for (int k = 0; k < 3; ++k) f.normals[3 * v + size_t(k)] += x[k];
  }
  double centre[3] = {0, 0, 0};
  for (size_t v = 0; v < V; ++v)
    for (int k = 0; k < 3; ++k) centre[k] += p.positions[3 * v + size_t(k)] / double(V);
  for (size_t v = 0; v < V; ++v) {
    const double* q = &p.positions[3 * v];
    f.radius = std::max(f.radius, std::hypot(q[0] - centre[0], q[1] - centre[1], q[2] - centre[2]));
    double* n = &f.normals[3 * v];
    const double len = std::hypot(n[0], n[1], n[2]);
    for (int k = 0; k < 3; ++k) n[k] = len > 0 ? n[k] / len : 0;
  }
  return f;
}

/// The positions with noise of `level` (a fraction of the bounding radius), one draw of `rng`
/// per vertex in vertex order.
inline std::vector<double> noisyPositions(const PointSet& p, const NoiseFrame& f, double level, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> xyz = p.positions;
  for (size_t v = 0; v < p.size(); ++v) {
    const double d = level * f.radius * U(rng);
    for (int k = 0; k < 3; ++k) xyz[3 * v + size_t(k)] += d * f.normals[3 * v + size_t(k)];
  }
  return xyz;
}

/// The edge lengths of mesh m (p's faces) with noise of `level` (0: as they are), drawn as the
/// Ricci-flow benches draw it (mt19937_64 seeded with 7), so that they flow one noisy mesh.
inline std::vector<double> noisyLengths(const mesh::SurfaceMesh& m, const PointSet& p, double level) {
  if (!(level > 0)) return mesh::edgeLengths(m, p.positions);
  std::mt19937_64 rng(7);
  return mesh::edgeLengths(m, noisyPositions(p, noiseFrame(p), level, rng));
}

}  // namespace mscale::bench
