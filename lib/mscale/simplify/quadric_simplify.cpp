#include "mscale/simplify/quadric_simplify.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

namespace mscale::simplify {

namespace {
using Vec3 = Eigen::Vector3d;

/// The quadric v^T A v + 2 b.v + c of a sum of squared plane distances.
struct Quadric {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  double c = 0;
  void addPlane(const Vec3& n, double d, double w) {
    A += w * n * n.transpose();
    b += w * d * n;
    c += w * d * d;
  }
  Quadric& operator+=(const Quadric& o) {
    A += o.A, b += o.b, c += o.c;
    return *this;
  }
  Quadric& operator*=(double w) {
    A *= w, b *= w, c *= w;
    return *this;
  }
  double cost(const Vec3& x) const { return std::max(0.0, x.dot(A * x) + 2 * b.dot(x) + c); }
};

struct Candidate {
  double cost;
  uint32_t u, v;
  uint32_t stampU, stampV;
  Vec3 x;
  bool operator>(const Candidate& o) const { return std::tie(cost, u, v) > std::tie(o.cost, o.u, o.v); }
};

class Collapser {
 public:
  Collapser(const std::vector<double>& positions, const mesh::SurfaceMesh& m, const SimplifyOptions& o) : m_(m) {
    const size_t V = m.vertexCount();
    for (size_t v = 0; v < V; ++v) origin_ += Vec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
    origin_ /= double(std::max<size_t>(V, 1));
    p_.resize(V);
    for (size_t v = 0; v < V; ++v) p_[v] = Vec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]) - origin_;
    faces_.resize(m.faceCount());
    alive_.assign(m.faceCount(), 1);
    vf_.resize(V);
    boundary_.resize(V);
    for (size_t f = 0; f < m.faceCount(); ++f) faces_[f] = m.face(f);
    for (size_t v = 0; v < V; ++v) vf_[v] = m.vertexFaces(v), boundary_[v] = m.isBoundaryVertex(v);
    Q_.resize(V);
    for (size_t f = 0; f < m.faceCount(); ++f) {
      const Vec3 n2 = normal(faces_[f]);
      const double area2 = n2.norm();
      if (!(area2 > 0)) continue;
      const Vec3 n = n2 / area2;
      for (uint32_t v : faces_[f]) Q_[v].addPlane(n, -n.dot(p_[faces_[f][0]]), area2 / 2);  // area-weighted
    }
    for (size_t e = 0; e < m.edgeCount(); ++e) {
      if (!m.isBoundaryEdge(e)) continue;
      const auto& ij = m.edge(e);
      const Vec3 edge = p_[ij[1]] - p_[ij[0]];
      const Vec3 np = edge.cross(normal(faces_[m.edgeFaces(e)[0]]));
      if (!(np.norm() > 0)) continue;
      const Vec3 n = np.normalized();
      for (uint32_t v : ij) Q_[v].addPlane(n, -n.dot(p_[ij[0]]), o.boundaryWeight * edge.squaredNorm());
    }
    if (!o.vertexWeights.empty())
      for (size_t v = 0; v < V; ++v) Q_[v] *= o.vertexWeights[v];
    stamp_.assign(V, 0);
    refused_.resize(V);
    for (size_t e = 0; e < m.edgeCount(); ++e) push(m.edge(e)[0], m.edge(e)[1]);
    faceCount_ = m.faceCount();
  }

  void run(size_t target, SimplifyResult& out) {
    while (faceCount_ > target && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (!vf_[c.u].size() || !vf_[c.v].size() || stamp_[c.u] != c.stampU || stamp_[c.v] != c.stampV) continue;
      if (!collapse(c.u, c.v, c.x)) {
        // Refused now; it may become allowed when its neighbourhood changes (see collapse()).
        refused_[c.u].push_back(c.v);
        ++out.rejected;
        continue;
      }
      ++out.collapses;
    }
    std::vector<uint32_t> index(p_.size(), UINT32_MAX);
    for (size_t f = 0; f < faces_.size(); ++f) {
      if (!alive_[f]) continue;
      Triangle t;
      for (int k = 0; k < 3; ++k) {
        uint32_t& id = index[faces_[f][size_t(k)]];
        if (id == UINT32_MAX) {
          id = uint32_t(out.positions.size() / 3);
          const Vec3 q = p_[faces_[f][size_t(k)]] + origin_;
          out.positions.insert(out.positions.end(), {q.x(), q.y(), q.z()});
        }
        t[size_t(k)] = id;
      }
      out.faces.push_back(t);
    }
  }

 private:
  Vec3 normal(const Triangle& t) const { return (p_[t[1]] - p_[t[0]]).cross(p_[t[2]] - p_[t[0]]); }

  void push(uint32_t u, uint32_t v) {
    if (u > v) std::swap(u, v);
    Quadric q = Q_[u];
    q += Q_[v];
    // Placement: the quadric's minimiser when A is well conditioned, else the best of u, v and
    // the midpoint (QSlim's fallbacks).
    Vec3 best = p_[u];
    double cost = q.cost(p_[u]);
    for (const Vec3& x : {Vec3(p_[v]), Vec3((p_[u] + p_[v]) / 2)})
      if (q.cost(x) < cost) cost = q.cost(x), best = x;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(q.A);
    const double lmax = eig.eigenvalues().cwiseAbs().maxCoeff();
    if (lmax > 0 && eig.eigenvalues().cwiseAbs().minCoeff() > 1e-8 * lmax) {
      const Vec3 x = q.A.ldlt().solve(-q.b);
      // A minimiser far beyond the edge is a poorly determined one: keep the fallback then.
      const double reach = (p_[u] - p_[v]).norm();
      if (x.allFinite() && (x - (p_[u] + p_[v]) / 2).norm() < 2 * reach + 1e-300 && q.cost(x) <= cost)
        cost = q.cost(x), best = x;
    }
    heap_.push({cost, u, v, stamp_[u], stamp_[v], best});
  }

