#include "pdeode/numerics/riccati.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "pdeode/core/error.h"
#include "pdeode/numerics/dense_sylvester.h"
#include "pdeode/numerics/schur_reorder.h"

namespace pdeode::numerics {

namespace {

struct Residual {
  Eigen::MatrixXd value;
  double relative{0.0};
};

Residual CareResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& x) {
  Residual r;
  const Eigen::MatrixXd atx = a.transpose() * x;
  const Eigen::MatrixXd xgx = x * g * x;
  r.value = atx + atx.transpose() - xgx + q;
  const double ref = q.norm() + 2.0 * atx.norm() + xgx.norm();
  r.relative = ref > 0.0 ? r.value.norm() / ref : r.value.norm();
  return r;
}

}  // namespace

CareSolution SolveCare(const Eigen::Ref<const Eigen::MatrixXd>& a,
                       const Eigen::Ref<const Eigen::MatrixXd>& b,
                       const Eigen::Ref<const Eigen::MatrixXd>& q,
                       const Eigen::Ref<const Eigen::MatrixXd>& r) {
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  PDEODE_THROW_UNLESS(a.cols() == n && b.rows() == n && q.rows() == n && q.cols() == n &&
                          r.rows() == m && r.cols() == m,
                      "SolveCare: sizes A {}x{}, B {}x{}, Q {}x{}, R {}x{} are inconsistent",
                      a.rows(), a.cols(), b.rows(), b.cols(), q.rows(), q.cols(), r.rows(),
                      r.cols());
  PDEODE_THROW_UNLESS(a.allFinite() && b.allFinite() && q.allFinite() && r.allFinite(),
                      "SolveCare: non-finite input");
  PDEODE_THROW_UNLESS((q - q.transpose()).norm() <= 1e-12 * std::max(1.0, q.norm()),
                      "SolveCare: Q is not symmetric");
  PDEODE_THROW_UNLESS((r - r.transpose()).norm() <= 1e-12 * std::max(1.0, r.norm()),
                      "SolveCare: R is not symmetric");
  if (n > 0) {
    const double q_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(q, Eigen::EigenvaluesOnly).eigenvalues()(0);
    PDEODE_THROW_UNLESS(q_min >= -1e-12 * std::max(1.0, q.norm()),
                        "SolveCare: Q must be positive semidefinite (its smallest eigenvalue is {:.6g})", q_min);
  }
  const Eigen::LLT<Eigen::MatrixXd> r_llt(r);
  PDEODE_THROW_UNLESS(r_llt.info() == Eigen::Success, "SolveCare: R is not positive definite");
  const Eigen::MatrixXd g = b * r_llt.solve(b.transpose());  // B R⁻¹ Bᵀ

  Eigen::MatrixXd h(2 * n, 2 * n);
  h << a, -g, -q, -a.transpose();
  // Eigenvalues on the axis are typically defective in H (e.g. an uncontrollable undamped
  // mode), so rounding moves them off it by O(√eps·‖H‖): the tolerance must be that large.
  const double axis_tol = 1e-7 * std::max(1.0, h.norm());
  const RealInvariantSubspace stable = ComputeRealInvariantSubspace(
      h, [](std::complex<double> lambda) { return lambda.real() < 0.0; });
  // The Hamiltonian spectrum is symmetric about the imaginary axis: exactly n stable
  // eigenvalues, none on the axis, is the condition for a stabilising solution.
  double closest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < stable.selected_eigenvalues.size(); ++i) {
    closest = std::min(closest, std::abs(stable.selected_eigenvalues(i).real()));
  }
  for (Eigen::Index i = 0; i < stable.other_eigenvalues.size(); ++i) {
    closest = std::min(closest, std::abs(stable.other_eigenvalues(i).real()));
  }
  if (stable.basis.cols() != n || closest <= axis_tol) {
    throw DesignError(fmt::format(
        "SolveCare: the Hamiltonian has eigenvalues on (or within {:.1e} of) the imaginary axis; "
        "no stabilising solution ((A, B) not stabilisable or (Q, A) not detectable on the axis)",
        axis_tol));
  }
  const Eigen::MatrixXd u1 = stable.basis.topRows(n);
  const Eigen::MatrixXd u2 = stable.basis.bottomRows(n);
  const Eigen::FullPivLU<Eigen::MatrixXd> u1_lu(u1.transpose());
  if (!u1_lu.isInvertible() || u1_lu.rcond() < 1e-14) {
    throw DesignError("SolveCare: the stable subspace has a singular upper block U1");
  }
  Eigen::MatrixXd x = u1_lu.solve(u2.transpose()).transpose();  // X U1 = U2
  CareSolution out;
  out.asymmetry = (x - x.transpose()).norm() / std::max(x.norm(), 1e-300);
  x = (0.5 * (x + x.transpose())).eval();  // eval: x.transpose() aliases x

  Residual res = CareResidual(a, g, q, x);
  for (int step = 0; step < 3 && res.relative > 1e-15; ++step) {
    const Eigen::MatrixXd ac = a - g * x;
    Eigen::MatrixXd delta;
    try {
      delta = SolveDenseSylvester(Eigen::MatrixXd(ac.transpose()), ac, Eigen::MatrixXd(-res.value));
    } catch (const DesignError&) {
      break;
    }
    Eigen::MatrixXd candidate = x + 0.5 * (delta + delta.transpose());
    const Residual cand_res = CareResidual(a, g, q, candidate);
    if (!(cand_res.relative < res.relative)) break;
    x = std::move(candidate);
    res = cand_res;
    ++out.refinement_steps;
  }
  out.x = x;
  out.relative_residual = res.relative;
  out.closed_loop_eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(a - g * x, false).eigenvalues();
  if (n > 0 && !(out.closed_loop_eigenvalues.real().maxCoeff() < 0.0)) {
    throw DesignError(fmt::format(
        "SolveCare: the computed solution is not stabilising (max Re σ(A − B R⁻¹ Bᵀ X) = {:.3e})",
        out.closed_loop_eigenvalues.real().maxCoeff()));
  }
  return out;
}

LqrSolution Lqr(const Eigen::Ref<const Eigen::MatrixXd>& a,
                const Eigen::Ref<const Eigen::MatrixXd>& b,
                const Eigen::Ref<const Eigen::MatrixXd>& q,
                const Eigen::Ref<const Eigen::MatrixXd>& r) {
  const CareSolution care = SolveCare(a, b, q, r);
  LqrSolution out;
  out.x = care.x;
  out.k = -Eigen::LLT<Eigen::MatrixXd>(r).solve(b.transpose() * care.x);
  out.relative_residual = care.relative_residual;
  out.closed_loop_eigenvalues =
      Eigen::EigenSolver<Eigen::MatrixXd>(a + b * out.k, false).eigenvalues();
  return out;
}

}  // namespace pdeode::numerics
