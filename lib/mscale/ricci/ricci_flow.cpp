#include "mscale/ricci/ricci_flow.h"
#include "mscale/core/error.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "mscale/ricci/curvature_jacobian.h"

namespace mscale::ricci {

bool validMetric(const mesh::SurfaceMesh& m, const std::vector<double>& l) {
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const double a = l[m.faceEdge(f, 0)], b = l[m.faceEdge(f, 1)], c = l[m.faceEdge(f, 2)];
    if (!(a > 0 && b > 0 && c > 0 && a < b + c && b < a + c && c < a + b)) return false;
  }
  return true;
}

RicciFlow::RicciFlow(const mesh::SurfaceMesh& mesh, CirclePackingMetric metric, TimeScheme scheme)
    : mesh_(&mesh), metric_(std::move(metric)), scheme_(scheme) {
  const size_t V = mesh.vertexCount();
  u_.resize(V);
  free_.resize(V);
  for (size_t v = 0; v < V; ++v) {
    u_[v] = std::log(metric_.gamma[v]);
    free_[v] = !mesh.isBoundaryVertex(v) && !mesh.isIsolated(v);
  }
  pattern_ = std::make_unique<EdgeMatrix>(mesh);
  std::vector<double> u = u_;
  degenerate_.assign(mesh.faceCount(), 0);
  if (!tryMetric(u, false) || degenerateCount() > 0)
    throw UsageError("RicciFlow: the initial metric violates a triangle inequality");
  target_.assign(V, 0.0);
  if (mesh.boundaryLoops().empty()) {
    double A = 0;
    std::vector<double> Ai(V, 0.0);
    for (size_t v = 0; v < V; ++v)
      if (!mesh.isIsolated(v)) Ai[v] = geo_->mixedArea(v), A += Ai[v];
    for (size_t v = 0; v < V; ++v) target_[v] = 2 * M_PI * double(mesh.eulerCharacteristic()) * Ai[v] / A;
  }
}

std::unique_ptr<RicciFlow::Metric> RicciFlow::evaluate(std::vector<double> u, bool allowNewDegenerate) const {
  auto next = std::make_unique<Metric>();
  next->l = metric_.lengths(*mesh_, u);
  for (double x : next->l)
    if (!(x > 0 && std::isfinite(x))) return nullptr;
  const std::vector<double>& l = next->l;
  next->degenerate.resize(mesh_->faceCount());
  tbb::parallel_for(size_t(0), next->degenerate.size(), [&](size_t f) {
    const double a = l[mesh_->faceEdge(f, 0)], b = l[mesh_->faceEdge(f, 1)], c = l[mesh_->faceEdge(f, 2)];
    next->degenerate[f] = !(a < b + c && b < a + c && c < a + b);
  });
  if (!allowNewDegenerate)
    for (size_t f = 0; f < next->degenerate.size(); ++f)
      if (next->degenerate[f] && !degenerate_[f]) return nullptr;
  next->u = std::move(u);
  next->geo = std::make_unique<mesh::IntrinsicGeometry>(*mesh_, next->l, mesh::IntrinsicGeometry::Degenerate::Extend);
  next->K.resize(mesh_->vertexCount());
  tbb::parallel_for(size_t(0), next->K.size(), [&](size_t v) { next->K[v] = next->geo->angleDeficit(v); });
  return next;
}

void RicciFlow::commit(Metric&& next) {
  u_ = std::move(next.u);
  l_ = std::move(next.l);
  K_ = std::move(next.K);
  degenerate_ = std::move(next.degenerate);
  geo_ = std::move(next.geo);
}

bool RicciFlow::tryMetric(std::vector<double>& u, bool allowNewDegenerate) {
  std::unique_ptr<Metric> next = evaluate(u, allowNewDegenerate);
  if (!next) return false;
  commit(std::move(*next));
  return true;
}

double RicciFlow::targetGap() const {
  double g = 0;
  for (size_t v = 0; v < K_.size(); ++v)
    if (free_[v]) g = std::max(g, std::fabs(target_[v] - K_[v]));
  return g;
}

EdgeMatrix RicciFlow::jacobian() const {
  std::vector<double> gamma(u_.size());
  tbb::parallel_for(size_t(0), u_.size(), [&](size_t v) { gamma[v] = std::exp(u_[v]); });
  EdgeMatrix L = *pattern_;
  curvatureJacobian(*mesh_, l_, gamma, L);
  return L;
}