  bool collapse(uint32_t u, uint32_t v, const Vec3& x) {
    // Faces on the edge uv, and the link condition.
    std::vector<uint32_t> shared, apex;
    for (uint32_t f : vf_[u])
      if (std::find(faces_[f].begin(), faces_[f].end(), v) != faces_[f].end()) {
        shared.push_back(f);
        for (uint32_t w : faces_[f])
          if (w != u && w != v) apex.push_back(w);
      }
    if (shared.empty()) return false;
    if (shared.size() == 2 && boundary_[u] && boundary_[v]) return false;
    auto neighbours = [&](uint32_t a) {
      std::vector<uint32_t> n;
      for (uint32_t f : vf_[a])
        for (uint32_t w : faces_[f])
          if (w != a) n.push_back(w);
      std::sort(n.begin(), n.end());
      n.erase(std::unique(n.begin(), n.end()), n.end());
      return n;
    };
    const auto nu = neighbours(u), nv = neighbours(v);
    std::vector<uint32_t> common;
    std::set_intersection(nu.begin(), nu.end(), nv.begin(), nv.end(), std::back_inserter(common));
    std::sort(apex.begin(), apex.end());
    if (common != apex) return false;
    if (nu.size() + nv.size() - common.size() - 2 < 3) return false;  // would leave a vertex with < 3 neighbours
    // Face flips, over the faces that stay.
    for (uint32_t a : {u, v})
      for (uint32_t f : vf_[a]) {
        if (std::find(shared.begin(), shared.end(), f) != shared.end()) continue;
        Triangle t = faces_[f];
        const Vec3 before = normal(t);
        Vec3 q[3];
        for (int k = 0; k < 3; ++k) q[k] = (t[size_t(k)] == u || t[size_t(k)] == v) ? x : p_[t[size_t(k)]];
        const Vec3 after = (q[1] - q[0]).cross(q[2] - q[0]);
        if (!(after.dot(before) > 0)) return false;
      }
    for (uint32_t f : shared) {
      alive_[f] = 0, --faceCount_;
      for (uint32_t w : faces_[f])
        if (w != u && w != v) vf_[w].erase(std::find(vf_[w].begin(), vf_[w].end(), f));
    }
    std::vector<uint32_t> merged;
    for (uint32_t a : {u, v})
      for (uint32_t f : vf_[a]) {
        if (!alive_[f]) continue;
        for (uint32_t& w : faces_[f])
          if (w == v) w = u;
        merged.push_back(f);
      }
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    vf_[u] = std::move(merged);
    vf_[v].clear();
    boundary_[u] = boundary_[u] || boundary_[v];
    p_[u] = x;
    Q_[u] += Q_[v];
    ++stamp_[u];
    ++stamp_[v];
    const auto ring = neighbours(u);
    for (uint32_t w : ring) push(u, w);
    // Refused collapses next to the change get another chance: the link condition and the face
    // flips of an edge depend on its neighbours.
    for (uint32_t a : ring) {
      std::vector<uint32_t> again;
      again.swap(refused_[a]);
      for (uint32_t b : again)
        if (!vf_[a].empty() && !vf_[b].empty() && b != u) push(a, b);
    }
    refused_[u].clear();
    refused_[v].clear();
    return true;
  }

  const mesh::SurfaceMesh& m_;
  Vec3 origin_ = Vec3::Zero();
  std::vector<Vec3> p_;
  std::vector<Triangle> faces_;
  std::vector<uint8_t> alive_, boundary_;
  std::vector<std::vector<uint32_t>> vf_;
  std::vector<Quadric> Q_;
  std::vector<uint32_t> stamp_;
  std::vector<std::vector<uint32_t>> refused_;  // per vertex: the other ends of refused collapses
  size_t faceCount_ = 0;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap_;
};

/// Distance from p to triangle abc (Ericson, Real-Time Collision Detection §5.1.5).
double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}
}  // namespace

SimplifyResult simplifyByQuadrics(const std::vector<double>& positions, const mesh::SurfaceMesh& mesh,
                                  const SimplifyOptions& options) {
  SimplifyResult out;
  Collapser c(positions, mesh, options);
  c.run(options.targetFaces, out);
  return out;
}

double meanDistanceToMesh(const std::vector<double>& points, const std::vector<double>& positions,
                          const std::vector<Triangle>& faces) {
  auto at = [](const std::vector<double>& xyz, size_t i) { return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
  const size_t n = points.size() / 3;
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 p = at(points, i);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : faces) best = std::min(best, pointTriangleDistance(p, at(positions, t[0]), at(positions, t[1]), at(positions, t[2])));
    sum += best;
  }
  return n ? sum / double(n) : 0.0;
}

}  // namespace mscale::simplify
