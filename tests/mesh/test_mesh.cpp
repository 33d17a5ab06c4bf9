// Mesh connectivity and intrinsic geometry: Euler characteristic and Gauss-Bonnet on real
// meshes, angles from lengths against the embedding, linear precision of the cotangent
// Laplacian, mixed areas, and clear errors for meshes that are not oriented 2-manifolds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "mscale/core/error.h"
#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "mscale/mesh/intrinsic_geometry.h"
#include "mscale/mesh/surface_mesh.h"
#include "support/test_support.h"

using namespace mscale;
using namespace mscale::mesh;

namespace {
/// An n x n grid of unit squares split into triangles, on the plane z = 0 (optionally bent).
void grid(int n, std::vector<double>& xyz, std::vector<Triangle>& faces, double bend = 0) {
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      // A slight irregular jitter in the plane keeps the triangles generic.
      const double jx = 0.2 * std::sin(1.7 * x + 2.3 * y), jy = 0.2 * std::cos(1.1 * x - 0.7 * y);
      const double px = x + (x > 0 && x < n ? jx : 0), py = y + (y > 0 && y < n ? jy : 0);
      xyz.insert(xyz.end(), {px, py, bend * (px * px - py * py)});
    }
  auto id = [n](int x, int y) { return uint32_t(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      faces.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      faces.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
}

double gaussBonnetDefect(const IntrinsicGeometry& g) {
  double sum = 0;
  for (size_t v = 0; v < g.mesh().vertexCount(); ++v) sum += g.angleDeficit(v);
  return sum - 2 * M_PI * double(g.mesh().eulerCharacteristic());
}
}  // namespace

TEST(SurfaceMesh, GridHasOneBoundaryLoopAndEulerCharacteristicOne) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  grid(6, xyz, f);
  const SurfaceMesh m(xyz.size() / 3, f, "grid");
  EXPECT_EQ(m.eulerCharacteristic(), 1);
  ASSERT_EQ(m.boundaryLoops().size(), 1u);
  EXPECT_EQ(m.boundaryLoops()[0].size(), 24u);
  EXPECT_EQ(m.edgeCount(), size_t(6 * 7 * 2 + 36));
}

TEST(SurfaceMesh, RealMeshesGaussBonnetAndTopology) {
  // Gauss-Bonnet: the angle deficits (interior) plus the boundary turning (pi - angles) sum to
  // 2 pi chi for any triangulation: an exact identity, so only rounding remains.
  struct Case {
    const char* file;
    long long chi;   // measured once and kept (2026-12-12): 2 - 2g - b
    size_t loops, isolated;
  };
  // bun_zipper: genus 0 with 5 holes in its base, and 1,113 isolated vertices (ignored).
  for (const Case& c : {Case{"meshes/bun_zipper.ply", -3, 5, 1113}, Case{"meshes/armadillo_50k.obj", 2, 0, 0},
                        Case{"faces/neutral.ply", 0, 2, 0}, Case{"meshes/gargoyle_10k.off", 2, 0, 0}}) {
    MSCALE_REQUIRE_DATA(path, c.file);
    const PointSet p = io::readScan(path);
    const SurfaceMesh m(p.size(), p.faces, path, SurfaceMesh::Isolated::Ignore);
    EXPECT_EQ(m.eulerCharacteristic(), c.chi) << c.file;
    EXPECT_EQ(m.boundaryLoops().size(), c.loops) << c.file;
    EXPECT_EQ(m.isolatedCount(), c.isolated) << c.file;
    const IntrinsicGeometry g(m, edgeLengths(m, p.positions));
    EXPECT_NEAR(gaussBonnetDefect(g), 0.0, 1e-8) << c.file;
    double total = 0, mixed = 0;
    for (size_t f = 0; f < m.faceCount(); ++f) total += g.faceArea(f);
    for (size_t v = 0; v < m.vertexCount(); ++v) mixed += g.mixedArea(v);
    EXPECT_NEAR(mixed, total, 1e-9 * total) << c.file;
  }
}

