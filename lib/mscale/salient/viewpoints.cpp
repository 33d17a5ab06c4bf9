#include "mscale/salient/viewpoints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include "mscale/core/error.h"

namespace mscale::salient {

std::vector<std::array<double, 3>> fibonacciSphere(size_t n) {
  std::vector<std::array<double, 3>> d(n);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (size_t i = 0; i < n; ++i) {
    const double z = 1 - (2 * double(i) + 1) / double(n), r = std::sqrt(std::max(0.0, 1 - z * z));
    d[i] = {r * std::cos(golden * double(i)), r * std::sin(golden * double(i)), z};
  }
  return d;
}

namespace {
std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
std::array<double, 3> unit(std::array<double, 3> a) {
  const double l = std::hypot(a[0], a[1], a[2]);
  return {a[0] / l, a[1] / l, a[2] / l};
}
}  // namespace

std::array<double, 3> UpAxis::vector() const {
  std::array<double, 3> v = {0, 0, 0};
  v[size_t(axis)] = double(sign);
  return v;
}

std::string UpAxis::name() const { return std::string(sign > 0 ? "+" : "-") + "xyz"[axis]; }

std::optional<UpAxis> parseUpAxis(const std::string& spec) {
  if (spec == "auto") return std::nullopt;
  std::string s = spec;
  int sign = 1;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) sign = s[0] == '-' ? -1 : 1, s.erase(0, 1);
  if (s.size() == 1 && s[0] >= 'x' && s[0] <= 'z') return UpAxis{s[0] - 'x', sign};
  throw UsageError("--up " + spec + ": expected x, y, z (optionally signed, e.g. -z) or auto");
}

AutoUp autoUpAxis(const PointSet& mesh) {
  // Second moments of the surface about its area centroid, each triangle's area shared by its
  // three vertices.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double area = 0;
  std::vector<double> w(mesh.size(), 0.0);
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a(mesh.position(f[0])), b(mesh.position(f[1])), d(mesh.position(f[2]));
    const double A = 0.5 * (b - a).cross(d - a).norm();
    for (int k = 0; k < 3; ++k) w[f[size_t(k)]] += A / 3;
    area += A;
  }
  AutoUp out;
  if (!(area > 0)) return out;
  for (size_t v = 0; v < mesh.size(); ++v) c += w[v] * Eigen::Vector3d(mesh.position(v));
  c /= area;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (size_t v = 0; v < mesh.size(); ++v) {
    const Eigen::Vector3d q = Eigen::Vector3d(mesh.position(v)) - c;
    M += w[v] * q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M / area);
  const Eigen::Vector3d major = es.eigenvectors().col(2);
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(major[k]) > std::fabs(major[axis])) axis = k;
  if (es.eigenvalues()[2] >= 1.5 * es.eigenvalues()[1] && std::fabs(major[axis]) >= std::cos(30 * M_PI / 180)) {
    out.up = {axis, 1};
    out.fromPrincipalAxis = true;
  }
  return out;
}

Camera::Camera(const std::array<double, 3>& c, double r, const std::array<double, 3>& d, int res,
               const std::array<double, 3>& upHint)
    : centre(c), radius(r), resolution(res) {
  forward = unit({-d[0], -d[1], -d[2]});
  std::array<double, 3> worldUp = unit(upHint);
  if (std::fabs(forward[0] * worldUp[0] + forward[1] * worldUp[1] + forward[2] * worldUp[2]) > 0.99) {
    size_t axis = 0;
    for (size_t k = 1; k < 3; ++k)
      if (std::fabs(worldUp[k]) > std::fabs(worldUp[axis])) axis = k;
    worldUp = {0, 0, 0};
    worldUp[(axis + 2) % 3] = 1;
  }
  right = unit(cross(forward, worldUp));
  up = cross(right, forward);
}

std::array<double, 3> Camera::project(const double* p) const {
  const double q[3] = {p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]};
  const double s = double(resolution) / (2 * radius);
  const double x = (q[0] * right[0] + q[1] * right[1] + q[2] * right[2]) * s + resolution / 2.0;
  const double y = -(q[0] * up[0] + q[1] * up[1] + q[2] * up[2]) * s + resolution / 2.0;
  return {x, y, q[0] * forward[0] + q[1] * forward[1] + q[2] * forward[2]};
}

namespace {
/// Calls visit(pixel, depth, face) for each pixel centre a face covers.
template <class Visit>
void rasterise(const PointSet& mesh, const Camera& cam, const std::vector<std::array<double, 3>>& proj, Visit visit) {
  const int R = cam.resolution;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& a = proj[mesh.faces[f][0]];
    const auto& b = proj[mesh.faces[f][1]];
    const auto& c = proj[mesh.faces[f][2]];
    const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area == 0) continue;
    const int x0 = std::max(0, int(std::ceil(std::min({a[0], b[0], c[0]}) - 0.5)));
    const int x1 = std::min(R - 1, int(std::floor(std::max({a[0], b[0], c[0]}) - 0.5)));
    const int y0 = std::max(0, int(std::ceil(std::min({a[1], b[1], c[1]}) - 0.5)));
    const int y1 = std::min(R - 1, int(std::floor(std::max({a[1], b[1], c[1]}) - 0.5)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b[0] - px) * (c[1] - py) - (b[1] - py) * (c[0] - px)) / area;
        const double w1 = ((c[0] - px) * (a[1] - py) - (c[1] - py) * (a[0] - px)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        visit(size_t(y) * size_t(R) + size_t(x), w0 * a[2] + w1 * b[2] + w2 * c[2], f);
      }
  }
}

