// seed 001 §3.2-§4.2: spin images against their analytic forms, MDS recovering a planar
// configuration, k-means with Pham's K on separated blobs, visibility on a cube, descriptors
// and salient features on a sphere with bumps (where they must be, deterministic), the up axis of
// the views and upright renders of a cone, the CLI and its figures read back.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "../volume/lathe.h"
#include "mscale/io/scan_reader.h"
#include "mscale/app/salient_outputs.h"
#include "mscale/core/error.h"
#include "mscale/plot/figure.h"
#include "mscale/salient/pipeline.h"
#include "support/figure_check.h"
#include "support/test_support.h"

using namespace mscale;

TEST(SpinImage, PlaneFillsOneColumnWithLinearlyGrowingRows) {
  // A dense square grid in the plane z = 0, basis (0, 0, 0) with n = z, support D = 1.
  std::vector<double> P;
  std::vector<uint32_t> ids;
  const int n = 801;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -1 + 2.0 * i / (n - 1), y = -1 + 2.0 * j / (n - 1);
      if (x * x + y * y >= 0.999) continue;
      ids.push_back(uint32_t(P.size() / 3));
      P.insert(P.end(), {x, y, 0.0});
    }
  salient::SpinImageOptions o;
  o.width = 10;
  const auto img = salient::spinImage(P, ids, {}, {0, 0, 0}, {0, 0, 1}, 1.0, o);
  const size_t cols = 2 * o.width + 1;
  double column = 0;
  for (size_t r = 0; r <= o.width; ++r) column += img[r * cols + o.width];
  EXPECT_NEAR(column, 1.0, 1e-12);  // beta = 0 for every point
  // Row i (alpha = i b): the hat-weighted area 2 pi b^2 i over pi D^2 = 2 i / W^2.
  for (size_t i = 1; i < o.width; ++i) EXPECT_NEAR(img[i * cols + o.width], 2.0 * double(i) / 100.0, 0.03 * 2.0 * double(i) / 100.0);
}

TEST(SpinImage, SphereLiesOnItsCircle) {
  // Points of a sphere of radius rho through the basis point, outward normal: alpha^2 +
  // (beta + rho)^2 = rho^2, so every filled bin lies within a bin of that circle.
  const double rho = 0.7;
  const PointSet s = lathe::sphere(rho, 128);
  std::vector<uint32_t> ids(s.size());
  for (size_t v = 0; v < s.size(); ++v) ids[v] = uint32_t(v);
  salient::SpinImageOptions o;
  o.width = 16;
  const double D = 2 * rho + 1e-6;
  const auto img = salient::spinImage(s.positions, ids, {}, {0, 0, rho}, {0, 0, 1}, D, o);
  const size_t cols = 2 * o.width + 1;
  const double b = D / double(o.width);
  double mass = 0;
  for (size_t r = 0; r <= o.width; ++r)
    for (size_t c = 0; c < cols; ++c) {
      if (img[r * cols + c] <= 0) continue;
      mass += img[r * cols + c];
      const double alpha = double(r) * b, beta = double(c) * b - D;
      EXPECT_LT(std::fabs(std::hypot(alpha, beta + rho) - rho), 1.5 * b) << r << " " << c;
    }
  EXPECT_NEAR(mass, 1.0, 1e-9);
}

TEST(Embedding, ClassicalMdsRecoversAPlanarConfiguration) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-3, 3);
  const size_t n = 12;
  std::vector<std::array<double, 2>> X(n);
  for (auto& x : X) x = {U(rng), U(rng)};
  std::vector<double> D(n * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) D[i * n + j] = std::hypot(X[i][0] - X[j][0], X[i][1] - X[j][1]);
  const auto Y = salient::classicalMds(D, n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) EXPECT_NEAR(std::hypot(Y[i][0] - Y[j][0], Y[i][1] - Y[j][1]), D[i * n + j], 1e-9);
}

TEST(Embedding, KMeansFindsThreeSeparatedBlobs) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> N(0, 0.1);
  const std::array<double, 2> centres[3] = {{0, 0}, {5, 0}, {0, 5}};
  std::vector<std::array<double, 2>> X;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 20; ++i) X.push_back({centres[c][0] + N(rng), centres[c][1] + N(rng)});
  const auto k = salient::kMeansPham(X, 8);
  EXPECT_EQ(k.k, 3u);
  for (int c = 0; c < 3; ++c)
    for (int i = 1; i < 20; ++i) EXPECT_EQ(k.label[size_t(20 * c + i)], k.label[size_t(20 * c)]);
  EXPECT_NE(k.label[0], k.label[20]);
  EXPECT_NE(k.label[0], k.label[40]);
  EXPECT_NE(k.label[20], k.label[40]);
}

