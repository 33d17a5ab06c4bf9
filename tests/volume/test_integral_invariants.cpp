// Integral-invariant curvature (seed 001 §3.1, REFERENCE §c) against analytic solids: sphere,
// cylinder, torus (convex outer and saddle inner equator); convergence in the lattice
// spacing; independence from the tessellation; the column solid's volume; bad inputs.
#include <gtest/gtest.h>

#include <cmath>


#include "lathe.h"
#include "mscale/core/error.h"
#include "mscale/volume/curvature.h"

using namespace mscale;
using volume::CurvatureOptions;

namespace {
CurvatureOptions absolute(double r, double voxels = 32) {
  CurvatureOptions o;
  o.radii = {r};
  o.normalisedRadii = false;
  o.voxelsPerRadius = voxels;
  return o;
}

/// The largest |k1 - a|, |k2 - b| over the vertices that `use` picks.
template <class Pick>
std::array<double, 3> worst(const PointSet& p, const volume::CurvatureField& f, Pick use, double a, double b) {
  std::array<double, 3> w = {0, 0, 0};
  for (size_t v = 0; v < p.size(); ++v) {
    if (!use(&p.positions[3 * v])) continue;
    const auto& e = f.estimates[v];
    EXPECT_EQ(e.status, volume::CurvatureStatus::Ok);
    w[0] = std::max(w[0], std::fabs(e.k1 - a));
    w[1] = std::max(w[1], std::fabs(e.k2 - b));
    w[2] = std::max(w[2], std::fabs(e.mean - (a + b) / 2));
  }
  return w;
}
/// A closed mesh's enclosed volume, exactly from its triangles (divergence theorem).
double enclosedVolume(const PointSet& p) {
  double v = 0;
  for (const auto& t : p.faces) {
    const double* a = &p.positions[3 * t[0]];
    const double* b = &p.positions[3 * t[1]];
    const double* c = &p.positions[3 * t[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  return std::fabs(v);
}
}  // namespace

TEST(ColumnSolid, VolumeOfAClosedMeshIsItsEnclosedVolume) {
  const PointSet p = lathe::sphere(1.0, 96);
  const double exact = enclosedVolume(p);
  const volume::SolidColumns s(p.positions, p.faces, 0.01, 0.0);
  const auto m = volume::ballMoments(s, {0, 0, 0}, 10.0);  // a ball holding the whole solid
  EXPECT_NEAR(m.volume, exact, 2e-4 * exact);
  for (double x : m.first) EXPECT_NEAR(x, 0, 1e-5);
}

TEST(ColumnSolid, RowsThroughTwoSolidsKeepBothIntervals) {
  // Two spheres on the x axis: rows through both cross four times, so their second interval
  // lives outside the inline (lo, hi) pair. A ball around one sphere must see that one only.
  const PointSet one = lathe::sphere(1.0, 96);
  PointSet two;
  for (double cx : {-1.5, 1.5}) {
    const uint32_t base = uint32_t(two.size());
    for (size_t i = 0; i < one.positions.size(); ++i) two.positions.push_back(one.positions[i] + (i % 3 == 0 ? cx : 0.0));
    for (const auto& t : one.faces) two.faces.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const double exact = enclosedVolume(one);
  const volume::SolidColumns s(two.positions, two.faces, 0.01, 0.0);
  EXPECT_NEAR(volume::ballMoments(s, {0, 0, 0}, 10.0).volume, 2 * exact, 4e-4 * exact);
  for (double cx : {-1.5, 1.5}) {  // radius 1.2: all of its own sphere, none of the other (2 away)
    const auto m = volume::ballMoments(s, {cx, 0, 0}, 1.2);
    EXPECT_NEAR(m.volume, exact, 2e-4 * exact);
    EXPECT_NEAR(m.first[0], 0, 1e-4);
  }
}

TEST(ColumnSolid, OddCrossingsAreNotWatertight) {
  PointSet open = lathe::sphere(1.0, 32);  // without its x > 0 half: the rows (along x) cross once
  std::vector<Triangle> kept;
  for (const auto& t : open.faces)
    if (open.positions[3 * t[0]] + open.positions[3 * t[1]] + open.positions[3 * t[2]] < 0) kept.push_back(t);
  open.faces = kept;
  try {
    const volume::SolidColumns s(open.positions, open.faces, 0.01, 0.0);
    FAIL() << "an open mesh bounded a solid by parity";
  } catch (const volume::NotWatertight& e) {
    EXPECT_NE(std::string(e.what()).find("(odd)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("row y = "), std::string::npos) << e.what();
  }
}

TEST(IntegralInvariants, SphereAtAFifthOfItsRadius) {
  const double R = 1.0;
  const PointSet p = lathe::sphere(R, 256);
  const auto f = volume::integralInvariantCurvature(RunContext(), p, "sphere", absolute(R / 5));
  const auto w = worst(p, f, [](const double*) { return true; }, 1 / R, 1 / R);
  EXPECT_LT(w[0], 0.02 / R);
  EXPECT_LT(w[1], 0.02 / R);
  EXPECT_LT(w[2], 0.02 / R);
  for (size_t v = 0; v < p.size(); v += 97) {  // outward normals
    const double* x = &p.positions[3 * v];
    double d = 0;
    for (int k = 0; k < 3; ++k) d += f.estimates[v].normal[size_t(k)] * x[k] / R;
    EXPECT_GT(d, 0.999);
  }
}

TEST(IntegralInvariants, ErrorShrinksWithTheLatticeSpacing) {
  const PointSet p = lathe::sphere(1.0, 256);
  double previous = 1e9;
  for (double voxels : {4.0, 8.0, 16.0, 32.0}) {
    const auto f = volume::integralInvariantCurvature(RunContext(), p, "sphere", absolute(0.2, voxels));
    double rms = 0;
    for (const auto& e : f.estimates) rms += (e.k1 - 1) * (e.k1 - 1) + (e.k2 - 1) * (e.k2 - 1);
    rms = std::sqrt(rms / double(2 * f.estimates.size()));
    std::printf("voxels per radius %g: rms error of k1, k2 %.5f\n", voxels, rms);
    EXPECT_LT(rms, previous);
    previous = rms;
  }
  EXPECT_LT(previous, 0.01);
}

TEST(IntegralInvariants, CylinderHasOneCurvedDirection) {
  const double R = 1.0;
  const PointSet p = lathe::cylinder(R, 2.0, 256, 0.025);
  const auto f = volume::integralInvariantCurvature(RunContext(), p, "cylinder", absolute(0.2));
  auto middle = [](const double* x) { return std::fabs(x[2]) < 1.0; };
  const auto w = worst(p, f, middle, 1 / R, 0);
  EXPECT_LT(w[0], 0.02);
  EXPECT_LT(w[1], 0.02);
  for (size_t v = 0; v < p.size(); ++v)
    if (middle(&p.positions[3 * v])) { EXPECT_GT(std::fabs(f.estimates[v].dir2[2]), 0.99); }  // k2 along the axis
}

TEST(IntegralInvariants, TorusConvexOutsideSaddleInside) {
  const double R = 2.0, a = 0.5, r = a / 5;
  const PointSet p = lathe::torus(R, a, 512, 128);
  const auto f = volume::integralInvariantCurvature(RunContext(), p, "torus", absolute(r));
  auto ring = [&](double rho) {
    return [=](const double* x) { return std::fabs(x[2]) < 1e-9 && std::fabs(std::hypot(x[0], x[1]) - rho) < 1e-6; };
  };
  const auto outer = worst(p, f, ring(R + a), 1 / a, 1 / (R + a));  // k2 = cos(0)/(R + a)
  const auto inner = worst(p, f, ring(R - a), 1 / a, -1 / (R - a));
  // 4% of the largest curvature: at r = a/5 the estimator's own bias (the O(r^7) terms of
  // REFERENCE §c's expansions, relative O(k r)) is of that order on a non-umbilic surface.
  std::printf("torus at r = a/5: outer k1, k2 errors %.4f %.4f, inner %.4f %.4f (k1 = %g)\n", outer[0], outer[1],
              inner[0], inner[1], 1 / a);
  EXPECT_LT(outer[0], 0.04 / a);
  EXPECT_LT(outer[1], 0.04 / a);
  EXPECT_LT(inner[0], 0.04 / a);
  EXPECT_LT(inner[1], 0.04 / a);
  for (size_t v = 0; v < p.size(); ++v)
    if (ring(R - a)(&p.positions[3 * v])) { EXPECT_LT(f.estimates[v].gaussian, 0); }  // a saddle
}

TEST(IntegralInvariants, IndependentOfTheTessellation) {
  // The coarse torus's vertices are vertices of the fine one (2x finer in both directions).
  const double R = 2.0, a = 0.5;
  const PointSet coarse = lathe::torus(R, a, 256, 64), fine = lathe::torus(R, a, 512, 128);
  const auto fc = volume::integralInvariantCurvature(RunContext(), coarse, "coarse", absolute(0.2));
  const auto ff = volume::integralInvariantCurvature(RunContext(), fine, "fine", absolute(0.2));
  double worstDiff = 0;
  for (size_t i = 0; i < 64; ++i)
    for (size_t k = 0; k < 256; ++k) {
      const auto& c = fc.estimates[i * 256 + k];
      const auto& g = ff.estimates[2 * i * 512 + 2 * k];
      worstDiff = std::max({worstDiff, std::fabs(c.k1 - g.k1), std::fabs(c.k2 - g.k2)});
    }
  // The coarse mesh is a different polyhedron: its faces cut up to a (1 - cos(pi/64)) / 2 =
  // 6e-4 into the tube, which moves V by about that depth over the ball's disk, i.e. H by
  // ~ 8/(3r) * 6e-4/r = 0.04. Bound: 5% of the largest curvature 1/a.
  std::printf("torus 256x64 vs 512x128 at r = 0.2: largest k difference %.4f\n", worstDiff);
  EXPECT_LT(worstDiff, 0.05 / a);
}

TEST(IntegralInvariants, UnitBoxRadiiScaleWithTheModel) {
  const PointSet p = lathe::sphere(3.0, 128);
  CurvatureOptions o;
  o.radii = {0.2};
  const auto f = volume::integralInvariantCurvature(RunContext(), p, "sphere", o);
  EXPECT_NEAR(f.unitScale, 3.0, 1e-12);
  EXPECT_NEAR(f.radii[0], 0.6, 1e-12);
  EXPECT_NEAR(f.estimates[10].k1, 1 / 3.0, 0.02 / 3.0);
}

TEST(IntegralInvariants, RefusesMeshesThatBoundNoSolid) {
  PointSet cloud = lathe::sphere(1.0, 32);
  cloud.faces.clear();
  EXPECT_THROW(volume::integralInvariantCurvature(RunContext(), cloud, "cloud", absolute(0.2)), InputError);
  PointSet flipped = lathe::sphere(1.0, 32);  // one face against its neighbours' orientation
  std::swap(flipped.faces[100][1], flipped.faces[100][2]);
  try {
    volume::integralInvariantCurvature(RunContext(), flipped, "flipped.ply", absolute(0.2));
    FAIL() << "an inconsistently oriented mesh was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flipped.ply"), std::string::npos);
  }
}

namespace {
/// The sphere without its faces below z = zCut: an open cap, normals outward.
PointSet cap(double R, size_t n, double zCut, bool flip) {
  PointSet s = lathe::sphere(R, n);
  std::vector<Triangle> kept;
  for (const auto& t : s.faces) {
    bool low = false;
    for (uint32_t v : t) low = low || s.positions[3 * size_t(v) + 2] < zCut;
    if (!low) kept.push_back(flip ? Triangle{t[0], t[2], t[1]} : t);
  }
  s.faces = kept;
  return s;
}
}  // namespace

TEST(IntegralInvariants, OpenMeshesBoundTheSideTheirNormalsLeave) {
  // A sphere cap (open below z = -0.3): the solid is the ball behind the cap, so k = 1/R away
  // from the rim; with the faces flipped the solid is outside and k = -1/R. Vertices whose ball
  // reaches past the rim are flagged, the others are not.
  const double R = 1.0, r = 0.2;
  for (bool flip : {false, true}) {
    const PointSet p = cap(R, 256, -0.3, flip);
    const auto f = volume::integralInvariantCurvature(RunContext(), p, "cap", absolute(r));
    size_t flagged = 0, checked = 0;
    double worst = 0;
    for (size_t v = 0; v < p.size(); ++v) {
      const double z = p.positions[3 * v + 2];
      const auto& e = f.estimates[v];
      if (z < -0.3 - 1e-9) continue;  // not on the cap
      if (z > 0) {                    // farther than r from the rim
        EXPECT_EQ(e.status, volume::CurvatureStatus::Ok) << v;
        worst = std::max({worst, std::fabs(e.k1 - (flip ? -1 / R : 1 / R)), std::fabs(e.k2 - (flip ? -1 / R : 1 / R))});
        ++checked;
      }
      if (z < -0.25) flagged += e.status == volume::CurvatureStatus::Unreliable;
    }
    std::printf("cap at r = R/5, %s: largest k error %.4f over %zu vertices; %zu flagged near the rim\n",
                flip ? "concave (flipped)" : "convex", worst, checked, flagged);
    // Convex: the closed sphere's 2%. Concave: the ball minus the sphere is a different region
    // whose expansion's next terms are larger at r = R/5 (measured 3.2%); bound 4%.
    EXPECT_LT(worst, flip ? 0.04 / R : 0.02 / R);
    EXPECT_GT(checked, 1000u);
    EXPECT_GT(flagged, 100u);
  }
}

TEST(IntegralInvariants, SameBitsOnOneThreadAndOnAll) {
  const PointSet p = lathe::torus(2.0, 0.5, 128, 48);
  const auto all = volume::integralInvariantCurvature(RunContext(), p, "torus", absolute(0.2, 16));
  const auto one = volume::integralInvariantCurvature(RunContext(1), p, "torus", absolute(0.2, 16));
  ASSERT_EQ(all.estimates.size(), one.estimates.size());
  for (size_t i = 0; i < all.estimates.size(); ++i) {
    EXPECT_EQ(all.estimates[i].k1, one.estimates[i].k1);
    EXPECT_EQ(all.estimates[i].k2, one.estimates[i].k2);
    EXPECT_EQ(all.estimates[i].mean, one.estimates[i].mean);
  }
}

namespace {
/// n points of the Fibonacci spiral on a sphere (those above zCut) with outward normals.
PointSet sphereCloud(double R, size_t n, double zCut) {
  PointSet c;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (size_t i = 0; i < n; ++i) {
    const double z = 1 - (2 * double(i) + 1) / double(n), q = std::sqrt(1 - z * z);
    const double u[3] = {q * std::cos(golden * double(i)), q * std::sin(golden * double(i)), z};
    if (R * z < zCut) continue;
    c.positions.insert(c.positions.end(), {R * u[0], R * u[1], R * u[2]});
    for (int k = 0; k < 3; ++k) c.normals.push_back(float(u[k]));
  }
  return c;
}
}  // namespace

TEST(IntegralInvariants, OrientedPointCloudsOfASphereAndACap) {
  // A sphere as a cloud of 40k oriented points (disks of 2x the spacing, the nearest kept per
  // row): k within 4%. The rows are no closer than half the spacing (22 per radius here, the
  // mesh tests use 32), and the disks' facets add their own noise. The cap's rim points are
  // boundary points; the balls that reach them are flagged.
  const double R = 1.0, r = 0.2;
  const PointSet full = sphereCloud(R, 40000, -2);
  const auto f = volume::integralInvariantCurvature(RunContext(), full, "cloud", absolute(r));
  double worst = 0, rms = 0;
  size_t at = 0;
  for (size_t v = 0; v < f.estimates.size(); ++v) {
    const auto& e = f.estimates[v];
    EXPECT_EQ(e.status, volume::CurvatureStatus::Ok);
    const double err = std::max(std::fabs(e.k1 - 1 / R), std::fabs(e.k2 - 1 / R));
    rms += err * err;
    if (err > worst) worst = err, at = v;
  }
  std::printf("sphere cloud at r = R/5: largest k error %.4f at (%.3f %.3f %.3f), rms %.4f\n", worst, full.positions[3 * at],
              full.positions[3 * at + 1], full.positions[3 * at + 2], std::sqrt(rms / double(f.estimates.size())));
  EXPECT_LT(worst, 0.04 / R);
  EXPECT_LT(std::sqrt(rms / double(f.estimates.size())), 0.02 / R);  // measured 1.76%
  const PointSet capCloud = sphereCloud(R, 40000, -0.3);
  const auto g = volume::integralInvariantCurvature(RunContext(), capCloud, "cap cloud", absolute(r));
  size_t flagged = 0, interiorFlagged = 0;
  for (size_t v = 0; v < capCloud.size(); ++v) {
    const double z = capCloud.positions[3 * v + 2];
    const bool unreliable = g.estimates[v].status == volume::CurvatureStatus::Unreliable;
    flagged += z < -0.25 && unreliable;
    interiorFlagged += z > 0 && unreliable;
  }
  EXPECT_GT(flagged, 100u);
  EXPECT_EQ(interiorFlagged, 0u);
  PointSet bare = full;
  bare.normals.clear();
  EXPECT_THROW(volume::integralInvariantCurvature(RunContext(), bare, "bare.xyz", absolute(r)), InputError);
}
