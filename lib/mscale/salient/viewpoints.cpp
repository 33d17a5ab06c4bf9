#include "mscale/salient/viewpoints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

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

namespace {
using Point2 = std::array<double, 2>;

double turn(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/// Andrew's monotone chain, counter-clockwise, collinear points dropped.
std::vector<Point2> convexHull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Point2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && turn(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double polygonArea(const std::vector<Point2>& h) {
  double a = 0;
  for (size_t i = 0; i < h.size(); ++i) a += h[i][0] * h[(i + 1) % h.size()][1] - h[(i + 1) % h.size()][0] * h[i][1];
  return std::fabs(a) / 2;
}

bool insideConvex(const std::vector<Point2>& h, const Point2& c) {
  if (h.size() < 3) return false;
  for (size_t i = 0; i < h.size(); ++i)
    if (turn(h[i], h[(i + 1) % h.size()], c) < 0) return false;
  return true;
}
}  // namespace

AutoUp autoUpAxis(const PointSet& mesh) {
  AutoUp out;
  const size_t V = mesh.size();
  if (V == 0) return out;
  const Bounds3 b = mesh.bounds();
  const std::array<double, 3> bc = b.center();
  // The solid's centroid (tetrahedra from the box centre: the sign of the orientation cancels);
  // the vertex mean when the mesh encloses no volume.
  double vol6 = 0, c[3] = {0, 0, 0};
  for (const auto& f : mesh.faces) {
    double q[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) q[i][k] = mesh.position(f[size_t(i)])[k] - bc[size_t(k)];
    const double v6 = q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) - q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                      q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
    vol6 += v6;
    for (int k = 0; k < 3; ++k) c[k] += v6 * (q[0][k] + q[1][k] + q[2][k]) / 4;
  }
  const double ext[3] = {b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]};
  if (std::fabs(vol6) > 1e-12 * 6 * ext[0] * ext[1] * ext[2]) {
    for (int k = 0; k < 3; ++k) c[k] /= vol6;
  } else {
    for (int k = 0; k < 3; ++k) c[k] = 0;
    for (size_t v = 0; v < V; ++v)
      for (int k = 0; k < 3; ++k) c[k] += (mesh.position(v)[k] - bc[size_t(k)]) / double(V);
  }
  struct Side {
    double support;
    bool stable;
  };
  auto side = [&](int axis, int sign) -> Side {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    if (!(ext[axis] > 0) || !(ext[u] > 0) || !(ext[w] > 0)) return {0, false};
    std::vector<Point2> bottom;
    for (size_t v = 0; v < V; ++v) {
      const double* p = mesh.position(v);
      const double height = sign > 0 ? p[axis] - b.min[size_t(axis)] : b.max[size_t(axis)] - p[axis];
      if (height <= 0.02 * ext[axis]) bottom.push_back({p[u] - bc[size_t(u)], p[w] - bc[size_t(w)]});
    }
    const auto hull = convexHull(std::move(bottom));
    return {polygonArea(hull) / (ext[u] * ext[w]), insideConvex(hull, {c[u], c[w]})};
  };
  out.supportY = side(1, 1).support;
  out.support = out.supportY;
  double best = 3 * out.supportY;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {1, -1}) {
      if (axis == 1 && sign == 1) continue;
      const Side s = side(axis, sign);
      if (s.stable && s.support > best) {
        best = s.support;
        out.up = {axis, sign};
        out.support = s.support;
        out.convention = false;
      }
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
  const auto ball = boundingBall(mesh);
  const auto c = ball.first;
  const double r = ball.second;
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