namespace {
/// A cube [-1, 1]^3, each face an n x n grid of quads (shared edge vertices merged).
PointSet cube(int n) {
  PointSet p;
  std::map<std::array<long, 3>, uint32_t> index;
  auto vertex = [&](double x, double y, double z) {
    const std::array<long, 3> key = {std::lround(x * 1e6), std::lround(y * 1e6), std::lround(z * 1e6)};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const uint32_t id = uint32_t(p.size());
    p.positions.insert(p.positions.end(), {x, y, z});
    index[key] = id;
    return id;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          uint32_t q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            double c[3];
            c[axis] = side;
            c[(axis + 1) % 3] = -1 + 2.0 * (i + di[k]) / n;
            c[(axis + 2) % 3] = -1 + 2.0 * (j + dj[k]) / n;
            q[k] = vertex(c[0], c[1], c[2]);
          }
          if (side > 0) {
            p.faces.push_back({q[0], q[1], q[2]}), p.faces.push_back({q[0], q[2], q[3]});
          } else {
            p.faces.push_back({q[0], q[2], q[1]}), p.faces.push_back({q[0], q[3], q[2]});
          }
        }
  return p;
}
}  // namespace

TEST(Viewpoints, EachCubeFaceIsSeenFromItsOwnSide) {
  const PointSet c = cube(8);
  const auto [centre, radius] = salient::boundingBall(c);
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2) {
      std::array<double, 3> d = {0, 0, 0};
      d[size_t(axis)] = side;
      // Slightly off-axis, so that the four side faces are not seen edge-on.
      d[size_t((axis + 1) % 3)] = 0.05;
      const auto vis = salient::visibleVertices(c, salient::Camera(centre, radius, d, 256));
      for (size_t v = 0; v < c.size(); ++v) {
        const double* x = &c.positions[3 * v];
        const double other = std::max(std::fabs(x[(axis + 1) % 3]), std::fabs(x[(axis + 2) % 3]));
        if (x[axis] == side) { EXPECT_TRUE(vis[v]) << axis << side << " vertex " << v; }
        if (x[axis] == -side && other < 0.99) { EXPECT_FALSE(vis[v]) << axis << side << " vertex " << v; }
      }
    }
}

TEST(Viewpoints, FibonacciDirectionsAreUnitAndSpread) {
  const auto d = salient::fibonacciSphere(200);
  std::array<double, 3> mean = {0, 0, 0};
  for (const auto& x : d) {
    EXPECT_NEAR(std::hypot(x[0], x[1], x[2]), 1.0, 1e-12);
    for (int k = 0; k < 3; ++k) mean[size_t(k)] += x[size_t(k)] / 200;
  }
  EXPECT_LT(std::hypot(mean[0], mean[1], mean[2]), 0.01);
}

namespace {
/// A unit sphere with Gaussian bumps of height h at the six axis directions.
PointSet bumpySphere(double h) {
  PointSet p = lathe::sphere(1.0, 160);
  for (size_t v = 0; v < p.size(); ++v) {
    double* x = &p.positions[3 * v];
    double bump = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = -1; side <= 1; side += 2) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += (x[k] - (k == axis ? side : 0)) * (x[k] - (k == axis ? side : 0));
        bump += h * std::exp(-d2 / (2 * 0.12 * 0.12));
      }
    for (int k = 0; k < 3; ++k) x[k] *= 1 + bump;
  }
  return p;
}
}  // namespace

