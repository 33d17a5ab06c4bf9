// mscale/pcl.h: PCL clouds to and from PointSet, and mscale's normals computed on a PCL cloud.
// The only translation unit of the build that includes PCL's headers besides bench/.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "mscale/fit/normals.h"
#include "mscale/pcl.h"
#include "mscale/spatial/spacing.h"

namespace mscale {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// An organized 64 x 64 cloud on the plane z = x/4 - y/2 + 1/8, on a jittered grid of pitch 1/64.
// Every coordinate is a multiple of 2^-12 below 1, so the points are on the plane exactly in float
// and in double: the PCA normal can differ from the plane's only by rounding (1.7e-8 at most,
// measured, against the 1e-5 asserted). Every 7th point is invalid (NaN), as the holes of a depth
// camera's cloud are.
pcl::PointCloud<pcl::PointXYZ> organizedPlane() {
  pcl::PointCloud<pcl::PointXYZ> cloud(64, 64);
  for (uint32_t r = 0; r < 64; ++r)
    for (uint32_t c = 0; c < 64; ++c) {
      const size_t i = size_t(r) * 64 + c;
      pcl::PointXYZ& p = cloud.at(c, r);
      if (i % 7 == 3) {
        p.x = p.y = p.z = kNaN;
        continue;
      }
      const float jx = float((i * 7919) % 16) / 16, jy = float((i * 104729) % 16) / 16;
      p.x = (float(c) + jx - 32) / 64;
      p.y = (float(r) + jy - 32) / 64;
      p.z = p.x / 4 - p.y / 2 + 0.125f;
    }
  cloud.is_dense = false;
  return cloud;
}

TEST(PclAdapter, NormalsOfAPclCloudAreThePlanesNormal) {
  const pcl::PointCloud<pcl::PointXYZ> cloud = organizedPlane();
  pcl::Indices kept;
  PointSet points = fromPcl(cloud, &kept);

  ASSERT_EQ(points.size(), 4096u - 585u);  // 585 of the 4096 indices are 3 modulo 7
  ASSERT_EQ(kept.size(), points.size());
  EXPECT_FALSE(points.hasNormals());
  for (size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(points.ids[i], i);
    ASSERT_NE(kept[i] % 7, 3);
    const pcl::PointXYZ& p = cloud.points[size_t(kept[i])];
    ASSERT_EQ(points.position(i)[0], double(p.x));
    ASSERT_EQ(points.position(i)[1], double(p.y));
    ASSERT_EQ(points.position(i)[2], double(p.z));
  }

  spatial::SpacingSampler sampler;
  sampler.add(points.positions.data(), points.size());
  const fit::NormalResult normals = fit::estimateNormals(RunContext(), points, fit::NormalParams{}, sampler.spacing(), points.bounds());
  ASSERT_EQ(normals.normals.size(), 3 * points.size());

  const double len = std::sqrt(1.0 / 16 + 1.0 / 4 + 1);
  const double plane[3] = {-0.25 / len, 0.5 / len, 1 / len};
  for (size_t i = 0; i < points.size(); ++i) {
    const float* n = &normals.normals[3 * i];
    ASSERT_EQ(normals.status[i], uint8_t(fit::FitStatus::Stable)) << "point " << i;
    const double sign = n[0] * plane[0] + n[1] * plane[1] + n[2] * plane[2] < 0 ? -1 : 1;
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(n[a], sign * plane[a], 1e-5) << "point " << i << " axis " << a;
  }

  // Back to PCL with the normals, in the order of `kept`.
  points.normals = normals.normals;
  const pcl::PointCloud<pcl::PointNormal> out = toPcl<pcl::PointNormal>(points);
  ASSERT_EQ(out.size(), points.size());
  EXPECT_EQ(out.height, 1u);
  EXPECT_TRUE(out.is_dense);
  for (size_t i = 0; i < out.size(); ++i) {
    const pcl::PointXYZ& p = cloud.points[size_t(kept[i])];
    ASSERT_EQ(out.points[i].x, p.x);
    ASSERT_EQ(out.points[i].y, p.y);
    ASSERT_EQ(out.points[i].z, p.z);
    ASSERT_EQ(out.points[i].normal_x, normals.normals[3 * i]);
    ASSERT_EQ(out.points[i].normal_y, normals.normals[3 * i + 1]);
    ASSERT_EQ(out.points[i].normal_z, normals.normals[3 * i + 2]);
  }
}

// Positions that float holds exactly (PCL's precision), normals of every kind, a NaN normal
// (PCL's mark of a failed fit) among them.
PointSet floatExactPoints() {
  PointSet s;
  for (size_t i = 0; i < 500; ++i) {
    const float x = float(i) * 0.37f - 90.125f, y = 1e5f + float(i) / 8, z = -float(i * i) * 1e-3f;
    s.positions.insert(s.positions.end(), {double(x), double(y), double(z)});  // z = -0 at i = 0
    const float nx = std::sin(float(i)), ny = std::cos(float(i));
    s.normals.insert(s.normals.end(), {nx, ny, i == 17 ? kNaN : -0.0f});
    s.ids.push_back(i);
  }
  return s;
}

TEST(PclAdapter, PointSetToPclAndBackIsBitwiseTheSame) {
  const PointSet in = floatExactPoints();

  const PointSet viaNormals = fromPcl(toPcl<pcl::PointNormal>(in));
  ASSERT_EQ(viaNormals.positions.size(), in.positions.size());
  ASSERT_EQ(viaNormals.normals.size(), in.normals.size());
  EXPECT_EQ(0, std::memcmp(viaNormals.positions.data(), in.positions.data(), 8 * in.positions.size()));
  EXPECT_EQ(0, std::memcmp(viaNormals.normals.data(), in.normals.data(), 4 * in.normals.size()));
  EXPECT_EQ(viaNormals.ids, in.ids);

  const PointSet viaXyz = fromPcl(toPcl<pcl::PointXYZ>(in));
  ASSERT_EQ(viaXyz.positions.size(), in.positions.size());
  EXPECT_EQ(0, std::memcmp(viaXyz.positions.data(), in.positions.data(), 8 * in.positions.size()));
  EXPECT_FALSE(viaXyz.hasNormals());
  EXPECT_EQ(viaXyz.ids, in.ids);
}

TEST(PclAdapter, RefusesWhatItCannotConvert) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back(pcl::PointXYZ(0, 0, 0));
  // One NaN coordinate, whichever, is enough to drop a point.
  cloud.push_back(pcl::PointXYZ(kNaN, 1, 0));
  cloud.push_back(pcl::PointXYZ(1, kNaN, 0));
  cloud.push_back(pcl::PointXYZ(1, 1, kNaN));
  cloud.push_back(pcl::PointXYZ(2, 0, 0));
  pcl::Indices kept;
  EXPECT_EQ(fromPcl(cloud, &kept).size(), 2u);
  EXPECT_EQ(kept, (pcl::Indices{0, 4}));

  cloud.push_back(pcl::PointXYZ(0, 0, -std::numeric_limits<float>::infinity()));
  try {
    fromPcl(cloud);
    FAIL() << "an infinite coordinate was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "pcl::PointCloud: point 5: infinite coordinate");
  }

  PointSet far;
  far.positions = {0, 0, 0, 1e39, 0, 0};
  far.ids = {0, 1};
  try {
    toPcl<pcl::PointXYZ>(far);
    FAIL() << "a coordinate beyond float was rounded to infinity";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "point 1: coordinate 1e+39 is beyond the range of PCL's float coordinates");
  }
  far.positions[3] = 1;
  EXPECT_THROW(toPcl<pcl::PointNormal>(far), UsageError);  // no normals to give
}

}  // namespace
}  // namespace mscale
