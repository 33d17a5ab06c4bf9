// IntrinsicGeometry: angles, areas, curvature and the cotangent Laplacian of a triangle mesh
// from its edge lengths only (the Ricci flow changes lengths, never positions; seed 000 §2,
// REFERENCE.md §f).
#pragma once
#include <vector>

#include "mscale/core/error.h"
#include "mscale/mesh/surface_mesh.h"

namespace mscale::mesh {

/// Lengths of `face` that make no triangle (`reason`: "has an edge of length <= 0", "violates
/// the triangle inequality"). A numerical fact of the metric; callers that know the file turn
/// it into an InputError naming it.
class DegenerateFace : public NumericalError {
 public:
  DegenerateFace(size_t face, std::string reason)
      : NumericalError("face " + std::to_string(face) + " " + reason), face(face), reason(std::move(reason)) {}
  size_t face;
  std::string reason;
};

class IntrinsicGeometry {
 public:
  /// What a face whose lengths break the (strict) triangle inequality means.
  enum class Degenerate {
    Reject,  ///< DegenerateFace naming the face
    /// The degenerate-angle extension (Luo; Bobenko, Pinkall, Springborn 2015; for inversive
    /// distances Ge and Jiang, REFERENCE.md §f option 2): angle pi at the corner opposite the
    /// longest edge, 0 at the others, area 0; such a face adds nothing to the cotangent
    /// weights, the vertex areas or the Jacobian. The angle sums stay continuous, so K stays
    /// continuous and Gauss-Bonnet still holds.
    Extend,
  };
  /// `lengths` per edge of `mesh` (SurfaceMesh::edge order), all positive.
  IntrinsicGeometry(const SurfaceMesh& mesh, std::vector<double> lengths, Degenerate degenerate = Degenerate::Reject);

  const SurfaceMesh& mesh() const { return *mesh_; }
  double length(size_t e) const { return l_[e]; }

  /// The angle at corner c of face f, by the cosine law (clamped to [-1, 1]).
  double cornerAngle(size_t f, int c) const { return angle_[3 * f + size_t(c)]; }
  /// Face area by Kahan's stable form of Heron's formula.
  double faceArea(size_t f) const { return area_[f]; }
  /// Whether face f breaks the strict triangle inequality (only with Degenerate::Extend).
  bool isDegenerate(size_t f) const { return area_[f] == 0; }
  size_t degenerateCount() const { return degenerate_; }
  /// Angle deficit: 2 pi - sum of angles at an interior vertex (Gaussian curvature integrated
  /// over the vertex's area), pi - sum at a boundary vertex (its geodesic curvature); 0 at an
  /// isolated vertex. Their sum is 2 pi chi (Gauss-Bonnet).
  double angleDeficit(size_t v) const;
  /// Edge weight 1/2 (cot alpha + cot beta) of the angles opposite edge e (one term on the
  /// boundary), from the cosine-law angles.
  double cotanWeight(size_t e) const;
  /// Mixed Voronoi area of vertex v (Meyer, Desbrun, Schroeder, Barr 2003): Voronoi regions
  /// in non-obtuse faces, half or a quarter of an obtuse face's area. The areas sum to the
  /// total area.
  double mixedArea(size_t v) const;
  /// (L f)_i = 1 / A_i sum_j w_ij (f_j - f_i): the cotangent Laplacian with mixed areas.
  std::vector<double> laplacian(const std::vector<double>& f) const;

 private:
  const SurfaceMesh* mesh_;
  std::vector<double> l_, angle_, area_;
  size_t degenerate_ = 0;
};

}  // namespace mscale::mesh