TEST(SalientFeatures, TheBumpsOfABumpySphereAreItsSalientFeatures) {
  const PointSet p = bumpySphere(0.15);
  salient::SalientOptions o;
  o.curvature.radii = {0.04};
  o.viewpoints = 32;
  const auto run = salient::runSalient(RunContext(), p, "bumpy", o);
  const auto again = salient::runSalient(RunContext(), p, "bumpy", o);
  const auto& s = run.scales[0];
  ASSERT_EQ(s.features.size(), again.scales[0].features.size());
  for (size_t f = 0; f < s.features.size(); ++f) {
    EXPECT_EQ(s.features[f].vertices, again.scales[0].features[f].vertices);
    EXPECT_EQ(s.features[f].grade, again.scales[0].features[f].grade);
  }
  ASSERT_GE(s.salient.size(), 6u);
  // Each bump's tip lies in one of the six best-graded features.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2) {
      bool found = false;
      for (size_t f = 0; f < 6 && !found; ++f)
        for (uint32_t v : s.features[f].vertices) {
          const double* x = &p.positions[3 * size_t(v)];
          if (x[axis] * side > 1.1) found = true;
        }
      EXPECT_TRUE(found) << "bump at axis " << axis << " side " << side;
    }
  // The best view sees some of the salient bumps.
  EXPECT_GT(s.views.score[s.views.order.front()], 0);
}

namespace {
/// A closed cone about z: base disk of radius r at z = 0 (concentric rings), apex at z = h.
PointSet cone(double r, double h, size_t n = 64) {
  std::vector<std::array<double, 2>> prof = {{0, 0}};
  for (int i = 1; i <= 4; ++i) prof.push_back({r * i / 4.0, 0});
  for (int i = 1; i < 24; ++i) prof.push_back({r * (1 - i / 24.0), h * i / 24.0});
  prof.push_back({0, h});
  return lathe::sweep(prof, n, false);
}

/// Each vertex's coordinates permuted and signed: out[k] = sign[k] * in[axis[k]].
PointSet remap(PointSet p, std::array<int, 3> axis, std::array<int, 3> sign) {
  for (size_t v = 0; v < p.size(); ++v) {
    const std::array<double, 3> x = {p.positions[3 * v], p.positions[3 * v + 1], p.positions[3 * v + 2]};
    for (int k = 0; k < 3; ++k) p.positions[3 * v + size_t(k)] = sign[size_t(k)] * x[size_t(axis[size_t(k)])];
  }
  return p;
}

/// Rows of a render covered by the model, and the covered width of a row.
struct Silhouette {
  int top = -1, bottom = -1;
  std::vector<int> width;
};
Silhouette silhouette(const std::vector<uint8_t>& rgb, int R) {
  Silhouette s;
  s.width.assign(size_t(R), 0);
  for (int y = 0; y < R; ++y)
    for (int x = 0; x < R; ++x) {
      const uint8_t* p = &rgb[3 * (size_t(y) * size_t(R) + size_t(x))];
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;
      ++s.width[size_t(y)];
      if (s.top < 0) s.top = y;
      s.bottom = y;
    }
  return s;
}
}  // namespace

TEST(UpAxis, ParsesSignedAxesAndRefusesOthers) {
  EXPECT_FALSE(salient::parseUpAxis("auto").has_value());
  const auto x = salient::parseUpAxis("x"), mz = salient::parseUpAxis("-z"), py = salient::parseUpAxis("+y");
  ASSERT_TRUE(x && mz && py);
  EXPECT_EQ(x->axis, 0);
  EXPECT_EQ(x->sign, 1);
  EXPECT_EQ(mz->axis, 2);
  EXPECT_EQ(mz->sign, -1);
  EXPECT_EQ(py->name(), "+y");
  EXPECT_EQ(mz->vector(), (std::array<double, 3>{0, 0, -1}));
  for (const char* bad : {"", "w", "xy", "--x", "Z", "up"}) {
    try {
      salient::parseUpAxis(bad);
      ADD_FAILURE() << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("expected x, y, z"), std::string::npos) << e.what();
    }
  }
}

TEST(UpAxis, AutoStandsAModelOnItsBaseElsePlusY) {
  // A cone standing on its base: the base is the support, whatever the long axis.
  const PointSet tall = cone(1, 3), wide = cone(3, 1);
  for (const PointSet* c : {&tall, &wide}) {
    const auto a = salient::autoUpAxis(*c);
    EXPECT_EQ(a.up.name(), "+z");
    EXPECT_FALSE(a.convention);
    EXPECT_NEAR(a.support, M_PI / 4, 0.01);  // the base disk in its bounding square
  }
  // Upside down (apex at -z), and laid along x.
  EXPECT_EQ(salient::autoUpAxis(remap(tall, {0, 1, 2}, {1, -1, -1})).up.name(), "-z");
  EXPECT_EQ(salient::autoUpAxis(remap(tall, {2, 1, 0}, {1, 1, 1})).up.name(), "+x");
  // No side to stand on (a sphere) or all alike (a cube): the +y convention.
  const auto s = salient::autoUpAxis(lathe::sphere(1, 64));
  EXPECT_EQ(s.up.name(), "+y");
  EXPECT_TRUE(s.convention);
  const auto c = salient::autoUpAxis(cube(4));
  EXPECT_EQ(c.up.name(), "+y");
  EXPECT_NEAR(c.supportY, 1.0, 1e-12);
  // A translation by 5e6 changes nothing.
  PointSet far = tall;
  for (double& v : far.positions) v += 5e6;
  EXPECT_EQ(salient::autoUpAxis(far).up.name(), "+z");
}

