// Discrete Ricci flow on the circle-packing metric (seed 000 §2.2, Algorithm 1, Eq. 7 and 12):
// u_i = ln gamma_i, du_i/dt = K_hat_i - K_i on interior vertices, boundary radii fixed (the
// seed's adiabatic boundary). Intrinsic: it sees edge lengths only.
#pragma once
#include <cmath>
#include <memory>
#include <vector>

#include "mscale/mesh/intrinsic_geometry.h"
#include "mscale/ricci/circle_packing.h"
#include "mscale/ricci/edge_matrix.h"

namespace mscale::ricci {

enum class TimeScheme {
  /// u += dt (K_hat - K): Algorithm 1 as printed. Stable only for dt < 2 / lambda_max(L),
  /// which a sliver face of a scanned mesh makes tiny.
  Explicit,
  /// Linearly implicit Euler: (I + dt L) du = dt (K_hat - K), L = dK/du (the power-centre
  /// Jacobian). Follows the same curvature diffusion dK/dt = -L K (exact for its linearisation:
  /// the error per step is O(dt^2), like the explicit step's) and is stable for any dt while
  /// L is positive semi-definite (every I_ij >= 0). The default.
  LinearlyImplicit,
};

/// What a step does when its new lengths would make a face degenerate (break its triangle
/// inequality). On the degenerate-angle extension (Luo; Bobenko, Pinkall, Springborn 2015) the
/// angles of a collapsing face go continuously to (0, 0, pi), so K stays continuous in u and the
/// flow goes on through the collapse: halving only shortens the step, it is not needed for the
/// flow to be defined.
enum class Degeneration {
  /// Halve dt, at most RicciFlow::kDegenerateHalvings times, then take the step on the
  /// extension. The flow of mscale's rounds 1 and 2: on a noisy mesh (armadillo, 7.5% noise)
  /// 82% of the steps halved 6 times, and its flow took 36 to 53 minutes (projected).
  HalveFirst,
  /// Take the step on the extension at once; its length is left to the local error control
  /// when that is on (setLocalErrorTolerance; `mscale igss` turns it on). RicciFlow's default.
  Extend,
};

struct StepReport {
  double dt = 0;          // the step taken (0: none was valid; the metric is unchanged)
  size_t halvings = 0;    // retries: times the step was tried again shorter
  size_t cgIterations = 0;
  size_t degenerateFaces = 0;  // faces on the degenerate-angle extension after the step
  double localError = 0;  // the estimate of the step taken (with local error control)
};

class RicciFlow {
 public:
  /// Starts from the metric's radii. Target curvature K_hat: 0 at every interior vertex of a
  /// surface with boundary (the seed's flow du/dt = -K); on a closed surface, where curvature
  /// cannot vanish (Gauss-Bonnet: sum K = 2 pi chi), K_hat_i = 2 pi chi A_i / A with A_i the
  /// initial mixed areas: the uniform-curvature metric, consistent with Gauss-Bonnet.
  RicciFlow(const mesh::SurfaceMesh& mesh, CirclePackingMetric metric,
            TimeScheme scheme = TimeScheme::LinearlyImplicit);

  /// One step of at most dt (StepReport::dt says how long). With the local error control on,
  /// the step starts from the length the last step's error suggested, and a step whose error
  /// passes the tolerance is retried shorter. A face that degenerates is taken onto the
  /// degenerate-angle extension (Degeneration::Extend; with HalveFirst only after halving dt
  /// kDegenerateHalvings times; faces/neutral.ply has a boundary sliver that collapses at
  /// t = 0.0616 whatever the step). An edge of length^2 <= 0, a non-finite value or an implicit
  /// system that is not positive definite halves dt, up to 40 times in all.
  StepReport step(double dt);
  static constexpr size_t kDegenerateHalvings = 6;
  /// A linearly implicit step whose CG solve stalls above its 1e-12 target is still taken when
  /// its relative residual is at most this.
  static constexpr double kAcceptedResidual = 1e-6;
  /// CG iterations per implicit solve. Clean scans need tens (igea: 11 per step); on a noisy
  /// mesh (armadillo with 7.5% noise) the system is badly conditioned and 10 V + 100 iterations
  /// made one step take minutes; past this the step is halved instead.
  static constexpr size_t kMaxCgIterations = 2000;

  /// Newton's method on the Ricci energy to the converged metric: L_FF du = (K_hat - K)_F,
  /// with the step halved until the metric is valid and max |K_hat - K| decreases. Stops at
  /// max |K_hat - K| <= tol. Returns the Newton steps taken.
  size_t solveToTarget(double tol, size_t maxSteps = 200);

  double time() const { return t_; }
  size_t halvings() const { return halvings_; }
  const std::vector<double>& u() const { return u_; }
  const std::vector<double>& target() const { return target_; }
  /// K at the current metric (angle deficits; boundary vertices: geodesic curvature).
  const std::vector<double>& curvature() const { return K_; }
  const std::vector<double>& lengths() const { return l_; }
  const mesh::IntrinsicGeometry& geometry() const { return *geo_; }
  /// max over free vertices of |K_hat - K|.
  double targetGap() const;
  /// L = dK/du at the current metric.
  EdgeMatrix jacobian() const;
  /// Solves the implicit steps with `solver` (nullptr: sequential CG). Not owned.
  void setSolver(const LinearSolver* solver) { solver_ = solver; }
  void setDegeneration(Degeneration d) { degeneration_ = d; }
  Degeneration degeneration() const { return degeneration_; }
  /// Local error control (0: off, every step as long as asked unless halved): a step whose
  /// estimated local error in u = ln gamma (max over vertices) passes `tol` is retried shorter,
  /// and the next one starts from the length the estimate suggests, never longer than asked.
  /// The estimate is in step(); the tolerance of `mscale igss` is igss::ScaleSpaceOptions's.
  void setLocalErrorTolerance(double tol) { tolerance_ = tol; }
  /// Vertices whose u changes: interior, not isolated.
  const std::vector<uint8_t>& freeVertices() const { return free_; }

 private:
  /// Moves to radii exp(u) when every length is positive and finite and, unless
  /// allowNewDegenerate, no face becomes degenerate that was not; false leaves the metric as it was.
  bool tryMetric(std::vector<double>& u, bool allowNewDegenerate);
  /// The metric at radii exp(u), or nullptr where tryMetric would refuse it.
  struct Metric {
    std::vector<double> u, l, K;
    std::vector<uint8_t> degenerate;
    std::unique_ptr<mesh::IntrinsicGeometry> geo;
  };
  std::unique_ptr<Metric> evaluate(std::vector<double> u, bool allowNewDegenerate) const;
  void commit(Metric&& next);
  size_t degenerateCount() const { return geo_ ? geo_->degenerateCount() : 0; }
  const mesh::SurfaceMesh* mesh_;
  CirclePackingMetric metric_;
  TimeScheme scheme_;
  std::vector<double> u_, l_, K_, target_;
  std::vector<uint8_t> free_, degenerate_;
  std::unique_ptr<mesh::IntrinsicGeometry> geo_;
  std::unique_ptr<EdgeMatrix> pattern_;  // the mesh's matrix sparsity, built once
  double t_ = 0;
  size_t halvings_ = 0;
  const LinearSolver* solver_ = nullptr;
  CgBuffers cg_;
  Degeneration degeneration_ = Degeneration::Extend;
  double tolerance_ = 0, suggested_ = HUGE_VAL;
};

/// Whether every face of `m` satisfies the strict triangle inequality with lengths l.
bool validMetric(const mesh::SurfaceMesh& m, const std::vector<double>& l);

}  // namespace mscale::ricci
