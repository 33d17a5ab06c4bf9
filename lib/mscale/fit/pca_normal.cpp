#include "mscale/fit/pca_normal.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace mscale::fit {

PcaNormal pcaNormal(const double* xyz, const double q[3], const std::vector<spatial::Neighbor>& nb, size_t wanted) {
  PcaNormal out;
  if (nb.size() < 3) return out;
  // Centroid and covariance about the centroid, both from local coordinates d = p - q.
  double s[3] = {0, 0, 0};
  for (const auto& n : nb)
    for (int k = 0; k < 3; ++k) s[k] += xyz[3 * size_t(n.index) + size_t(k)] - q[k];
  const double inv = 1.0 / double(nb.size());
  const double c[3] = {s[0] * inv, s[1] * inv, s[2] * inv};
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& n : nb) {
    const double* p = xyz + 3 * size_t(n.index);
    const double d[3] = {p[0] - q[0] - c[0], p[1] - q[1] - c[1], p[2] - q[2] - c[2]};
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) cov(a, b) += d[a] * d[b];
  }
  cov(1, 0) = cov(0, 1), cov(2, 0) = cov(0, 2), cov(2, 1) = cov(1, 2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);  // closed form; Eigen scales the matrix first
  Eigen::Vector3d ev = es.eigenvalues();
  // Near a double eigenvalue the closed form is only sqrt(eps) ~ 1e-8 of the largest exact:
  // collinear points showed a middle eigenvalue of 1e-8 of the trace and a normal anywhere.
  // There, the iterative solver (exact to eps) decides.
  if (!(ev[1] > 1e-6 * ev.sum())) {
    es.compute(cov);
    ev = es.eigenvalues();
  }
  const double trace = ev.sum();
  // Collinear or coincident points: the two smallest eigenvalues vanish together, up to the
  // rounding of the input (float positions 100 spacings from their neighbourhood's centre
  // move off a line by 1e-12 of the trace).
  if (!(trace > 0) || !(ev[1] > 1e-10 * trace)) return out;
  Eigen::Vector3d n = es.eigenvectors().col(0);
  n.normalize();
  if (!std::isfinite(n[0] + n[1] + n[2])) return out;
  for (int k = 0; k < 3; ++k) out.normal[k] = float(n[k]);
  out.surfaceVariation = float(std::max(0.0, ev[0]) / trace);
  out.status = wanted && nb.size() < wanted ? FitStatus::Unstable : FitStatus::Stable;
  return out;
}

}  // namespace mscale::fit