TEST(UpAxis, ArmadilloIsYUpAndTheHorseZUp) {
  MSCALE_REQUIRE_DATA(armadillo, "meshes/armadillo_50k.obj");
  MSCALE_REQUIRE_DATA(horse, "meshes/horse.ply");
  // Measured 2026-12-14: supports +y 0.204 (armadillo's best); horse +y 0.013, +z 0.336.
  const auto a = salient::autoUpAxis(io::readScan(armadillo));
  EXPECT_EQ(a.up.name(), "+y");
  EXPECT_NEAR(a.supportY, 0.204, 0.01);
  const auto h = salient::autoUpAxis(io::readScan(horse));
  EXPECT_EQ(h.up.name(), "+z");
  EXPECT_NEAR(h.support, 0.336, 0.01);
}

TEST(Viewpoints, RendersAreUprightByTheUpAxis) {
  const PointSet c = cone(1, 3);
  const auto [centre, radius] = salient::boundingBall(c);
  const std::vector<uint8_t> grey(3 * c.size(), 128);
  const int R = 200;
  // From the side: the apex (narrow) at the top for +z, at the bottom for -z.
  const std::array<double, 3> d = {0.9, 0.3, 0.3};
  for (int sign : {1, -1}) {
    const salient::Camera cam(centre, radius, d, R, {0, 0, double(sign)});
    const auto s = silhouette(salient::renderView(c, grey, cam), R);
    ASSERT_GT(s.bottom - s.top, R / 2);
    const int h = s.bottom - s.top;
    const int upper = s.width[size_t(s.top + h / 6)], lower = s.width[size_t(s.bottom - h / 6)];
    if (sign > 0) {
      EXPECT_LT(upper, lower / 2) << "apex not on top";
    } else {
      EXPECT_LT(lower, upper / 2) << "apex not at the bottom";
    }
  }
  // Looking straight along the up axis: the next axis back (z -> y) is up, the frame orthonormal.
  const salient::Camera top(centre, radius, {0, 0, 1}, R, {0, 0, 1});
  EXPECT_NEAR(top.up[1], 1.0, 1e-12);
  EXPECT_NEAR(top.up[0] * top.forward[0] + top.up[1] * top.forward[1] + top.up[2] * top.forward[2], 0.0, 1e-12);
  EXPECT_NEAR(std::hypot(top.right[0], top.right[1], top.right[2]), 1.0, 1e-12);
}

namespace {
/// The value after `"key": ` in a features JSON.
double jsonNumber(const std::string& text, const std::string& key) {
  const size_t at = text.find("\"" + key + "\": ");
  if (at == std::string::npos) return NAN;
  return std::atof(text.c_str() + at + key.size() + 4);
}
size_t occurrences(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}
}  // namespace

