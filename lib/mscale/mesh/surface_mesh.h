// SurfaceMesh: the connectivity of a triangle mesh (edges, incidences, boundary loops), checked
// to be an oriented 2-manifold with boundary. No positions: geometry lives in
// IntrinsicGeometry (edge lengths only) or in the embedding (mesh/embedding.h).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"

namespace mscale::mesh {

class SurfaceMesh {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;

  /// Builds and validates the connectivity of `faces` over `vertices` vertices. Throws
  /// InputError(source, ...) naming the face, edge or vertex for: an index out of range, a
  /// degenerate face (a repeated vertex), an edge with more than two faces, two faces that run
  /// along an edge in the same direction (inconsistent orientation), an isolated vertex, or a
  /// vertex whose faces form more than one fan (non-manifold vertex). Isolated vertices (in no
  /// face) are refused too unless `isolated` is Ignore: scanned meshes carry them (bun_zipper.ply
  /// has some); they are then kept out of the surface (no curvature, not counted in chi).
  enum class Isolated { Reject, Ignore };
  SurfaceMesh(size_t vertices, const std::vector<Triangle>& faces, const std::string& source,
              Isolated isolated = Isolated::Reject);

  size_t vertexCount() const { return vertexFaces_.size(); }
  size_t faceCount() const { return faces_.size(); }
  size_t edgeCount() const { return edges_.size(); }
  const Triangle& face(size_t f) const { return faces_[f]; }
  /// Edge e joins edge(e)[0] < edge(e)[1].
  const std::array<uint32_t, 2>& edge(size_t e) const { return edges_[e]; }
  /// The faces on either side of edge e (the second kNone on the boundary).
  const std::array<uint32_t, 2>& edgeFaces(size_t e) const { return edgeFaces_[e]; }
  /// The edge opposite corner c (0, 1, 2) of face f, i.e. joining its two other vertices.
  uint32_t faceEdge(size_t f, int c) const { return faceEdges_[f][size_t(c)]; }
  const std::vector<uint32_t>& vertexFaces(size_t v) const { return vertexFaces_[v]; }
  /// Contiguous index lists per vertex (one CSR each, built once): the edges at v, and the
  /// corners of v as 3 f + c (face f, corner c), both ascending.
  struct IndexRange {
    const uint32_t* first;
    const uint32_t* last;
    const uint32_t* begin() const { return first; }
    const uint32_t* end() const { return last; }
    size_t size() const { return size_t(last - first); }
  };
  IndexRange vertexEdges(size_t v) const { return {&vertexEdges_[edgeStart_[v]], &vertexEdges_[edgeStart_[v + 1]]}; }
  IndexRange vertexCorners(size_t v) const {
    return {&vertexCorners_[cornerStart_[v]], &vertexCorners_[cornerStart_[v + 1]]};
  }
  /// The other end of edge e from v.
  uint32_t opposite(size_t e, size_t v) const { return edges_[e][0] == v ? edges_[e][1] : edges_[e][0]; }
  bool isBoundaryEdge(size_t e) const { return edgeFaces_[e][1] == kNone; }
  bool isBoundaryVertex(size_t v) const { return boundaryVertex_[v] != 0; }
  bool isIsolated(size_t v) const { return vertexFaces_[v].empty(); }
  size_t isolatedCount() const { return isolated_; }

  /// Closed loops of boundary vertices, each in the order of the faces' orientation.
  const std::vector<std::vector<uint32_t>>& boundaryLoops() const { return loops_; }
  /// V - E + F of the surface (isolated vertices not counted).
  long long eulerCharacteristic() const {
    return (long long)(vertexCount() - isolated_) - (long long)edgeCount() + (long long)faceCount();
  }

 private:
  std::vector<Triangle> faces_;
  std::vector<std::array<uint32_t, 2>> edges_, edgeFaces_;
  std::vector<std::array<uint32_t, 3>> faceEdges_;
  std::vector<std::vector<uint32_t>> vertexFaces_;
  std::vector<uint32_t> edgeStart_, vertexEdges_, cornerStart_, vertexCorners_;
  std::vector<uint8_t> boundaryVertex_;
  std::vector<std::vector<uint32_t>> loops_;
  size_t isolated_ = 0;
};

}  // namespace mscale::mesh
