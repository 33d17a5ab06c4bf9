#include "mscale/mesh/intrinsic_geometry.h"
#include "mscale/core/error.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>
#include <limits>
#include <string>

namespace mscale::mesh {

IntrinsicGeometry::IntrinsicGeometry(const SurfaceMesh& mesh, std::vector<double> lengths, Degenerate degenerate)
    : mesh_(&mesh), l_(std::move(lengths)) {
  if (l_.size() != mesh.edgeCount()) throw UsageError("IntrinsicGeometry: one length per edge");
  const size_t F = mesh.faceCount();
  angle_.resize(3 * F);
  area_.resize(F);
  std::vector<uint8_t> flat(F, 0);  // per face: on the degenerate-angle extension
  tbb::parallel_for(size_t(0), F, [&](size_t f) {
    // a[c]: the length of the edge opposite corner c.
    const double a[3] = {l_[mesh.faceEdge(f, 0)], l_[mesh.faceEdge(f, 1)], l_[mesh.faceEdge(f, 2)]};
    if (!(a[0] > 0 && a[1] > 0 && a[2] > 0))
      throw DegenerateFace(f, "has an edge of length <= 0");
    if (!(a[0] < a[1] + a[2] && a[1] < a[0] + a[2] && a[2] < a[0] + a[1])) {
      if (degenerate == Degenerate::Reject)
        throw DegenerateFace(f, "violates the triangle inequality");
      const int longest = a[0] >= a[1] && a[0] >= a[2] ? 0 : (a[1] >= a[2] ? 1 : 2);
      for (int c = 0; c < 3; ++c) angle_[3 * f + size_t(c)] = c == longest ? M_PI : 0.0;
      area_[f] = 0;
      flat[f] = 1;
      return;
    }
    for (int c = 0; c < 3; ++c) {
      const double x = a[c], y = a[(c + 1) % 3], z = a[(c + 2) % 3];
      const double cosine = (y * y + z * z - x * x) / (2 * y * z);
      angle_[3 * f + size_t(c)] = std::acos(std::clamp(cosine, -1.0, 1.0));
    }
    double s[3] = {a[0], a[1], a[2]};
    std::sort(s, s + 3, std::greater<double>());  // Kahan: a >= b >= c, parentheses matter
    const double p = (s[0] + (s[1] + s[2])) * (s[2] - (s[0] - s[1])) * (s[2] + (s[0] - s[1])) * (s[0] + (s[1] - s[2]));
    // A valid face keeps a positive area (isDegenerate tests area == 0).
    area_[f] = std::max(0.25 * std::sqrt(std::max(0.0, p)), std::numeric_limits<double>::min());
  });
  for (uint8_t d : flat) degenerate_ += d;
}

double IntrinsicGeometry::angleDeficit(size_t v) const {
  if (mesh_->isIsolated(v)) return 0;
  double sum = 0;
  for (uint32_t corner : mesh_->vertexCorners(v)) sum += angle_[corner];
  return (mesh_->isBoundaryVertex(v) ? M_PI : 2 * M_PI) - sum;
}

double IntrinsicGeometry::cotanWeight(size_t e) const {
  double w = 0;
  for (uint32_t f : mesh_->edgeFaces(e)) {
    if (f == SurfaceMesh::kNone || isDegenerate(f)) continue;
    for (int c = 0; c < 3; ++c)
      if (mesh_->faceEdge(f, c) == e) w += 0.5 / std::tan(cornerAngle(f, c));
  }
  return w;
}

double IntrinsicGeometry::mixedArea(size_t v) const {
  double A = 0;
  for (uint32_t f : mesh_->vertexFaces(v)) {
    if (isDegenerate(f)) continue;
    int c = 0;
    while (mesh_->face(f)[size_t(c)] != v) ++c;
    const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
    const double th = cornerAngle(f, c), th1 = cornerAngle(f, c1), th2 = cornerAngle(f, c2);
    if (th > M_PI / 2) {
      A += area_[f] / 2;
    } else if (th1 > M_PI / 2 || th2 > M_PI / 2) {
      A += area_[f] / 4;
    } else {
      // 1/8 (|v v2|^2 cot(angle at c1) + |v v1|^2 cot(angle at c2)); |v v2| is opposite c1.
      const double lOpp1 = l_[mesh_->faceEdge(f, c1)], lOpp2 = l_[mesh_->faceEdge(f, c2)];
      A += (lOpp1 * lOpp1 / std::tan(th1) + lOpp2 * lOpp2 / std::tan(th2)) / 8;
    }
  }
  return A;
}

std::vector<double> IntrinsicGeometry::laplacian(const std::vector<double>& f) const {
  const size_t V = mesh_->vertexCount();
  std::vector<double> out(V, 0.0), area(V);
  for (size_t e = 0; e < mesh_->edgeCount(); ++e) {
    const auto& ij = mesh_->edge(e);
    const double w = cotanWeight(e), d = f[ij[1]] - f[ij[0]];
    out[ij[0]] += w * d;
    out[ij[1]] -= w * d;
  }
  for (size_t v = 0; v < V; ++v) out[v] = mesh_->isIsolated(v) ? 0.0 : out[v] / mixedArea(v);
  return out;
}

}  // namespace mscale::mesh
