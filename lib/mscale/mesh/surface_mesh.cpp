#include "mscale/mesh/surface_mesh.h"

#include <absl/container/flat_hash_map.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdint>

#include "mscale/core/error.h"

namespace mscale::mesh {

namespace {
std::string faceText(size_t f, const Triangle& t) {
  return "face " + std::to_string(f) + " (" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
         std::to_string(t[2]) + ")";
}
}  // namespace

SurfaceMesh::SurfaceMesh(size_t vertices, const std::vector<Triangle>& faces, const std::string& source,
                         Isolated isolated)
    : faces_(faces), vertexFaces_(vertices), boundaryVertex_(vertices, 0) {
  if (faces.empty()) throw InputError(source, "the mesh has no faces");
  // Edges keyed by (min, max) vertex; each remembers the direction its faces run along it.
  // An open-addressing table (abseil's): std::unordered_map allocated a node per edge, and the
  // mesh's construction was the serial part of a curvature run.
  absl::flat_hash_map<uint64_t, uint32_t> index;
  index.reserve(faces.size() * 2);
  // Each vertex's list sized once: a face's corners are checked below, so count only those
  // in range here.
  {
    std::vector<uint32_t> perVertex(vertices, 0);
    for (const Triangle& t : faces)
      for (uint32_t v : t)
        if (v < vertices) ++perVertex[v];
    for (size_t v = 0; v < vertices; ++v) vertexFaces_[v].reserve(perVertex[v]);
  }
  std::vector<std::array<uint8_t, 2>> forward;  // per edge and side: the face runs min -> max
  faceEdges_.resize(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const Triangle& t = faces[f];
    for (int c = 0; c < 3; ++c)
      if (t[size_t(c)] >= vertices)
        throw InputError(source, faceText(f, t) + ": vertex index out of range (" + std::to_string(vertices) + " vertices)");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) throw InputError(source, faceText(f, t) + " is degenerate (a repeated vertex)");
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = t[size_t((c + 1) % 3)], b = t[size_t((c + 2) % 3)];  // the edge opposite corner c
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      const uint64_t key = (uint64_t(lo) << 32) | hi;
      auto [it, fresh] = index.emplace(key, uint32_t(edges_.size()));
      if (fresh) {
        edges_.push_back({lo, hi});
        edgeFaces_.push_back({uint32_t(f), kNone});
        forward.push_back({uint8_t(a == lo), 0});
      } else {
        auto& side = edgeFaces_[it->second];
        if (side[1] != kNone)
          throw InputError(source, "edge (" + std::to_string(lo) + ", " + std::to_string(hi) +
                                       ") is shared by more than two faces (non-manifold), e.g. " + faceText(f, t));
        if (forward[it->second][0] == uint8_t(a == lo))
          throw InputError(source, faceText(f, t) + " runs along edge (" + std::to_string(lo) + ", " + std::to_string(hi) +
                                       ") in the same direction as face " + std::to_string(side[0]) +
                                       ": inconsistent orientation");
        side[1] = uint32_t(f);
      }
      faceEdges_[f][size_t(c)] = it->second;
    }
    for (int c = 0; c < 3; ++c) vertexFaces_[t[size_t(c)]].push_back(uint32_t(f));
  }
  for (size_t v = 0; v < vertices; ++v) {
    if (!vertexFaces_[v].empty()) continue;
    if (isolated == Isolated::Reject)
      throw InputError(source, "vertex " + std::to_string(v) + " belongs to no face (isolated)");
    ++isolated_;
  }
  // Boundary: edges with one face. Each boundary edge, oriented like its face, gives a successor.
  std::vector<uint32_t> next(vertices, kNone);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      if (!isBoundaryEdge(faceEdges_[f][size_t(c)])) continue;
      const uint32_t a = faces[f][size_t((c + 1) % 3)], b = faces[f][size_t((c + 2) % 3)];
      if (next[a] != kNone)
        throw InputError(source, "vertex " + std::to_string(a) + " lies on two boundary loops (non-manifold vertex)");
      next[a] = b;
      boundaryVertex_[a] = boundaryVertex_[b] = 1;
    }
  std::vector<uint8_t> seen(vertices, 0);
  for (size_t v = 0; v < vertices; ++v) {
    if (next[v] == kNone || seen[v]) continue;
    std::vector<uint32_t> loop;
    for (uint32_t w = uint32_t(v); !seen[w]; w = next[w]) {
      seen[w] = 1;
      loop.push_back(w);
      if (next[w] == kNone) throw InputError(source, "the boundary through vertex " + std::to_string(w) + " does not close");
    }
    loops_.push_back(std::move(loop));
  }
  // Manifold vertices: the faces around v form one fan, i.e. walking across the edges at v from
  // one face reaches them all. Each vertex on its own, on every thread; the error names the
  // lowest such vertex, whatever the threads.
  struct Walk {
    std::vector<uint32_t> stack, reached;
  };
  tbb::enumerable_thread_specific<Walk> walks;
  std::atomic<size_t> firstBad{SIZE_MAX};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, vertices, 4096), [&](const tbb::blocked_range<size_t>& range) {
    Walk& w = walks.local();
    for (size_t v = range.begin(); v < range.end(); ++v) {
      const auto& around = vertexFaces_[v];
      if (around.size() < 2) continue;
      w.stack.assign(1, around[0]);
      w.reached.assign(1, around[0]);
      while (!w.stack.empty()) {
        const uint32_t f = w.stack.back();
        w.stack.pop_back();
        for (int c = 0; c < 3; ++c) {
          const uint32_t e = faceEdges_[f][size_t(c)];
          if (edges_[e][0] != v && edges_[e][1] != v) continue;  // only the edges at v
          for (uint32_t g : edgeFaces_[e])
            if (g != kNone && std::find(w.reached.begin(), w.reached.end(), g) == w.reached.end())
              w.reached.push_back(g), w.stack.push_back(g);
        }
      }
      if (w.reached.size() != around.size()) {
        size_t seen = firstBad.load();
        while (v < seen && !firstBad.compare_exchange_weak(seen, v)) {
        }
      }
    }
  });
  if (firstBad.load() != SIZE_MAX)
    throw InputError(source, "vertex " + std::to_string(firstBad.load()) +
                                 ": its faces form more than one fan (non-manifold vertex)");
  // The per-vertex CSRs (edges in ascending id, corners in ascending face).
  edgeStart_.assign(vertices + 1, 0);
  for (const auto& e : edges_) ++edgeStart_[e[0] + 1], ++edgeStart_[e[1] + 1];
  for (size_t v = 0; v < vertices; ++v) edgeStart_[v + 1] += edgeStart_[v];
  vertexEdges_.resize(edgeStart_[vertices]);
  {
    std::vector<uint32_t> fill(edgeStart_.begin(), edgeStart_.end() - 1);
    for (size_t e = 0; e < edges_.size(); ++e) vertexEdges_[fill[edges_[e][0]]++] = uint32_t(e), vertexEdges_[fill[edges_[e][1]]++] = uint32_t(e);
  }
  cornerStart_.assign(vertices + 1, 0);
  for (size_t v = 0; v < vertices; ++v) cornerStart_[v + 1] = cornerStart_[v] + uint32_t(vertexFaces_[v].size());
  vertexCorners_.resize(cornerStart_[vertices]);
  for (size_t v = 0; v < vertices; ++v) {
    uint32_t k = cornerStart_[v];
    for (uint32_t f : vertexFaces_[v])
      for (int c = 0; c < 3; ++c)
        if (faces_[f][size_t(c)] == v) vertexCorners_[k++] = 3 * f + uint32_t(c);
  }
}

}  // namespace mscale::mesh
