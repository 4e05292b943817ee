#include "pdeode/numerics/shifted_low_rank_solver.h"

#include <fmt/format.h>
#include <klu.h>

#include <algorithm>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

struct ShiftedLowRankSolver::Klu {
  Klu() { klu_defaults(&common); }
  ~Klu() {
    ReleaseNumeric();
    if (symbolic != nullptr) klu_free_symbolic(&symbolic, &common);
  }
  void ReleaseNumeric() {
    if (numeric != nullptr) klu_free_numeric(&numeric, &common);
  }
  klu_common common{};
  klu_symbolic* symbolic{nullptr};
  klu_numeric* numeric{nullptr};
};

ShiftedLowRankSolver::ShiftedLowRankSolver(const SparsePlusLowRank& m) : m_(m), klu_(std::make_unique<Klu>()) {
  PDEODE_DEMAND(m.rows() == m.cols());
  // S + 0·I: one pattern for every shift, with the diagonal stored (a wave's [[0, I], ...] has none).
  SparseMatrix identity(m.rows(), m.cols());
  identity.setIdentity();
  shifted_ = m.sparse + 0.0 * identity;
  shifted_.makeCompressed();
  s_values_ = Eigen::Map<const Eigen::VectorXd>(shifted_.valuePtr(), shifted_.nonZeros());
  diagonal_.assign(static_cast<std::size_t>(m.rows()), -1);
  for (Eigen::Index j = 0; j < shifted_.outerSize(); ++j) {
    for (Eigen::Index k = shifted_.outerIndexPtr()[j]; k < shifted_.outerIndexPtr()[j + 1]; ++k) {
      if (shifted_.innerIndexPtr()[k] == j) diagonal_[static_cast<std::size_t>(j)] = k;
    }
  }
}

ShiftedLowRankSolver::~ShiftedLowRankSolver() = default;

void ShiftedLowRankSolver::Factor(double alpha, double beta) {
  klu_->ReleaseNumeric();
  auto& common = klu_->common;
  alpha_ = alpha;
  beta_ = beta;
  const int n = static_cast<int>(shifted_.rows());
  Eigen::Map<Eigen::VectorXd> values(shifted_.valuePtr(), shifted_.nonZeros());
  values = beta * s_values_;
  for (const Eigen::Index k : diagonal_) values(k) += alpha;
  if (klu_->symbolic == nullptr) {
    klu_->symbolic = klu_analyze(n, shifted_.outerIndexPtr(), shifted_.innerIndexPtr(), &common);
    if (klu_->symbolic == nullptr) {
      throw NumericalError(fmt::format("the sparse analysis of {:g} I + {:g} S ({} states) failed (KLU status {})",
                                       alpha, beta, n, common.status));
    }
  }
  klu_->numeric = klu_factor(shifted_.outerIndexPtr(), shifted_.innerIndexPtr(), shifted_.valuePtr(), klu_->symbolic, &common);
  if (klu_->numeric == nullptr || common.status != KLU_OK) {
    throw NumericalError(fmt::format("the sparse LU of {:g} I + {:g} S ({} states) failed (KLU status {}{})", alpha,
                                     beta, n, common.status, common.status == KLU_SINGULAR ? ": singular" : ""));
  }
  const Eigen::Index r = m_.rank();
  if (r == 0) return;
  // Z = G⁻¹ β P, one column at a time; the capacitance I_r + Q Z.
  z_ = beta * Eigen::MatrixXd(m_.left);
  klu_solve(klu_->symbolic, klu_->numeric, n, static_cast<int>(r), z_.data(), &common);
  const Eigen::MatrixXd capacitance = Eigen::MatrixXd::Identity(r, r) + m_.right * z_;
  capacitance_.compute(capacitance);
  const double rcond = capacitance_.rcond();
  if (!(rcond > 1e-14)) {
    throw NumericalError(fmt::format("{:g} I + {:g} M ({} states, rank-{} update) is singular: the Woodbury "
                                     "capacitance has reciprocal condition {:.1e}",
                                     alpha, beta, n, r, rcond));
  }
}

void ShiftedLowRankSolver::Solve(double* x, bool refine) const {
  PDEODE_DEMAND(klu_->numeric != nullptr);
  const Eigen::Index n = m_.rows();
  Eigen::Map<Eigen::VectorXd> y(x, n);
  const auto solve = [&](Eigen::Map<Eigen::VectorXd> v) {
    klu_solve(klu_->symbolic, klu_->numeric, static_cast<int>(n), 1, v.data(), &klu_->common);
    if (m_.rank() == 0) return;
    const Eigen::VectorXd reduced = capacitance_.solve(m_.right * v);
    v.noalias() -= z_ * reduced;
  };
  if (!refine || m_.rank() == 0) {
    solve(y);
    return;
  }
  const Eigen::VectorXd b = y;
  solve(y);
  // r = b − (α I + β M) y; y += (α I + β M)⁻¹ r.
  Eigen::VectorXd residual(n);
  m_.Apply(y.data(), residual.data());
  residual = b - alpha_ * y - beta_ * residual;
  solve(Eigen::Map<Eigen::VectorXd>(residual.data(), n));
  y += residual;
}

}  // namespace pdeode::numerics
