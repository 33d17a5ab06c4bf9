// Discrete Ricci flow on the circle-packing metric (seed 000 §2.2, Algorithm 1, Eq. 7 and 12):
// u_i = ln gamma_i, du_i/dt = K_hat_i - K_i on interior vertices, boundary radii fixed (the
// seed's adiabatic boundary). Intrinsic: it sees edge lengths only.
#pragma once
#include <memory>
#include <vector>

#include "mscale/mesh/intrinsic_geometry.h"
#include "mscale/ricci/circle_packing.h"

namespace mscale::ricci {

class RicciFlow {
 public:
  /// Starts from the metric's radii. Target curvature K_hat: 0 at every interior vertex of a
  /// surface with boundary (the seed's flow du/dt = -K); on a closed surface, where curvature
  /// cannot vanish (Gauss-Bonnet: sum K = 2 pi chi), K_hat_i = 2 pi chi A_i / A with A_i the
  /// initial mixed areas: the uniform-curvature metric, consistent with Gauss-Bonnet.
  RicciFlow(const mesh::SurfaceMesh& mesh, CirclePackingMetric metric);

  /// One explicit Euler step u_I += dt (K_hat - K)_I. When the new lengths would break a
  /// triangle inequality, dt is halved (at most 40 times) and the step retried. Returns the dt
  /// taken (0: no valid step was found; the metric is unchanged).
  double step(double dt);

  double time() const { return t_; }
  size_t halvings() const { return halvings_; }
  const std::vector<double>& u() const { return u_; }
  const std::vector<double>& target() const { return target_; }
  /// K at the current metric (angle deficits; boundary vertices: geodesic curvature).
  const std::vector<double>& curvature() const { return K_; }
  const std::vector<double>& lengths() const { return l_; }
  const mesh::IntrinsicGeometry& geometry() const { return *geo_; }

 private:
  void measure();
  const mesh::SurfaceMesh* mesh_;
  CirclePackingMetric metric_;
  std::vector<double> u_, l_, K_, target_;
  std::unique_ptr<mesh::IntrinsicGeometry> geo_;
  double t_ = 0;
  size_t halvings_ = 0;
};

/// Whether every face of `m` satisfies the strict triangle inequality with lengths l.
bool validMetric(const mesh::SurfaceMesh& m, const std::vector<double>& l);

}  // namespace mscale::ricci
