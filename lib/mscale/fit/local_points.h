// LocalPoints: the neighbours of a centre q in q's frame, in structure-of-arrays form, which
// is what the fixed-point fit kernels stream through (gls.h).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mscale/spatial/kd_tree.h"

namespace mscale::fit {

/// n / |n| in double; zero for a zero or non-finite n (the fits assume unit normals, files may
/// store any length).
inline void unitNormal(const float* n, double out[3]) {
  const double n2 = double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2];
  const bool valid = n2 > 0 && std::isfinite(n2);
  const double s = valid ? 1.0 / std::sqrt(n2) : 0.0;
  for (int k = 0; k < 3; ++k) out[k] = valid ? double(n[k]) * s : 0.0;
}

/// unitNormal of each of n normals.
std::vector<double> unitNormals(const float* normals, size_t n);

/// Positions are p - q rounded once to double (the local frame: huge coordinates such as UTM
/// lose nothing further), normals are unit length in double (unitNormal). `index` is the
/// point's index in the arrays it was gathered from. Every kernel reads a point through these
/// arrays only, so a point contributes the same bits whichever way it was gathered.
struct LocalPoints {
  std::vector<double> x, y, z, nx, ny, nz;
  std::vector<uint32_t> index;

  size_t size() const { return index.size(); }
  void resize(size_t n);
  /// Entry j (< size()) set to the point p with unit normal n (from unitNormal), index i.
  void set(size_t j, const double* p, const double* n, const double q[3], uint32_t i) {
    x[j] = p[0] - q[0], y[j] = p[1] - q[1], z[j] = p[2] - q[2];
    nx[j] = n[0], ny[j] = n[1], nz[j] = n[2];
    index[j] = i;
  }
  /// The same with a raw normal, made unit here.
  void set(size_t j, const double* p, const float* n, const double q[3], uint32_t i) {
    double u[3];
    unitNormal(n, u);
    set(j, p, u, q, i);
  }
  /// The same with the raw normal stored as it is; unitNormals(begin, end) then makes entries
  /// [begin, end) unit, as set() would have.
  void setRaw(size_t j, const double* p, const float* n, const double q[3], uint32_t i) {
    const double u[3] = {double(n[0]), double(n[1]), double(n[2])};
    set(j, p, u, q, i);
  }
  /// unitNormal on entries [begin, end), in one pass over the arrays. The same operations in
  /// the same order, so the same bits; the pass vectorises, where unitNormal per point in a
  /// gather loop waited on its square root and division (the most costly part of a ring sort).
  void unitNormals(size_t begin, size_t end);
};

/// The points of `nb` (indices into xyz / normals), in the order of `nb`. Normals: raw
/// (float) or unit (double, from unitNormals).
void gatherLocal(const double* xyz, const float* normals, const double q[3], const std::vector<spatial::Neighbor>& nb,
                 LocalPoints& out);
void gatherLocal(const double* xyz, const double* unitNormals, const double q[3],
                 const std::vector<spatial::Neighbor>& nb, LocalPoints& out);

/// All points of `tree` (built on xyz) within distance r of `at`, expressed in the frame of q.
void gatherLocal(const spatial::KdTree& tree, const double* xyz, const double* unitNormals, const double q[3],
                 const double at[3], double r, LocalPoints& out);

}  // namespace mscale::fit
