#include "mscale/multiscale/region.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <limits>

#include "mscale/core/error.h"
#include "mscale/core/units.h"
#include "mscale/io/scan_reader.h"
#include "mscale/spatial/kd_tree.h"

namespace mscale::multiscale {

Region Region::parse(const std::string& spec) {
  Region r;
  r.spec_ = spec;
  if (spec.empty() || spec == "all") {
    r.spec_.clear();
    return r;
  }
  const size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon), rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  const std::string usage = "--roi: expected sphere:x,y,z,r | box:x0,y0,z0,x1,y1,z1 | ids:FILE | ply:FILE, got '" + spec + "'";
  if (colon == std::string::npos || rest.empty()) throw UsageError(usage);
  if (kind == "sphere" || kind == "box") {
    const size_t count = kind == "sphere" ? 4 : 6;
    const auto v = parseDoubleList(rest, "--roi " + kind, count);
    std::copy(v.begin(), v.end(), r.v_.begin());
    if (kind == "sphere") {
      r.kind_ = Kind::Sphere;
      if (!(v[3] > 0)) throw UsageError("--roi sphere: the radius must be positive");
    } else {
      r.kind_ = Kind::Box;
      if (!(v[0] <= v[3] && v[1] <= v[4] && v[2] <= v[5])) throw UsageError("--roi box: need x0 <= x1, y0 <= y1, z0 <= z1");
    }
    return r;
  }
  if (kind == "ids") r.kind_ = Kind::Ids;
  else if (kind == "ply") r.kind_ = Kind::Points;
  else throw UsageError(usage);
  r.file_ = rest;
  return r;
}

namespace {
double boxDistance(const std::array<double, 6>& b, const double* p) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double lo = b[size_t(k)] - p[k], hi = p[k] - b[size_t(k + 3)];
    const double e = std::max({lo, hi, 0.0});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

std::vector<uint32_t> readIds(const std::string& file, size_t n) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open the id list");
  std::vector<uint32_t> ids;
  std::string line;
  for (size_t lineNo = 1; std::getline(in, line); ++lineNo) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos) continue;
    const size_t b = line.find_last_not_of(" \t\r");
    const std::string tok = line.substr(a, b - a + 1);
    if (tok.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(file, "line " + std::to_string(lineNo) + ": '" + tok + "' is not a point index");
    // Twenty digits may not fit 64 bits; an index with more digits than n (leading zeros aside)
    // is out of range.
    const size_t digits = tok.size() - std::min(tok.find_first_not_of('0'), tok.size() - 1);
    const unsigned long long v = digits > std::to_string(n).size() ? ULLONG_MAX : std::stoull(tok);
    if (v >= n)
      throw InputError(file, "line " + std::to_string(lineNo) + ": index " + tok + " is out of range (the cloud has " +
                                 std::to_string(n) + " points)");
    ids.push_back(uint32_t(v));
  }
  return ids;
}
}  // namespace

Region Region::ofMembers(std::vector<uint32_t> members, std::string description) {
  Region r;
  r.kind_ = Kind::Members;
  r.spec_ = std::move(description);
  r.members_ = std::move(members);
  return r;
}

Region::Resolved Region::resolve(const double* xyz, size_t n, bool distances, double reach) const {
  Resolved out;
  if (distances) out.distance.assign(n, 0.0);
  switch (kind_) {
    case Kind::Whole:
      out.members.resize(n);
      for (size_t i = 0; i < n; ++i) out.members[i] = uint32_t(i);
      return out;
    case Kind::Sphere:
    case Kind::Box:
      for (size_t i = 0; i < n; ++i) {
        const double* p = xyz + 3 * i;
        double d;
        if (kind_ == Kind::Sphere) {
          const double dx = p[0] - v_[0], dy = p[1] - v_[1], dz = p[2] - v_[2];
          const double d2 = dx * dx + dy * dy + dz * dz;
          const bool inside = d2 <= v_[3] * v_[3];
          d = inside ? 0.0 : std::sqrt(d2) - v_[3];
          if (inside) out.members.push_back(uint32_t(i));
        } else {
          d = boxDistance(v_, p);
          if (d == 0) out.members.push_back(uint32_t(i));
        }
        if (distances) out.distance[i] = d;
      }
      return out;
    case Kind::Ids:
      out.members = readIds(file_, n);
      break;
    case Kind::Members:
      for (uint32_t m : members_)
        if (m >= n)
          throw UsageError(spec_ + ": point index " + std::to_string(m) + " out of range (" + std::to_string(n) + " points)");
      out.members = members_;
      break;
    case Kind::Points: {
      const PointSet sel = io::readScan(file_);
      if (sel.size() == 0) throw InputError(file_, "the selection holds no points");
      const spatial::KdTree tree(xyz, nullptr, n);
      std::vector<spatial::Neighbor> nb;
      for (size_t i = 0; i < sel.size(); ++i) {
        tree.knn(&sel.positions[3 * i], 1, std::numeric_limits<double>::infinity(), nb);
        if (nb.empty()) continue;
        out.members.push_back(nb[0].index);
        out.maxMatchDistance = std::max(out.maxMatchDistance, std::sqrt(nb[0].d2));
      }
      break;
    }
  }
  std::sort(out.members.begin(), out.members.end());
  out.members.erase(std::unique(out.members.begin(), out.members.end()), out.members.end());
  if (distances) {
    // Distance to the nearest member point, up to `reach`.
    std::vector<double> m(3 * out.members.size());
    for (size_t j = 0; j < out.members.size(); ++j) std::copy_n(xyz + 3 * size_t(out.members[j]), 3, &m[3 * j]);
    const spatial::KdTree tree(m.data(), nullptr, out.members.size());
    std::vector<spatial::Neighbor> nb;
    for (size_t i = 0; i < n; ++i) {
      tree.knn(xyz + 3 * i, 1, reach, nb);
      out.distance[i] = nb.empty() ? std::numeric_limits<double>::infinity() : std::sqrt(nb[0].d2);
    }
  }
  return out;
}

}  // namespace mscale::multiscale