std::vector<std::array<double, 3>> projectAll(const PointSet& mesh, const Camera& cam) {
  std::vector<std::array<double, 3>> p(mesh.size());
  for (size_t v = 0; v < mesh.size(); ++v) p[v] = cam.project(&mesh.positions[3 * v]);
  return p;
}
}  // namespace

std::vector<double> depthBuffer(const PointSet& mesh, const Camera& cam) {
  std::vector<double> z(size_t(cam.resolution) * size_t(cam.resolution), std::numeric_limits<double>::infinity());
  rasterise(mesh, cam, projectAll(mesh, cam), [&](size_t px, double depth, size_t) { z[px] = std::min(z[px], depth); });
  return z;
}

std::vector<uint8_t> visibleVertices(const PointSet& mesh, const Camera& cam, double tolerance) {
  const auto proj = projectAll(mesh, cam);
  std::vector<double> z(size_t(cam.resolution) * size_t(cam.resolution), std::numeric_limits<double>::infinity());
  rasterise(mesh, cam, proj, [&](size_t px, double depth, size_t) { z[px] = std::min(z[px], depth); });
  const double pixel = 2 * cam.radius / double(cam.resolution);
  std::vector<uint8_t> vis(mesh.size(), 0);
  const int R = cam.resolution;
  for (size_t v = 0; v < mesh.size(); ++v) {
    const int x = int(std::floor(proj[v][0])), y = int(std::floor(proj[v][1]));
    if (x < 0 || y < 0 || x >= R || y >= R) continue;
    // The nearest covered pixel of the 3 x 3 block: a vertex sits on pixel corners' edges.
    double best = std::numeric_limits<double>::infinity();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (x + dx >= 0 && y + dy >= 0 && x + dx < R && y + dy < R)
          best = std::min(best, z[size_t(y + dy) * size_t(R) + size_t(x + dx)]);
    vis[v] = proj[v][2] <= best + tolerance * pixel;
  }
  return vis;
}

std::pair<std::array<double, 3>, double> boundingBall(const PointSet& mesh) {
  const std::array<double, 3> c = mesh.bounds().center();
  double r = 0;
  for (size_t v = 0; v < mesh.size(); ++v) {
    const double* p = &mesh.positions[3 * v];
    r = std::max(r, std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]));
  }
  return {c, r * 1.02};
}

ViewVisibility viewVisibility(const PointSet& mesh, size_t n, int resolution) {
  ViewVisibility out;
  out.directions = fibonacciSphere(n);
  out.visible.resize(n);
  const auto [c, r] = boundingBall(mesh);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    out.visible[i] = visibleVertices(mesh, Camera(c, r, out.directions[i], resolution));
  });
  return out;
}

ViewRanking rankViewpoints(const ViewVisibility& views, const std::vector<double>& sal) {
  ViewRanking out;
  const size_t n = views.directions.size();
  out.directions = views.directions;
  out.score.assign(n, 0.0);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {  // each view's sum in vertex order: thread-count independent
    const auto& vis = views.visible[i];
    double s = 0;
    for (size_t v = 0; v < vis.size(); ++v)
      if (vis[v]) s += sal[v];
    out.score[i] = s;
  });
  out.order.resize(n);
  std::iota(out.order.begin(), out.order.end(), 0u);
  std::stable_sort(out.order.begin(), out.order.end(), [&](uint32_t a, uint32_t b) { return out.score[a] > out.score[b]; });
  return out;
}

std::vector<uint8_t> renderView(const PointSet& mesh, const std::vector<uint8_t>& rgb, const Camera& cam) {
  const size_t R = size_t(cam.resolution);
  std::vector<double> z(R * R, std::numeric_limits<double>::infinity());
  std::vector<int64_t> face(R * R, -1);
  rasterise(mesh, cam, projectAll(mesh, cam), [&](size_t px, double depth, size_t f) {
    if (depth < z[px]) z[px] = depth, face[px] = int64_t(f);
  });
  std::vector<uint8_t> img(3 * R * R, 255);
  for (size_t px = 0; px < R * R; ++px) {
    if (face[px] < 0) continue;
    const auto& t = mesh.faces[size_t(face[px])];
    const double* a = &mesh.positions[3 * size_t(t[0])];
    const double* b = &mesh.positions[3 * size_t(t[1])];
    const double* c = &mesh.positions[3 * size_t(t[2])];
    const auto n = unit(cross({b[0] - a[0], b[1] - a[1], b[2] - a[2]}, {c[0] - a[0], c[1] - a[1], c[2] - a[2]}));
    const double shade = 0.25 + 0.75 * std::fabs(n[0] * cam.forward[0] + n[1] * cam.forward[1] + n[2] * cam.forward[2]);
    for (int k = 0; k < 3; ++k) {
      const double col = (double(rgb[3 * t[0] + size_t(k)]) + rgb[3 * t[1] + size_t(k)] + rgb[3 * t[2] + size_t(k)]) / 3;
      img[3 * px + size_t(k)] = uint8_t(std::clamp(col * shade, 0.0, 255.0));
    }
  }
  return img;
}

}  // namespace mscale::salient
