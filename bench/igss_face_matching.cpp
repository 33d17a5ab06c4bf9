// Shape matching by the number of matched keypoints (seed 000 §4.3, Fig. 6 and 7): each mesh
// gets its IGSS keypoints and their ring descriptors (igss/descriptor.h); each ordered pair
// (query, target) counts the query keypoints that pass the distinctiveness test against the
// target. Where the two meshes share their topology (the four expressions of faces/), a match
// is also checked: correct when the target keypoint lies within the query keypoint's support
// radius of the query's vertex (geodesic, on the target), and "chance" is what a target
// keypoint drawn at random would score (the share of target keypoints inside that ball).
// "mutual": the matches that the target -> query matching returns as well.
// Usage: igss_face_matching [--dt D] [--steps N] [--ratio R] [--max-distance D] [--scale-gap G] MESH...
// (--scale-gap G: only keypoints whose saved scales differ by at most G may match.)
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mscale/igss/descriptor.h"
#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "mscale/mesh/geodesic_ball.h"

using namespace mscale;

namespace {
struct Model {
  std::string name;
  mesh::SurfaceMesh mesh;
  std::optional<mesh::IntrinsicGeometry> geometry;  // refers to `mesh`: a Model never moves
  std::vector<igss::Keypoint> keypoints;
  std::vector<std::vector<double>> descriptors;
};
}  // namespace

int main(int argc, char** argv) {
  igss::ScaleSpaceOptions o;
  igss::MatchOptions mo;
  size_t scaleGap = size_t(-1);
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dt" && i + 1 < argc) o.dt = std::stod(argv[++i]);
    else if (a == "--steps" && i + 1 < argc) o.steps = size_t(std::stoul(argv[++i]));
    else if (a == "--ratio" && i + 1 < argc) mo.maxRatio = std::stod(argv[++i]);
    else if (a == "--max-distance" && i + 1 < argc) mo.maxDistance = std::stod(argv[++i]);
    else if (a == "--scale-gap" && i + 1 < argc) scaleGap = size_t(std::stoul(argv[++i]));
    else paths.push_back(a);
  }
  if (paths.size() < 2) {
    std::fprintf(stderr, "usage: igss_face_matching [--dt D] [--steps N] [--ratio R] [--max-distance D] [--scale-gap G] MESH MESH...\n");
    return 2;
  }
  std::vector<std::unique_ptr<Model>> models;
  for (const auto& path : paths) {
    const PointSet p = io::readScan(path);
    const auto slash = path.find_last_of('/');
    auto& M = *models.emplace_back(new Model{path.substr(slash == std::string::npos ? 0 : slash + 1),
                                             mesh::SurfaceMesh(p.size(), p.faces, path, mesh::SurfaceMesh::Isolated::Ignore),
                                             std::nullopt, {}, {}});
    const auto l = mesh::edgeLengths(M.mesh, p.positions);
    const auto space = igss::buildScaleSpace(M.mesh, l, o, Interrupter());
    M.geometry.emplace(M.mesh, l);
    M.keypoints = igss::detectKeypoints(M.mesh, space);
    M.descriptors = igss::ringDescriptors(*M.geometry, space, M.keypoints);
    std::printf("%s: %zu vertices, %zu keypoints, flow %.2f s\n", path.c_str(), p.size(), M.keypoints.size(),
                space.seconds);
  }
  std::printf("dt %g, %zu steps, ratio < %g, distance <= %g, scale gap <= %zu\n", o.dt, o.steps, mo.maxRatio,
              mo.maxDistance, scaleGap);
  std::printf("query -> target | matched | mutual | correct | chance\n");
  for (const auto& pa : models)
    for (const auto& pb : models) {
      if (pa == pb) continue;
      const Model &a = *pa, &b = *pb;
      if (scaleGap != size_t(-1))
        mo.admissible = [&](uint32_t q, uint32_t t) {
          const size_t sq = a.keypoints[q].scaleIndex, st = b.keypoints[t].scaleIndex;
          return (sq > st ? sq - st : st - sq) <= scaleGap;
        };
      const auto matches = igss::matchDescriptors(a.descriptors, b.descriptors, mo);
      auto reverse = mo;
      if (mo.admissible) reverse.admissible = [&](uint32_t q, uint32_t t) { return mo.admissible(t, q); };
      std::vector<int64_t> back(b.keypoints.size(), -1);
      for (const auto& mt : igss::matchDescriptors(b.descriptors, a.descriptors, reverse)) back[mt.query] = mt.target;
      size_t mutual = 0;
      for (const auto& mt : matches) mutual += back[mt.target] == int64_t(mt.query);
      if (a.mesh.vertexCount() != b.mesh.vertexCount()) {
        std::printf("%s -> %s | %zu | %zu | - | -\n", a.name.c_str(), b.name.c_str(), matches.size(), mutual);
        continue;
      }
      std::vector<uint32_t> keypointsAt(b.mesh.vertexCount(), 0);
      for (const auto& k : b.keypoints) ++keypointsAt[k.vertex];
      mesh::GeodesicBall ball(*b.geometry);
      size_t correct = 0;
      double chance = 0;
      for (const auto& mt : matches) {
        const auto& qk = a.keypoints[mt.query];
        size_t inside = 0;
        bool hit = false;
        for (const auto& [v, d] : ball.compute(qk.vertex, qk.radius)) {
          inside += keypointsAt[v];
          hit = hit || v == b.keypoints[mt.target].vertex;
        }
        correct += hit;
        chance += double(inside) / double(b.keypoints.size());
      }
      std::printf("%s -> %s | %zu | %zu | %zu | %.1f\n", a.name.c_str(), b.name.c_str(), matches.size(), mutual,
                  correct, chance);
    }
  return 0;
}
