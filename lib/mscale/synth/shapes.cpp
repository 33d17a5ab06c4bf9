#include "mscale/synth/shapes.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "mscale/core/error.h"
#include "mscale/core/json_writer.h"
#include "mscale/core/progress.h"
#include "mscale/io/scan_writer.h"

namespace mscale::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGolden = 0.61803398874989484820;  // 1 / phi

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// Counter-based random numbers: stream `s` of point i under seed.
double uniform01(uint64_t seed, uint64_t i, uint64_t s) {
  const uint64_t h = splitmix(splitmix(seed * 0x2545F4914F6CDD1Dull + s) ^ i);
  return (double(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double gaussian(uint64_t seed, uint64_t i, uint64_t s) {
  const double u1 = uniform01(seed, i, s), u2 = uniform01(seed, i, s + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
}

/// Point i of n on the unit sphere: Fibonacci lattice (uniform) or uniform random (jittered).
std::array<double, 3> direction(const ShapeParams& p, uint64_t i, uint64_t n) {
  double z, phi;
  if (p.sampling == Sampling::Uniform) {
    z = 1.0 - (2.0 * double(i) + 1.0) / double(n);
    phi = 2 * kPi * std::fmod(double(i) * kGolden, 1.0);
  } else {
    z = 2.0 * uniform01(p.seed, i, 1) - 1.0;
    phi = 2 * kPi * uniform01(p.seed, i, 2);
  }
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

/// A radial surface p = r(w) w with normal proportional to w - grad_T r / r.
Sample radial(double r, const double grad[3], const std::array<double, 3>& w) {
  const double gw = grad[0] * w[0] + grad[1] * w[1] + grad[2] * w[2];
  double n[3];
  for (int k = 0; k < 3; ++k) n[k] = w[size_t(k)] - (grad[k] - gw * w[size_t(k)]) / r;
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  Sample s;
  for (int k = 0; k < 3; ++k) {
    s.p[k] = r * w[size_t(k)];
    s.n[k] = float(n[k] / len);
  }
  return s;
}

/// Inverse of F(v) = (R v + r sin v) / (2 pi R) on [0, 2 pi): the area-uniform minor angle.
double torusMinorAngle(double u, double R, double r) {
  double v = 2 * kPi * u;
  for (int it = 0; it < 50; ++it) {
    const double f = (R * v + r * std::sin(v)) - 2 * kPi * R * u;
    const double df = R + r * std::cos(v);
    const double step = f / df;
    v -= step;
    if (std::fabs(step) < 1e-15) break;
  }
  return v;
}

}  // namespace

void validate(const ShapeParams& p) { p.validate(); }

std::vector<std::array<double, 3>> dimpleCentres(const ShapeParams& p) {
  ShapeParams q = p;
  q.sampling = Sampling::Uniform;
  std::vector<std::array<double, 3>> c;
  for (uint32_t j = 0; j < p.dimples; ++j) c.push_back(direction(q, j, p.dimples));
  return c;
}

Sample radialSampleAt(const ShapeParams& p, const std::array<double, 3>& w) {
  const std::string& shape = p.shape;
  if (shape == "sphere") {
    const double g[3] = {0, 0, 0};
    return radial(p.radius, g, w);
  }
  if (shape == "bumpy-sphere") {
    const double f = p.bumpFrequency, a = p.bumpAmplitude * p.radius;
    const double sx = std::sin(f * w[0]), sy = std::sin(f * w[1]), sz = std::sin(f * w[2]);
    const double r = p.radius + a * sx * sy * sz;
    const double g[3] = {a * f * std::cos(f * w[0]) * sy * sz, a * f * sx * std::cos(f * w[1]) * sz,
                         a * f * sx * sy * std::cos(f * w[2])};
    return radial(r, g, w);
  }
  if (shape != "golfball") throw UsageError("'" + shape + "' is not a radial shape");
  static thread_local std::vector<std::array<double, 3>> centres;
  if (centres.size() != p.dimples) centres = dimpleCentres(p);
  const double R = p.radius, rd = p.dimpleRadius, cosLimit = std::cos(std::min(kPi, rd / R));
  double r = R, g[3] = {0, 0, 0};
  for (const auto& c : centres) {
    const double t = w[0] * c[0] + w[1] * c[1] + w[2] * c[2];
    if (t <= cosLimit) continue;
    const double angle = std::acos(std::min(1.0, t));
    const double u = R * angle / rd;  // geodesic distance over the dimple radius
    if (u >= 1) continue;
    r -= p.dimpleDepth * (1 - u * u) * (1 - u * u);
    const double sinA = std::sin(angle);
    if (sinA < 1e-12) continue;  // at the centre the gradient vanishes by symmetry
    // d r / d w = -depth * b'(u) * du/dt * c, with b'(u) = -4u(1-u^2), du/dt = -(R/rd)/sin(angle)
    const double coef = -p.dimpleDepth * (-4 * u * (1 - u * u)) * (-(R / rd) / sinA);
    for (int k = 0; k < 3; ++k) g[k] += coef * c[size_t(k)];
  }
  return radial(r, g, w);
}

Sample sampleAt(const ShapeParams& p, uint64_t i) {
  Sample s{};
  const std::string& shape = p.shape;
  if (shape == "plane-waves") {
    const uint64_t cols = uint64_t(std::ceil(std::sqrt(double(p.points))));
    const double h = p.size / double(cols);
    double x = (double(i % cols) + 0.5) * h, y = (double(i / cols) + 0.5) * h;
    if (p.sampling == Sampling::Jittered) {
      x += (uniform01(p.seed, i, 1) - 0.5) * h;
      y += (uniform01(p.seed, i, 2) - 0.5) * h;
    }
    double z = 0, dzdx = 0;
    for (size_t j = 0; j < p.wavelengths.size(); ++j) {
      const double w = 2 * kPi / p.wavelengths[j];
      z += p.amplitudes[j] * std::sin(w * x);
      dzdx += p.amplitudes[j] * w * std::cos(w * x);
    }
    const double len = std::sqrt(1 + dzdx * dzdx);
    s.p[0] = x, s.p[1] = y, s.p[2] = z;
    s.n[0] = float(-dzdx / len), s.n[1] = 0, s.n[2] = float(1 / len);
  } else if (shape == "sphere" || shape == "bumpy-sphere" || shape == "golfball") {
    s = radialSampleAt(p, direction(p, i, p.points));
  } else if (shape == "torus") {
    const double R = p.radius, r = p.minorRadius;
    double uu, uv;
    if (p.sampling == Sampling::Uniform) {
      uu = std::fmod((double(i) + 0.5) * kGolden, 1.0);
      uv = (double(i) + 0.5) / double(p.points);
    } else {
      uu = uniform01(p.seed, i, 1);
      uv = uniform01(p.seed, i, 2);
    }
    const double a = 2 * kPi * uu, v = torusMinorAngle(uv, R, r);
    const double n[3] = {std::cos(v) * std::cos(a), std::cos(v) * std::sin(a), std::sin(v)};
    for (int k = 0; k < 3; ++k) s.n[k] = float(n[k]);
    s.p[0] = (R + r * std::cos(v)) * std::cos(a);
    s.p[1] = (R + r * std::cos(v)) * std::sin(a);
    s.p[2] = r * std::sin(v);
  } else {
    validate(p);
  }
  if (p.noise > 0) {
    const double e = p.noise * gaussian(p.seed, i, 7);
    for (int k = 0; k < 3; ++k) s.p[k] += e * double(s.n[k]);
  }
  for (int k = 0; k < 3; ++k) s.p[k] += p.offset[size_t(k)];
  return s;
}

std::string truthJson(const ShapeParams& p) {
  JsonWriter j;
  j.beginObject().key("shape").value(p.shape).key("points").value((unsigned long long)p.points);
  j.key("seed").value((unsigned long long)p.seed).key("noise").value(p.noise);
  j.key("sampling").value(p.sampling == Sampling::Uniform ? "uniform" : "jittered");
  j.key("offset").beginArray().value(p.offset[0]).value(p.offset[1]).value(p.offset[2]).endArray();
  j.key("normals").value("exact normals of the noiseless surface");
  if (p.shape == "plane-waves") {
    j.key("size").value(p.size).key("height").value("z = sum_j amplitude_j * sin(2 pi x / wavelength_j)");
    j.key("wavelengths").beginArray();
    for (double v : p.wavelengths) j.value(v);
    j.endArray().key("amplitudes").beginArray();
    for (double v : p.amplitudes) j.value(v);
    j.endArray();
  } else if (p.shape == "torus") {
    j.key("major_radius").value(p.radius).key("minor_radius").value(p.minorRadius);
  } else {
    j.key("radius").value(p.radius);
  }
  if (p.shape == "golfball") {
    j.key("dimples").value(p.dimples).key("dimple_radius").value(p.dimpleRadius).key("dimple_depth").value(p.dimpleDepth);
    // Mean angular spacing of a Fibonacci lattice of D points: sqrt(4 pi / D) radians.
    j.key("dimple_spacing").value(p.radius * std::sqrt(4 * kPi / double(p.dimples)));
    j.key("dimple_profile").value("depth * (1 - (s / dimple_radius)^2)^2 in geodesic distance s");
  }
  if (p.shape == "bumpy-sphere")
    j.key("bump_amplitude").value(p.bumpAmplitude).key("bump_frequency").value(p.bumpFrequency)
        .key("surface").value("r = R (1 + a sin(f x) sin(f y) sin(f z)) for unit direction (x, y, z)");
  j.endObject();
  return j.str();
}

static void writeSyntheticInArena(const RunContext& context, const ShapeParams& p, const std::string& path) {
  validate(p);
  io::AtomicFile file(path);
  io::ScanLayout layout;
  layout.points = p.points;
  layout.normals = true;
  layout.comments = {"mscale synth " + p.shape + " seed " + std::to_string(p.seed)};
  std::unique_ptr<io::ScanWriter> w;
  if (path.size() > 4 && path.substr(path.size() - 4) == ".las") {
    layout.normals = false;  // LAS has no normals; they are in the truth only
    const double off[3] = {p.offset[0], p.offset[1], p.offset[2]};
    w = io::createLasWriter(file.tempPath(), layout, 0, off, 1e-6);
  } else {
    const std::string ext = path.substr(path.find_last_of('.') + 1);
    if (ext == "ply") w = io::createPlyWriter(file.tempPath(), layout);
    else if (ext == "pcd") w = io::createPcdWriter(file.tempPath(), layout);
    else if (ext == "xyz" || ext == "pts" || ext == "txt") w = io::createXyzWriter(file.tempPath(), layout);
    else if (path.find_last_of('.') == std::string::npos || path.find_last_of('.') < path.find_last_of('/') + 1)
      throw UsageError(path + ": the file name has no extension, and synth chooses the format by it: name the file "
                              ".ply, .pcd, .las or .xyz");
    else throw UsageError(path + ": synth writes .ply, .pcd, .las or .xyz");
  }
  const uint64_t chunk = 1 << 16;
  PointSet c;
  std::vector<Sample> samples;
  Progress progress(context, "synth " + p.shape, p.points, "points");
  for (uint64_t b = 0; b < p.points; b += chunk) {
    context.checkInterrupt();
    const size_t n = size_t(std::min(chunk, p.points - b));
    samples.resize(n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) { samples[i] = sampleAt(p, b + i); });
    c.positions.resize(3 * n);
    c.normals.resize(layout.normals ? 3 * n : 0);
    for (size_t i = 0; i < n; ++i) {
      std::copy_n(samples[i].p, 3, &c.positions[3 * i]);
      if (layout.normals) std::copy_n(samples[i].n, 3, &c.normals[3 * i]);
    }
    w->write(c);
    progress.add(n);
  }
  w->close();
  progress.finish();
  io::writeTextFile(path + ".json", truthJson(p) + "\n");
  file.commit();
}

void writeSynthetic(const RunContext& context, const ShapeParams& p, const std::string& path) {
  context.run([&] { writeSyntheticInArena(context, p, path); });
}

}  // namespace mscale::synth