TEST(IntrinsicGeometry, AnglesFromLengthsMatchTheEmbedding) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  grid(8, xyz, f, 0.05);
  const SurfaceMesh m(xyz.size() / 3, f, "grid");
  const IntrinsicGeometry g(m, edgeLengths(m, xyz));
  double worst = 0;
  for (size_t i = 0; i < m.faceCount(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double* p = &xyz[3 * m.face(i)[size_t(c)]];
      const double* q = &xyz[3 * m.face(i)[size_t((c + 1) % 3)]];
      const double* r = &xyz[3 * m.face(i)[size_t((c + 2) % 3)]];
      const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, w[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
      const double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double angle = std::atan2(std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]),
                                      u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
      worst = std::max(worst, std::fabs(angle - g.cornerAngle(i, c)));
    }
  EXPECT_LT(worst, 1e-12);
  // Area against the cross product.
  const double* a = &xyz[3 * m.face(3)[0]];
  const double* b = &xyz[3 * m.face(3)[1]];
  const double* c = &xyz[3 * m.face(3)[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  EXPECT_NEAR(g.faceArea(3), 0.5 * std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), 1e-14);
}

TEST(IntrinsicGeometry, FlatMeshHasNoCurvatureAndTheLaplacianOfALinearFunctionVanishes) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  grid(10, xyz, f);
  const SurfaceMesh m(xyz.size() / 3, f, "grid");
  const IntrinsicGeometry g(m, edgeLengths(m, xyz));
  std::vector<double> lin(m.vertexCount());
  for (size_t v = 0; v < m.vertexCount(); ++v) lin[v] = 2 * xyz[3 * v] - 3 * xyz[3 * v + 1] + 1;
  const auto L = g.laplacian(lin);
  for (size_t v = 0; v < m.vertexCount(); ++v) {
    if (m.isBoundaryVertex(v)) continue;
    EXPECT_NEAR(g.angleDeficit(v), 0.0, 1e-12) << v;
    EXPECT_NEAR(L[v], 0.0, 1e-10) << v;
  }
  // And the Laplacian of |x|^2 is 4 in the plane (mixed areas, interior vertices).
  std::vector<double> sq(m.vertexCount());
  for (size_t v = 0; v < m.vertexCount(); ++v) sq[v] = xyz[3 * v] * xyz[3 * v] + xyz[3 * v + 1] * xyz[3 * v + 1];
  const auto Lsq = g.laplacian(sq);
  double mean = 0;
  size_t count = 0;
  for (size_t v = 0; v < m.vertexCount(); ++v)
    if (!m.isBoundaryVertex(v)) mean += Lsq[v], ++count;
  EXPECT_NEAR(mean / double(count), 4.0, 0.05);
  auto broken = edgeLengths(m, xyz);
  broken[0] = 100;  // breaks the triangle inequality of the faces at edge 0
  EXPECT_THROW(IntrinsicGeometry(m, broken), mscale::mesh::DegenerateFace);
}

TEST(SurfaceMesh, BadMeshesGetErrorsNamingTheProblem) {
  auto expectError = [](size_t n, std::vector<Triangle> f, const std::string& words) {
    try {
      SurfaceMesh m(n, f, "bad.ply");
      ADD_FAILURE() << "accepted a mesh that should fail with: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.ply"), std::string::npos) << e.what();
    }
  };
  expectError(3, {}, "no faces");
  expectError(3, {{0, 1, 5}}, "out of range");
  expectError(3, {{0, 1, 1}}, "degenerate");
  expectError(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}, "more than two faces");
  expectError(4, {{0, 1, 2}, {0, 1, 3}}, "inconsistent orientation");
  expectError(4, {{0, 1, 2}}, "isolated");
  EXPECT_EQ(SurfaceMesh(4, {{0, 1, 2}}, "ok", SurfaceMesh::Isolated::Ignore).eulerCharacteristic(), 1);
  // Bowtie: two triangles sharing only vertex 0.
  expectError(5, {{0, 1, 2}, {0, 3, 4}}, "non-manifold vertex");
}

// --- geodesic balls and the degenerate-angle extension ---
#include "mscale/mesh/geodesic_ball.h"

namespace {
/// A planar grid of n x n squares of side h, jittered, each split along alternating diagonals.
void grid(int n, double h, double jitter, std::vector<double>& xyz, std::vector<Triangle>& f) {
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      const bool edge = x == 0 || y == 0 || x == n || y == n;
      const double jx = edge ? 0 : jitter * std::sin(12.9898 * x + 78.233 * y);
      const double jy = edge ? 0 : jitter * std::cos(4.1414 * x + 3.7 * y);
      xyz.insert(xyz.end(), {h * (x + jx), h * (y + jy), 0.0});
    }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n) + 1, d = c + 1;
      if ((x + y) % 2) f.push_back({a, b, d}), f.push_back({a, d, c});
      else f.push_back({a, b, c}), f.push_back({b, d, c});
    }
}
}  // namespace