TEST(SalientCli, WritesEveryOutputOnGargoyle) {
  MSCALE_REQUIRE_DATA(path, "meshes/gargoyle_10k.off");
  const std::string dir = test::tempDir("salient");
  const auto r = test::runMscale("salient " + path + " -o " + dir + "/out --viewpoints 32 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f : {"curvature.h5", "salient.json", "features_s0.json", "features_s1.json", "embedding_s0.svg",
                        "classes_s1.ply", "viewpoints_s0.json", "viewpoints_s0.ply", "view_s0.png", "view_s1.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  io::ScanHeader h;
  const PointSet c = io::readScan(dir + "/out/classes_s0.ply", &h);
  EXPECT_EQ(c.size(), 10002u);
  ASSERT_NE(c.attribute("class"), nullptr);
  EXPECT_EQ(c.attribute("class")->type, ScalarType::Int32) << "a class index is an integer";
  bool command = false, radius = false;
  for (const auto& line : h.comments) {
    command = command || line.rfind("command: mscale salient ", 0) == 0;
    radius = radius || line.rfind("radius: ", 0) == 0;
  }
  EXPECT_TRUE(command && radius) << "the header gives the command and the radius";
  const PointSet v = io::readScan(dir + "/out/viewpoints_s0.ply");
  EXPECT_EQ(v.size(), 32u);
  // Gargoyle stands on its base (+y), though its flat back is a larger support (+z).
  const std::string summary = test::readText(dir + "/out/salient.json");
  EXPECT_NE(summary.find("\"up\": \"+y\", \"up_rule\": \"auto: the +y convention\""), std::string::npos) << summary;
  for (int si = 0; si < 2; ++si) {
    const std::string tag = "_s" + std::to_string(si);
    const std::string features = test::readText(dir + "/out/features" + tag + ".json");
    const size_t k = size_t(jsonNumber(features, "classes"));
    ASSERT_GE(k, 1u);
    // The view: render_resolution 512 plus the legend column, the title and the caption.
    const auto png = test::readPng(dir + "/out/view" + tag + ".png");
    ASSERT_TRUE(png.error.empty()) << png.error;
    EXPECT_EQ(png.width, 512 + app::kViewLegendWidth);
    EXPECT_EQ(png.height, app::kViewTitleHeight + 512 + app::kViewCaptionHeight);
    EXPECT_FALSE(png.uniform());
    // The legend's patches are flat: each class colour and "no feature" appear exactly.
    for (size_t c = 0; c < std::min<size_t>(k, 10); ++c) {
      const auto col = app::classColour(c);
      EXPECT_GT(png.count((uint32_t(col[0]) << 16) | (uint32_t(col[1]) << 8) | col[2]), 20u) << "class " << c;
    }
    const auto none = app::kNoFeatureColour;
    EXPECT_GT(png.count((uint32_t(none[0]) << 16) | (uint32_t(none[1]) << 8) | none[2]), 20u);
    // The embedding: well-formed XML, the title with the radius, the axes, a legend entry per
    // class with its count of features_s.json, every label drawn.
    const auto svg = test::readSvg(dir + "/out/embedding" + tag + ".svg");
    ASSERT_TRUE(svg.error.empty()) << svg.error;
    EXPECT_EQ(svg.root, "svg");
    char title[160];
    std::snprintf(title, sizeof title, "Embedding of the salient features at r = %.4g (%s of the unit box)",
                  jsonNumber(features, "radius"), si == 0 ? "0.03" : "0.1");
    EXPECT_EQ(svg.title, title);
    std::vector<std::string> expected = {title, "MDS coordinate 1", "MDS coordinate 2"};
    for (size_t c = 0; c < k; ++c) {
      const size_t n = occurrences(features, "\"class\": " + std::to_string(c) + ",");
      expected.push_back("class " + std::to_string(c) + " (" + std::to_string(n) + (n == 1 ? " feature)" : " features)"));
    }
    test::expectLabelsDrawn(svg, expected);
  }
}

TEST(SalientCli, RefusesABadUpAxisBeforeAnyWork) {
  const std::string dir = test::tempDir("salient-up");
  test::writeText(dir + "/tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  test::expectRefused("salient " + dir + "/tet.off -o " + dir + "/out --up w", "--up w: expected x, y, z");
  EXPECT_FALSE(test::fileExists(dir + "/out"));
}

TEST(SalientCli, RefusesAPointCloud) {
  const std::string dir = test::tempDir("salient-bad");
  // With normals too: curvature would work, descriptors would not.
  test::writeText(dir + "/pts.xyz", "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n");
  const auto r = test::runMscale("salient " + dir + "/pts.xyz -o " + dir + "/out");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("no faces"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pts.xyz"), std::string::npos) << r.err;
  EXPECT_FALSE(test::fileExists(dir + "/out/salient.json"));
  // A ball past the unit box is refused by the curvature, as in `mscale curvature`.
  test::writeText(dir + "/tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  test::expectRefused("salient " + dir + "/tet.off -o " + dir + "/out --radii 0.03,3", "radius 3 is larger than the unit box");
  EXPECT_FALSE(test::fileExists(dir + "/out/salient.json"));
}
