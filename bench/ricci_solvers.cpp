// The linear solves of the Ricci flow of a noisy mesh, side by side (issue 18): the implicit
// system (I / dt + L) du = K_hat - K at several times of the flow (the armadillo with 7.5%
// noise, flowed as `mscale igss` flows it), solved to the flow's relative residual 1e-12 by
// - mscale's Jacobi-preconditioned CG (ricci::solveConjugateGradient, what the flow uses);
// - Eigen's CG with an incomplete Cholesky preconditioner (IncompleteCholesky, zero fill);
// - Eigen's sparse LDL^T (SimplicialLDLT, AMD ordering), its symbolic analysis done once
//   and reused (the sparsity is the mesh's), a numeric factorization per solve.
// For each: seconds per solve (the best of 3), iterations, and the largest gap of its du from the LDL^T one.
// Usage: ricci_solvers MESH [LEVEL [TIMES]] (LEVEL 0.075; TIMES "0,0.5,1,2"). Prints CSV rows
// name,value,unit.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "mscale/igss/scale_space.h"
#include "mscale/io/scan_reader.h"
#include "mscale/ricci/circle_packing.h"
#include "mscale/ricci/ricci_flow.h"
#include "noisy_mesh.h"

using namespace mscale;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The free rows and columns of A as an Eigen matrix, and the map from free index to vertex.
Eigen::SparseMatrix<double> restricted(const ricci::EdgeMatrix& A, const std::vector<uint8_t>& free,
                                       std::vector<int>& index) {
  const mesh::SurfaceMesh& m = A.mesh();
  index.assign(free.size(), -1);
  int n = 0;
  for (size_t v = 0; v < free.size(); ++v)
    if (free[v]) index[v] = n++;
  std::vector<Eigen::Triplet<double>> t;
  for (size_t v = 0; v < free.size(); ++v)
    if (free[v]) t.emplace_back(index[v], index[v], A.diagonal[v]);
  for (size_t e = 0; e < m.edgeCount(); ++e) {
    const auto [a, b] = m.edge(e);
    if (index[a] >= 0 && index[b] >= 0)
      t.emplace_back(index[a], index[b], A.offDiagonal[e]), t.emplace_back(index[b], index[a], A.offDiagonal[e]);
  }
  Eigen::SparseMatrix<double> S(n, n);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ricci_solvers MESH [LEVEL [TIMES]]\n");
    return 2;
  }
  const double level = argc > 2 ? std::stod(argv[2]) : 0.075;
  std::vector<double> times;
  for (std::string list = argc > 3 ? argv[3] : "0,0.5,1,2"; !list.empty();) {
    const size_t comma = list.find(',');
    times.push_back(std::stod(list.substr(0, comma)));
    list = comma == std::string::npos ? "" : list.substr(comma + 1);
  }
  const PointSet p = io::readScan(argv[1]);
  const mesh::SurfaceMesh m(p.size(), p.faces, argv[1], mesh::SurfaceMesh::Isolated::Ignore);
  const auto lengths = bench::noisyLengths(m, p, level);
  ricci::RicciFlow flow(m, ricci::initialMetric(m, lengths));
  const igss::ScaleSpaceOptions defaults;
  flow.setDegeneration(defaults.degeneration);
  flow.setLocalErrorTolerance(defaults.stepTolerance);
  const double dt = defaults.dt;
  ricci::CgBuffers buffers;  // kept between solves, as the flow keeps them
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false;
  double analyse = 0;
  for (double at : times) {
    while (flow.time() < at * (1 - 1e-12))
      if (flow.step(std::min(dt, at - flow.time())).dt == 0) {
        std::fprintf(stderr, "ricci_solvers: no valid step at t = %g\n", flow.time());
        return 1;
      }
    ricci::EdgeMatrix A = flow.jacobian();
    for (double& d : A.diagonal) d += 1 / dt;
    const std::vector<uint8_t>& free = flow.freeVertices();
    std::vector<double> rhs(free.size(), 0.0);
    for (size_t v = 0; v < rhs.size(); ++v)
      if (free[v]) rhs[v] = flow.target()[v] - flow.curvature()[v];
    char tag[32];
    std::snprintf(tag, sizeof tag, "t%g", at);

    // Each solver's best of 3 (the first call also wakes the thread pool).
    std::vector<double> cg(rhs.size());
    ricci::SolveReport r;
    double cgSeconds = HUGE_VAL;
    for (int round = 0; round < 3; ++round) {
      for (size_t v = 0; v < cg.size(); ++v) cg[v] = dt * rhs[v];  // the flow's start: the explicit step
      const auto t0 = std::chrono::steady_clock::now();
      r = ricci::solveConjugateGradient(A, free, rhs, cg, 1e-12, ricci::RicciFlow::kMaxCgIterations, &buffers);
      cgSeconds = std::min(cgSeconds, seconds(t0));
    }

    std::vector<int> index;
    const Eigen::SparseMatrix<double> S = restricted(A, free, index);
    Eigen::VectorXd b(S.rows()), x0(S.rows());
    for (size_t v = 0; v < free.size(); ++v)
      if (index[v] >= 0) b[index[v]] = rhs[v], x0[index[v]] = dt * rhs[v];
    if (!analysed) {
      const auto t0 = std::chrono::steady_clock::now();
      ldlt.analyzePattern(S), analysed = true, analyse = seconds(t0);
    }
    Eigen::VectorXd direct;
    double ldltSeconds = HUGE_VAL;
    for (int round = 0; round < 3; ++round) {
      const auto t0 = std::chrono::steady_clock::now();
      ldlt.factorize(S);
      direct = ldlt.solve(b);
      ldltSeconds = std::min(ldltSeconds, seconds(t0));
    }

    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> ic;
    ic.setTolerance(1e-12);
    ic.setMaxIterations(int(ricci::RicciFlow::kMaxCgIterations));
    Eigen::VectorXd icx;
    double icSeconds = HUGE_VAL;
    for (int round = 0; round < 3; ++round) {
      const auto t0 = std::chrono::steady_clock::now();
      ic.compute(S);
      icx = ic.solveWithGuess(b, x0);
      icSeconds = std::min(icSeconds, seconds(t0));
    }

    double gapCg = 0, gapIc = 0;
    for (size_t v = 0; v < free.size(); ++v)
      if (index[v] >= 0) {
        gapCg = std::max(gapCg, std::fabs(cg[v] - direct[index[v]]));
        gapIc = std::max(gapIc, std::fabs(icx[index[v]] - direct[index[v]]));
      }
    std::printf("ricci_solve_%s_jacobi_cg_seconds,%.4g,s\n", tag, cgSeconds);
    std::printf("ricci_solve_%s_jacobi_cg_iterations,%zu,count\n", tag, r.iterations);
    std::printf("ricci_solve_%s_jacobi_cg_gap_to_ldlt,%.3g,u\n", tag, gapCg);
    std::printf("ricci_solve_%s_ic_cg_seconds,%.4g,s\n", tag, icSeconds);
    std::printf("ricci_solve_%s_ic_cg_iterations,%ld,count\n", tag, long(ic.iterations()));
    std::printf("ricci_solve_%s_ic_cg_gap_to_ldlt,%.3g,u\n", tag, gapIc);
    std::printf("ricci_solve_%s_ldlt_factorize_solve_seconds,%.4g,s\n", tag, ldltSeconds);
    std::fflush(stdout);
  }
  std::printf("ricci_solve_ldlt_analyse_once_seconds,%.4g,s\n", analyse);
  return 0;
}
