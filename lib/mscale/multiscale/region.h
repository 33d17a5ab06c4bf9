// Regions of interest (seed 002 §4.3 and §5): where pertinent scales are learned and where an
// edit applies.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mscale::multiscale {

/// A region given as text: "sphere:x,y,z,r", "box:x0,y0,z0,x1,y1,z1", "ids:FILE" (one point
/// index per line, '#' comments), "ply:FILE" (points of a selection saved from CloudCompare or
/// MeshLab, any scan format in fact, each matched to its nearest input point), or "" for the
/// whole cloud.
class Region {
 public:
  enum class Kind { Whole, Sphere, Box, Ids, Points, Members };
  /// Throws UsageError for a malformed spec; files are read by resolve().
  static Region parse(const std::string& spec);
  /// The points of given indices (a library caller's mask), described as `description`;
  /// resolve() refuses an index out of range.
  static Region ofMembers(std::vector<uint32_t> members, std::string description);
  Kind kind() const { return kind_; }
  std::string describe() const { return spec_.empty() ? "the whole cloud" : spec_; }

  /// The region against n points (xyz): which points it holds (sorted indices) and, for the
  /// falloff of local edits, each point's distance to the region (0 inside): to the sphere or
  /// box, or to the nearest member point up to `reach` (INFINITY beyond) for ids and ply
  /// regions. Throws InputError for a bad ids or selection file.
  struct Resolved {
    std::vector<uint32_t> members;
    std::vector<double> distance;  // empty unless asked for
    double maxMatchDistance = 0;   // ply: the farthest selection point from its match
  };
  Resolved resolve(const double* xyz, size_t n, bool distances = false, double reach = 0) const;

 private:
  Kind kind_ = Kind::Whole;
  std::string spec_, file_;
  std::array<double, 6> v_{};
  std::vector<uint32_t> members_;  // Kind::Members
};

}  // namespace mscale::multiscale