TEST(GeodesicBall, FastMarchingOnAPlaneIsCloseToEuclideanAndBeatsDijkstra) {
  std::vector<double> xyz;
  std::vector<Triangle> f;
  grid(40, 0.1, 0.15, xyz, f);
  const SurfaceMesh m(xyz.size() / 3, f, "grid");
  const IntrinsicGeometry g(m, edgeLengths(m, xyz));
  GeodesicBall ball(g);
  const uint32_t source = 20 * 41 + 20;
  const double R = 1.5;
  const auto& b = ball.compute(source, R);
  double worst = 0, mean = 0;
  size_t n = 0;
  for (const auto& [v, d] : b) {
    const double ex = std::hypot(xyz[3 * v] - xyz[3 * source], xyz[3 * v + 1] - xyz[3 * source + 1]);
    EXPECT_LE(d, R);
    if (ex < 0.3) continue;  // the point source's own first-order error
    worst = std::max(worst, std::fabs(d - ex) / ex), mean += std::fabs(d - ex) / ex, ++n;
  }
  mean /= double(n);
  // Every vertex within R (by Euclidean distance less a margin) is in the ball.
  size_t inside = 0;
  for (size_t v = 0; v < m.vertexCount(); ++v)
    if (std::hypot(xyz[3 * v] - xyz[3 * source], xyz[3 * v + 1] - xyz[3 * source + 1]) < 0.95 * R) ++inside;
  size_t ballInside = 0;
  for (const auto& [v, d] : b)
    if (std::hypot(xyz[3 * v] - xyz[3 * source], xyz[3 * v + 1] - xyz[3 * source + 1]) < 0.95 * R) ++ballInside;
  EXPECT_EQ(ballInside, inside);
  // The edge-graph distance (Dijkstra) as the baseline fast marching must beat clearly.
  std::vector<double> dj(m.vertexCount(), 1e300);
  std::vector<std::pair<double, uint32_t>> heap = {{0.0, source}};
  dj[source] = 0;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [d, v] = heap.back();
    heap.pop_back();
    if (d > dj[v]) continue;
    for (size_t e = 0; e < m.edgeCount(); ++e) {
      const auto& ij = m.edge(e);
      if (ij[0] != v && ij[1] != v) continue;
      const uint32_t w = ij[0] == v ? ij[1] : ij[0];
      if (d + g.length(e) < dj[w]) dj[w] = d + g.length(e), heap.push_back({dj[w], w}), std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  }
  double djMean = 0;
  for (const auto& [v, d] : b) {
    const double ex = std::hypot(xyz[3 * v] - xyz[3 * source], xyz[3 * v + 1] - xyz[3 * source + 1]);
    if (ex >= 0.3) djMean += std::fabs(dj[v] - ex) / ex;
  }
  djMean /= double(n);
  // Measured 2026-12-12: fast marching mean 2.6%, worst 11.8% (near the source, where a
  // point source is far from a planar wave); Dijkstra mean 6.0%.
  EXPECT_LT(mean, 0.5 * djMean) << djMean;
  EXPECT_LT(mean, 0.03) << worst;
  // Sorted by distance, and the source first.
  EXPECT_EQ(b.front().first, source);
  for (size_t i = 1; i < b.size(); ++i) EXPECT_GE(b[i].second, b[i - 1].second);
}

TEST(IntrinsicGeometry, DegenerateAngleExtensionKeepsGaussBonnet) {
  // Two faces sharing an edge; the lengths of one break its triangle inequality.
  const std::vector<Triangle> f = {{0, 1, 2}, {0, 2, 3}};
  const SurfaceMesh m(4, f, "pair");
  std::vector<double> l(m.edgeCount(), 1.0);
  for (size_t e = 0; e < m.edgeCount(); ++e)
    if (m.edge(e) == std::array<uint32_t, 2>{1, 2}) l[e] = 2.5;  // 2.5 > 1 + 1
  EXPECT_THROW(IntrinsicGeometry(m, l), mscale::mesh::DegenerateFace);
  const IntrinsicGeometry g(m, l, IntrinsicGeometry::Degenerate::Extend);
  EXPECT_EQ(g.degenerateCount(), 1u);
  EXPECT_TRUE(g.isDegenerate(0));
  EXPECT_EQ(g.faceArea(0), 0.0);
  EXPECT_DOUBLE_EQ(g.cornerAngle(0, 0), M_PI);  // opposite the long edge 1-2
  double total = 0;
  for (size_t v = 0; v < 4; ++v) total += g.angleDeficit(v);
  EXPECT_NEAR(total, 2 * M_PI * double(m.eulerCharacteristic()), 1e-12);
  EXPECT_TRUE(std::isfinite(g.cotanWeight(0)));
}
