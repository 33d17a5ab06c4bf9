#include "mscale/volume/curvature.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <optional>
#include <unordered_map>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "mscale/core/error.h"
#include "mscale/core/run_context.h"
#include "mscale/mesh/surface_mesh.h"
#include "mscale/spatial/kd_tree.h"
#include "mscale/spatial/spacing.h"
#include "mscale/volume/vdb_solid.h"

namespace mscale::volume {

namespace {

/// Per vertex, the axis (0 = x, 1 = y, 2 = z) of the rows it uses: the one closest to its
/// normal (area-weighted face normals; a cloud's own normals), so that |n_axis| >= 1/sqrt 3.
/// Rows tangent to the surface inside a ball (its silhouette seen along them) make inside
/// intervals appear and vanish between neighbouring rows, and the (y, z) quadrature aliases
/// (up to 5% of k at r = 32 h on a sphere); along the normal's axis the surface in the ball is
/// a graph over the rows' plane.
std::vector<uint8_t> rowAxisPerVertex(const std::vector<double>& P, const PointSet& in) {
  const size_t V = in.size();
  std::vector<double> n(3 * V, 0.0);
  if (in.faces.empty())
    for (size_t i = 0; i < 3 * V; ++i) n[i] = in.normals[i];
  for (const auto& t : in.faces) {
    const double* A = &P[3 * t[0]];
    const double* B = &P[3 * t[1]];
    const double* C = &P[3 * t[2]];
    const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, w[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double x[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (uint32_t v : t)
      for (int k = 0; k < 3; ++k) n[3 * v + size_t(k)] += x[k];
  }
  std::vector<uint8_t> axis(V, 0);
  for (size_t v = 0; v < V; ++v) {
    const double* q = &n[3 * v];
    axis[v] = uint8_t(std::fabs(q[0]) >= std::fabs(q[1]) && std::fabs(q[0]) >= std::fabs(q[2]) ? 0
                      : std::fabs(q[1]) >= std::fabs(q[2])                                   ? 1
                                                                                             : 2);
  }
  return axis;
}

/// A cloud's boundary points (PCL's BoundaryEstimation criterion): the 16 nearest neighbours,
/// projected on the tangent plane, leave an angular gap wider than pi/2.
std::vector<uint8_t> cloudBoundary(const std::vector<double>& P, const std::vector<float>& normals, double spacing) {
  const size_t V = P.size() / 3;
  const spatial::KdTree tree(P.data(), nullptr, V);
  std::vector<uint8_t> boundary(V, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, V), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<spatial::Neighbor> nb;
    std::vector<double> angle;
    for (size_t v = range.begin(); v < range.end(); ++v) {
      tree.knn(&P[3 * v], 17, 10 * spacing, nb);
      const Eigen::Vector3d n(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
      const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
      angle.clear();
      for (const auto& q : nb) {
        if (q.index == v) continue;
        const Eigen::Vector3d d(P[3 * q.index] - P[3 * v], P[3 * q.index + 1] - P[3 * v + 1], P[3 * q.index + 2] - P[3 * v + 2]);
        angle.push_back(std::atan2(d.dot(w), d.dot(u)));
      }
      if (angle.size() < 3) {
        boundary[v] = 1;
        continue;
      }
      std::sort(angle.begin(), angle.end());
      double gap = angle.front() + 2 * M_PI - angle.back();
      for (size_t i = 1; i < angle.size(); ++i) gap = std::max(gap, angle[i] - angle[i - 1]);
      boundary[v] = gap > M_PI / 2;
    }
  });
  return boundary;
}

/// Per vertex, whether a boundary segment (an open mesh's boundary edge, or a cloud's boundary
/// point as a segment of length 0) comes within r: past it the solid is unknown. Segments are
/// hashed into cells of side r by their samples every r/2; a vertex tests the 27 cells around it.
std::vector<uint8_t> nearBoundary(const std::vector<double>& P, const std::vector<std::array<uint32_t, 2>>& segments,
                                  double r) {
  const size_t V = P.size() / 3;
  std::vector<uint8_t> near(V, 0);
  if (segments.empty()) return near;
  auto distance = [&](const double* p, const std::array<uint32_t, 2>& e) {
    const double* a = &P[3 * size_t(e[0])];
    const double* b = &P[3 * size_t(e[1])];
    const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, q[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double t = dd > 0 ? std::clamp((q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / dd, 0.0, 1.0) : 0.0;
    return std::hypot(q[0] - t * d[0], q[1] - t * d[1], q[2] - t * d[2]);
  };
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells;
  auto key = [&](long x, long y, long z) {
    return (uint64_t(x + (1L << 20)) << 42) | (uint64_t(y + (1L << 20)) << 21) | uint64_t(z + (1L << 20));
  };
  for (size_t i = 0; i < segments.size(); ++i) {
    const double* a = &P[3 * size_t(segments[i][0])];
    const double* b = &P[3 * size_t(segments[i][1])];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    const int samples = 1 + int(std::ceil(2 * len / r));
    long last[3] = {LONG_MIN, 0, 0};
    for (int k = 0; k <= samples; ++k) {
      const double t = double(k) / samples;
      const long c[3] = {long(std::floor((a[0] + t * (b[0] - a[0])) / r)), long(std::floor((a[1] + t * (b[1] - a[1])) / r)),
                         long(std::floor((a[2] + t * (b[2] - a[2])) / r))};
      if (c[0] == last[0] && c[1] == last[1] && c[2] == last[2]) continue;
      auto& list = cells[key(c[0], c[1], c[2])];
      if (list.empty() || list.back() != i) list.push_back(uint32_t(i));
      std::copy(c, c + 3, last);
    }
  }
  tbb::parallel_for(size_t(0), V, [&](size_t v) {
    const double* p = &P[3 * v];
    const long c[3] = {long(std::floor(p[0] / r)), long(std::floor(p[1] / r)), long(std::floor(p[2] / r))};
    for (long dx = -1; dx <= 1 && !near[v]; ++dx)
      for (long dy = -1; dy <= 1 && !near[v]; ++dy)
        for (long dz = -1; dz <= 1 && !near[v]; ++dz) {
          const auto it = cells.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells.end()) continue;
          for (uint32_t i : it->second)
            if (distance(p, segments[i]) < r) {
              near[v] = 1;
              break;
            }
        }
  });
  return near;
}

/// Moments computed with the coordinates rotated so that axis a comes first (rotated
/// component k is original component (a + k) % 3), back in (x, y, z).
BallMoments unrotate(const BallMoments& local, int a) {
  BallMoments m;
  m.volume = local.volume;
  int back[3];
  for (int k = 0; k < 3; ++k) back[(a + k) % 3] = k;
  for (int i = 0; i < 3; ++i) m.first[size_t(i)] = local.first[size_t(back[i])];
  auto second = [&](int i, int j) {  // local.second in xx, yy, zz, xy, xz, yz order
    static const int index[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
    return local.second[size_t(index[back[i]][back[j]])];
  };
  m.second = {second(0, 0), second(1, 1), second(2, 2), second(0, 1), second(0, 2), second(1, 2)};
  m.undefinedRows = local.undefinedRows;
  return m;
}

}  // namespace

static CurvatureField curvatureInArena(const Interrupter& interrupter, const PointSet& in, const std::string& name,
                                       const CurvatureOptions& o, const std::function<void(size_t)>& onRadius) {
  if (o.radii.empty()) throw UsageError("integralInvariantCurvature: no radius");
  if (!(o.voxelsPerRadius >= 2)) throw UsageError("integralInvariantCurvature: voxelsPerRadius must be >= 2");
  const size_t V = in.size();
  const bool cloud = in.faces.empty();
  if (V == 0) throw InputError(name, "no points");
  if (cloud && in.normals.size() != 3 * V)
    throw InputError(name, "no faces and no normals: integral invariants need a mesh or an oriented point cloud "
                           "(normals pointing out of the solid; `mscale normals` estimates them)");
  // A closed mesh bounds its solid by parity; an open one (consistently oriented: SurfaceMesh
  // checks it) bounds the side its normals point away from, undefined past its boundary; a
  // point cloud is an open sheet of oriented disks.
  std::optional<mesh::SurfaceMesh> m;
  if (!cloud) m.emplace(in.size(), in.faces, name, mesh::SurfaceMesh::Isolated::Ignore);
  const Fill fill = !cloud && m->boundaryLoops().empty() ? Fill::Parity : Fill::Oriented;
  auto isolated = [&](size_t v) { return !cloud && m->isIsolated(v); };
  // Centred frame: the bounding-box centre at the origin (UTM-sized coordinates lose no digits).
  const Bounds3 box = in.bounds();
  const auto c = box.center();
  const auto& lo = box.min;
  const auto& hi = box.max;
  std::vector<double> P(3 * V);
  for (size_t i = 0; i < 3 * V; ++i) P[i] = in.positions[i] - c[i % 3];
  CurvatureField out;
  out.unitScale = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / 2;
  if (!(out.unitScale > 0)) throw InputError(name, "all vertices coincide");
  out.normalisedRadii = o.normalisedRadii;
  const size_t R = o.radii.size();
  out.vertices = V;
  out.estimates.resize(V * R);
  const std::vector<uint8_t> axisOf = rowAxisPerVertex(P, in);
  // Axis a's solid sees coordinates rotated cyclically so that axis a comes first.
  std::array<std::vector<double>, 3> rotated;
  for (int a = 0; a < 3; ++a) {
    rotated[size_t(a)].resize(3 * V);
    for (size_t v = 0; v < V; ++v)
      for (int k = 0; k < 3; ++k) rotated[size_t(a)][3 * v + size_t(k)] = P[3 * v + size_t((a + k) % 3)];
  }
  // Open meshes and clouds: where the balls reach past the boundary, the solid is unknown.
  std::vector<std::array<uint32_t, 2>> boundary;
  double spacing = 0;
  if (!cloud) {
    for (size_t e = 0; e < m->edgeCount(); ++e)
      if (m->isBoundaryEdge(e)) boundary.push_back(m->edge(e));
  } else {
    spacing = spatial::spacingOfPoints(P.data(), V);
    if (!(spacing > 0)) throw InputError(name, "too few distinct points to estimate the spacing");
    const std::vector<uint8_t> edge = cloudBoundary(P, in.normals, spacing);
    for (size_t v = 0; v < V; ++v)
      if (edge[v]) boundary.push_back({uint32_t(v), uint32_t(v)});
  }
  // Refused before any work: an engine the mesh cannot use, a radius past the unit box, a
  // lattice too large to hold.
  const bool vdb = o.engine == CurvatureOptions::Engine::OpenVdb;
  if (vdb && fill != Fill::Parity) throw InputError(name, "--engine vdb needs a closed mesh");
  // A cloud's rows are no closer than half the spacing: finer rows only resample the same disks.
  auto rowSpacing = [&](double r) { return cloud ? std::max(r / o.voxelsPerRadius, spacing / 2) : r / o.voxelsPerRadius; };
  std::vector<double> radii;  // absolute
  for (double ru : o.radii) {
    if (!(ru > 0) || !std::isfinite(ru)) throw UsageError("integralInvariantCurvature: radii must be positive");
    char what[256];
    if (o.normalisedRadii && ru > 2) {
      std::snprintf(what, sizeof what, "radius %g is larger than the unit box (radii in the input's units: --absolute)", ru);
      throw UsageError(what);
    }
    const double r = ru * (o.normalisedRadii ? out.unitScale : 1.0);
    radii.push_back(r);
    for (int a = 0; a < 3 && !vdb; ++a) {
      const auto [ny, nz] =
          SolidColumns::latticeSize(hi[(a + 1) % 3] - lo[(a + 1) % 3], hi[(a + 2) % 3] - lo[(a + 2) % 3], rowSpacing(r), r);
      if (double(ny) * double(nz) > SolidColumns::kMaxRows) {
        std::snprintf(what, sizeof what,
                      "radius %g%s needs a lattice of %zu x %zu rows at spacing r / %g, more than 4e8: use a larger "
                      "radius or fewer voxels per radius", ru, o.normalisedRadii ? " (unit box)" : "", ny, nz, o.voxelsPerRadius);
        throw UsageError(what);
      }
    }
  }
  std::array<std::vector<uint32_t>, 3> verticesOf;
  for (size_t v = 0; v < V; ++v)
    if (!isolated(v)) verticesOf[axisOf[v]].push_back(uint32_t(v));
  for (size_t ri = 0; ri < R; ++ri) {
    interrupter.check();
    const double r = radii[ri];
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<uint8_t> reachesBoundary = nearBoundary(P, boundary, r);
    size_t crossings = 0;
    if (vdb) {
      const VdbSolid solid(P, in.faces, r / o.voxelsPerRadius);
      tbb::parallel_for(size_t(0), V, [&](size_t v) {
        auto& e = out.estimates[v * R + ri];
        if (isolated(v)) {
          e.status = CurvatureStatus::EmptyBall;
          return;
        }
        e = curvatureFromMoments(solid.ballMoments({P[3 * v], P[3 * v + 1], P[3 * v + 2]}, r), r);
      });
    } else {
      for (int a = 0; a < 3; ++a) {
        const std::vector<double>& Q = rotated[size_t(a)];
        const SolidColumns solid = [&] {
          try {
            if (!cloud) return SolidColumns(Q, in.faces, rowSpacing(r), r, &verticesOf[size_t(a)], fill);
            // A cloud: disks of twice the spacing (they overlap, so a sheet has no gaps).
            std::vector<float> nq(3 * V);
            for (size_t v = 0; v < V; ++v)
              for (int k = 0; k < 3; ++k) nq[3 * v + size_t(k)] = in.normals[3 * v + size_t((a + k) % 3)];
            return SolidColumns(Q, nq, 2 * spacing, rowSpacing(r), r, &verticesOf[size_t(a)]);
          } catch (const NotWatertight& e) {
            throw InputError(name, e.what());
          }
        }();
        crossings += solid.crossingCount();
        tbb::parallel_for(size_t(0), V, [&](size_t v) {
          interrupter.check();  // a load per ball: Ctrl-C from Python stops within a second
          if (axisOf[v] != a) return;
          if (isolated(v)) {
            out.estimates[v * R + ri].status = CurvatureStatus::EmptyBall;
            return;
          }
          const BallMoments mo = unrotate(ballMoments(solid, {Q[3 * v], Q[3 * v + 1], Q[3 * v + 2]}, r), a);
          auto& e = out.estimates[v * R + ri];
          e = curvatureFromMoments(mo, r);
          if (e.status == CurvatureStatus::Ok && (mo.undefinedRows > 0 || reachesBoundary[v]))
            e.status = CurvatureStatus::Unreliable;
        });
      }
    }
    out.radii.push_back(r);
    out.crossings.push_back(crossings);
    out.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (onRadius) onRadius(ri + 1);
  }
  return out;
}

CurvatureField integralInvariantCurvature(const RunContext& context, const PointSet& in, const std::string& name,
                                          const CurvatureOptions& o, const std::function<void(size_t)>& onRadius) {
  return context.run([&] { return curvatureInArena(context.interrupter(), in, name, o, onRadius); });
}

}  // namespace mscale::volume