StepReport RicciFlow::step(double dt) {
  const size_t V = u_.size();
  StepReport rep;
  const bool controlled = tolerance_ > 0;
  // A step the caller cut short (to land on a saved time) says nothing about the next one's
  // length: it keeps the suggestion it started from.
  bool cutByCaller = controlled && dt < suggested_;
  if (controlled) dt = std::min(dt, suggested_);
  std::vector<double> rhs(V, 0.0), du(V, 0.0), u(V);
  for (size_t v = 0; v < V; ++v)
    if (free_[v]) rhs[v] = target_[v] - K_[v];
  std::unique_ptr<EdgeMatrix> L, system;
  if (scheme_ == TimeScheme::LinearlyImplicit) {
    L = std::make_unique<EdgeMatrix>(jacobian());
    system = std::make_unique<EdgeMatrix>(*L);
  }
  const size_t halvingsBeforeExtension = degeneration_ == Degeneration::Extend ? 0 : kDegenerateHalvings;
  for (double shorter = 0.5; rep.halvings <= 40; ++rep.halvings, ++halvings_, dt *= shorter, shorter = 0.5) {
    for (size_t v = 0; v < V; ++v) du[v] = dt * rhs[v];
    if (system) {
      // (I + dt L) du = dt rhs, divided by dt: (I / dt + L) du = rhs. Start: the explicit step
      // (the last step's du, scaled, was tried: the same 29.5 iterations per solve).
      for (size_t v = 0; v < V; ++v) system->diagonal[v] = L->diagonal[v] + 1 / dt;
      const SolveReport s = solver_ ? solver_->solve(*system, free_, rhs, du, 1e-12)
                                    : solveConjugateGradient(*system, free_, rhs, du, 1e-12, std::min<size_t>(10 * V + 100, kMaxCgIterations), &cg_);
      rep.cgIterations += s.iterations;
      // On badly shaped metrics (a noisy armadillo at t = 0.58) CG can stall above 1e-12 for
      // every step size; an implicit step solved to 1e-6 is still a sound step, not a reason to fail.
      if (!s.converged && !(s.relativeResidual <= kAcceptedResidual)) continue;
    }
    for (size_t v = 0; v < V; ++v) u[v] = u_[v] + du[v];
    std::unique_ptr<Metric> next = evaluate(u, rep.halvings >= halvingsBeforeExtension);
    if (!next) continue;
    if (controlled) {
      // The local error of an Euler step is dt^2/2 |u''| ~ dt/2 |f(u_n+1) - f(u_n)| with
      // f = K_hat - K: the gap between this step and the trapezoidal step from the same
      // slopes (the embedded pair of Heun's method; Hairer, Norsett, Wanner I, II.4). An
      // error e ~ dt^2 suggests the step dt sqrt(tol / e). The safety factor 0.8 and the growth
      // of at most 1.5 per step: on the noisy armadillo 0.16 retries per step (with 0.9
      // and 2, 0.28, and 6% more solves in all).
      // A non-finite K counts as an error past any tolerance. K is continuous in u on the
      // extension, so e -> 0 with dt and the retries end well within the 40 attempts.
      double e = 0;
      for (size_t v = 0; v < V; ++v)
        if (free_[v]) e = std::max(e, std::isfinite(next->K[v]) ? std::fabs(next->K[v] - K_[v]) : HUGE_VAL);
      e *= 0.5 * dt;
      const double ratio = e > 0 ? 0.8 * std::sqrt(tolerance_ / e) : 2.0;
      if (!(e <= tolerance_)) {
        shorter = std::clamp(ratio, 0.1, 0.5);
        cutByCaller = false;
        continue;
      }
      if (!cutByCaller) suggested_ = dt * std::clamp(ratio, 0.5, 1.5);
      rep.localError = e;
    }
    commit(std::move(*next));
    t_ += dt;
    rep.dt = dt;
    rep.degenerateFaces = degenerateCount();
    return rep;
  }
  rep.halvings = 41;
  return rep;
}

size_t RicciFlow::solveToTarget(double tol, size_t maxSteps) {
  const size_t V = u_.size();
  size_t steps = 0;
  for (double gap = targetGap(); gap > tol && steps < maxSteps; ++steps) {
    std::vector<double> rhs(V, 0.0), du(V, 0.0), u(V);
    double mean = 0, count = 0;
    for (size_t v = 0; v < V; ++v)
      if (free_[v]) rhs[v] = target_[v] - K_[v], mean += rhs[v], ++count;
    // Closed surface: L's kernel is the constant vector (a global scaling changes no angle), and
    // CG needs the right-hand side orthogonal to it; sum(K_hat - K) is 0 up to rounding.
    if (mesh_->boundaryLoops().empty() && count > 0)
      for (size_t v = 0; v < V; ++v)
        if (free_[v]) rhs[v] -= mean / count;
    solveConjugateGradient(jacobian(), free_, rhs, du, 1e-12, 10 * V + 100, &cg_);
    const std::vector<double> start = u_;
    bool accepted = false;
    for (double s = 1; s > 1e-6 && !accepted; s /= 2) {
      for (size_t v = 0; v < V; ++v) u[v] = start[v] + s * du[v];
      if (!tryMetric(u, true)) continue;
      accepted = targetGap() < gap;
      if (!accepted) (void)tryMetric(u = start, true);  // back to the valid start
    }
    if (!accepted) break;
    gap = targetGap();
  }
  return steps;
}

}  // namespace mscale::ricci
