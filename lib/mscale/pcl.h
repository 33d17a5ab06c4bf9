// PCL adapter: pcl::PointCloud<pcl::PointXYZ> and pcl::PointCloud<pcl::PointNormal> to and from
// mscale::PointSet. Header-only, for programs that already use PCL: mscale's libraries do not
// link PCL, so this header is the one place its types meet mscale's (DESIGN §1).
//
// From PCL:
// - A point with a NaN coordinate (PCL's invalid point, e.g. the holes of an organized Kinect
//   cloud) is dropped, as mscale's readers drop NaN points; `kept` receives, for each point of
//   the PointSet, its index in the cloud, so that results can be written back to the cloud.
//   ids are 0..N-1 over the points kept, the readers' numbering.
// - An infinite coordinate throws InputError, as in the readers: it is a broken cloud, not a
//   missing point.
// - PointNormal normals are copied as they are, NaN included (PCL's mark of a point its normal
//   estimation could not fit). curvature is not carried.
// To PCL:
// - Coordinates are rounded to float (PCL stores float): about 7 significant digits, so subtract
//   an origin first from large coordinates (UTM scans). A coordinate beyond float's range throws
//   UsageError.
// - PointNormal needs the PointSet's normals (UsageError without them); curvature is set to 0.
// - ids, attributes and faces are not carried; the cloud is unorganized (height 1) and dense.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "mscale/core/error.h"
#include "mscale/core/point_set.h"

namespace mscale {

namespace pcl_detail {
template <class PointT>
constexpr bool kHasNormal = std::is_same_v<PointT, pcl::PointNormal>;

template <class PointT>
constexpr void checkSupported() {
  static_assert(std::is_same_v<PointT, pcl::PointXYZ> || kHasNormal<PointT>,
                "mscale/pcl.h converts pcl::PointXYZ and pcl::PointNormal clouds");
}

inline float toFloat(double v, size_t point) {
  const float f = float(v);
  if (std::isfinite(v) && !std::isfinite(f)) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", v);
    throw UsageError("point " + std::to_string(point) + ": coordinate " + value +
                     " is beyond the range of PCL's float coordinates");
  }
  return f;
}
}  // namespace pcl_detail

/// The points of `cloud` that have no NaN coordinate; `kept` (optional) gets their indices in
/// `cloud`, in order (pcl::copyPointCloud takes them).
template <class PointT>
PointSet fromPcl(const pcl::PointCloud<PointT>& cloud, pcl::Indices* kept = nullptr) {
  pcl_detail::checkSupported<PointT>();
  PointSet out;
  out.positions.reserve(3 * cloud.size());
  if constexpr (pcl_detail::kHasNormal<PointT>) out.normals.reserve(3 * cloud.size());
  if (kept) kept->clear();
  for (size_t i = 0; i < cloud.size(); ++i) {
    const PointT& p = cloud.points[i];
    if (std::isinf(p.x) || std::isinf(p.y) || std::isinf(p.z))
      throw InputError("pcl::PointCloud", "point " + std::to_string(i) + ": infinite coordinate");
    if (std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z)) continue;
    out.positions.insert(out.positions.end(), {double(p.x), double(p.y), double(p.z)});
    if constexpr (pcl_detail::kHasNormal<PointT>)
      out.normals.insert(out.normals.end(), {p.normal_x, p.normal_y, p.normal_z});
    if (kept) kept->push_back(pcl::index_t(i));
  }
  out.ids.resize(out.size());
  for (size_t i = 0; i < out.ids.size(); ++i) out.ids[i] = i;
  return out;
}

/// An unorganized PCL cloud of the points: toPcl<pcl::PointXYZ>(points), toPcl<pcl::PointNormal>(points).
template <class PointT>
pcl::PointCloud<PointT> toPcl(const PointSet& points) {
  pcl_detail::checkSupported<PointT>();
  if (pcl_detail::kHasNormal<PointT> && !points.hasNormals())
    throw UsageError("a pcl::PointNormal cloud needs normals: this PointSet has none (estimate them first)");
  pcl::PointCloud<PointT> cloud;
  cloud.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const double* p = points.position(i);
    PointT& q = cloud.points[i];
    q.x = pcl_detail::toFloat(p[0], i);
    q.y = pcl_detail::toFloat(p[1], i);
    q.z = pcl_detail::toFloat(p[2], i);
    if constexpr (pcl_detail::kHasNormal<PointT>) {
      q.normal_x = points.normal(i)[0];
      q.normal_y = points.normal(i)[1];
      q.normal_z = points.normal(i)[2];
      q.curvature = 0;
    }
  }
  cloud.width = uint32_t(points.size());
  cloud.height = 1;
  cloud.is_dense = true;
  return cloud;
}

}  // namespace mscale
