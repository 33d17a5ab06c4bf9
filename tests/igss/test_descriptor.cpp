// Ring descriptors and the distinctiveness matching (seed 000 §4.3): the matcher against a
// sorting oracle, descriptors unchanged by rigid motion and uniform scaling, a self-match.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mscale/igss/descriptor.h"
#include "mscale/io/scan_reader.h"
#include "mscale/mesh/embedding.h"
#include "support/test_support.h"

using namespace mscale;

TEST(DescriptorMatching, AgreesWithASortingOracle) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0, 1);
  std::vector<std::vector<double>> q(200, std::vector<double>(6)), t(150, std::vector<double>(6));
  for (auto* set : {&q, &t})
    for (auto& d : *set)
      for (double& x : d) x = N(rng);
  for (size_t i = 0; i < 20; ++i) q[i] = t[7 * i];  // exact copies: distance 0, ratio 0
  const double maxRatio = 0.8;
  igss::MatchOptions mo;
  mo.maxRatio = maxRatio;
  const auto got = igss::matchDescriptors(q, t, mo);
  size_t k = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    std::vector<std::pair<double, size_t>> d;
    for (size_t j = 0; j < t.size(); ++j) {
      double s = 0;
      for (size_t c = 0; c < 6; ++c) s += (q[i][c] - t[j][c]) * (q[i][c] - t[j][c]);
      d.push_back({std::sqrt(s), j});
    }
    std::sort(d.begin(), d.end());
    if (d[0].first / d[1].first >= maxRatio) continue;
    ASSERT_LT(k, got.size());
    EXPECT_EQ(got[k].query, i);
    EXPECT_EQ(got[k].target, d[0].second);
    EXPECT_NEAR(got[k].ratio, d[0].first / d[1].first, 1e-12);
    ++k;
  }
  EXPECT_EQ(k, got.size());
  EXPECT_GE(k, 20u);  // the copies at least
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(got[i].target, 7 * i);
}

TEST(DescriptorMatching, RefusesMixedLengthsAndNeedsTwoTargets) {
  EXPECT_THROW(igss::matchDescriptors({{1, 2}}, {{1, 2}, {1, 2, 3}}), mscale::UsageError);
  EXPECT_TRUE(igss::matchDescriptors({{1, 2}}, {{1, 2}}).empty());
}

TEST(RingDescriptors, InvariantUnderSimilarityAndSelfMatching) {
  MSCALE_REQUIRE_DATA(path, "faces/smile.ply");
  const PointSet p = io::readScan(path);
  const mesh::SurfaceMesh m(p.size(), p.faces, path);
  std::vector<double> moved(p.positions.size());
  for (size_t v = 0; v < p.size(); ++v) {  // a quarter turn about z, scale 0.21, a UTM offset
    moved[3 * v] = -0.21 * p.positions[3 * v + 1] + 5e5;
    moved[3 * v + 1] = 0.21 * p.positions[3 * v] + 5e6;
    moved[3 * v + 2] = 0.21 * p.positions[3 * v + 2];
  }
  igss::ScaleSpaceOptions o;
  o.steps = 40;
  o.saveEvery = 4;
  const auto la = mesh::edgeLengths(m, p.positions), lb = mesh::edgeLengths(m, moved);
  const auto sa = igss::buildScaleSpace(m, la, o, Interrupter()), sb = igss::buildScaleSpace(m, lb, o, Interrupter());
  const auto ka = igss::detectKeypoints(m, sa);
  ASSERT_GT(ka.size(), 50u);
  auto kb = ka;  // the same keypoints, with the radii of the moved mesh
  for (auto& k : kb) k.radius = igss::supportRadius(k.t, sb.meanVertexArea);
  const auto da = igss::ringDescriptors(mesh::IntrinsicGeometry(m, la), sa, ka);
  const auto db = igss::ringDescriptors(mesh::IntrinsicGeometry(m, lb), sb, kb);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < da.size(); ++k)
    for (size_t c = 0; c < da[k].size(); ++c)
      worst = std::max(worst, std::fabs(da[k][c] - db[k][c])), scale = std::max(scale, std::fabs(da[k][c]));
  EXPECT_LT(worst, 1e-6 * scale);
  // Every distinctive match of a mesh against its moved copy is the keypoint itself, or one at
  // the same vertex (a vertex can be a keypoint at several scales with near-equal rings).
  const auto matches = igss::matchDescriptors(da, db);
  ASSERT_GT(matches.size(), da.size() / 2);
  for (const auto& mt : matches) EXPECT_EQ(ka[mt.query].vertex, kb[mt.target].vertex);
}

TEST(RingDescriptors, ARadiusBelowTheShortestEdgeHoldsTheVertexAlone) {
  MSCALE_REQUIRE_DATA(path, "faces/neutral.ply");
  const PointSet p = io::readScan(path);
  const mesh::SurfaceMesh m(p.size(), p.faces, path);
  igss::ScaleSpaceOptions o;
  o.steps = 8;
  o.saveEvery = 4;
  const auto l = mesh::edgeLengths(m, p.positions);
  const auto s = igss::buildScaleSpace(m, l, o, Interrupter());
  const double shortest = *std::min_element(l.begin(), l.end());
  const std::vector<igss::Keypoint> k = {{100, 1, s.t[1], 0, 0.5 * shortest}, {2000, 2, s.t[2], 0, 0.5 * shortest}};
  igss::DescriptorOptions d;
  d.rings = 3;
  const auto got = igss::ringDescriptors(mesh::IntrinsicGeometry(m, l), s, k, d);
  for (size_t i = 0; i < k.size(); ++i) {
    ASSERT_EQ(got[i].size(), 6u);
    EXPECT_EQ(got[i][0], s.curvature[k[i].scaleIndex][k[i].vertex]);
    EXPECT_EQ(got[i][1], s.response[k[i].scaleIndex][k[i].vertex]);
    for (size_t c = 2; c < 6; ++c) EXPECT_EQ(got[i][c], 0.0);
  }
}
