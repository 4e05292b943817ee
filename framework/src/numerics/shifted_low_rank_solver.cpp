#include "pdeode/numerics/shifted_low_rank_solver.h"

#include <fmt/format.h>
#include <klu.h>

#include <algorithm>
#include <type_traits>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

namespace {

template <typename Scalar>
constexpr bool kComplex = !std::is_same_v<Scalar, double>;

/// KLU keeps a complex array as interleaved real and imaginary parts, as std::complex does.
template <typename Scalar>
double* KluValues(Scalar* x) {
  return reinterpret_cast<double*>(x);
}

std::string Shift(double alpha) { return fmt::format("{:g}", alpha); }
std::string Shift(std::complex<double> alpha) { return fmt::format("({:g} + {:g} i)", alpha.real(), alpha.imag()); }

}  // namespace

template <typename Scalar>
struct BasicShiftedLowRankSolver<Scalar>::Klu {
  Klu() { klu_defaults(&common); }
  ~Klu() {
    ReleaseNumeric();
    if (symbolic != nullptr) klu_free_symbolic(&symbolic, &common);
  }
  void ReleaseNumeric() {
    if (numeric == nullptr) return;
    if constexpr (kComplex<Scalar>) {
      klu_z_free_numeric(&numeric, &common);
    } else {
      klu_free_numeric(&numeric, &common);
    }
  }
  klu_common common{};
  klu_symbolic* symbolic{nullptr};
  klu_numeric* numeric{nullptr};
};

template <typename Scalar>
BasicShiftedLowRankSolver<Scalar>::BasicShiftedLowRankSolver(const SparsePlusLowRank& m)
    : m_(m), klu_(std::make_unique<Klu>()) {
  PDEODE_DEMAND(m.rows() == m.cols());
  // S + 0·I: one pattern for every shift, with the diagonal stored (a wave's [[0, I], ...] has none).
  SparseMatrix identity(m.rows(), m.cols());
  identity.setIdentity();
  pattern_ = m.sparse + 0.0 * identity;
  pattern_.makeCompressed();
  s_values_ = Eigen::Map<const Eigen::VectorXd>(pattern_.valuePtr(), pattern_.nonZeros());
  diagonal_.assign(static_cast<std::size_t>(m.rows()), -1);
  for (Eigen::Index j = 0; j < pattern_.outerSize(); ++j) {
    for (Eigen::Index k = pattern_.outerIndexPtr()[j]; k < pattern_.outerIndexPtr()[j + 1]; ++k) {
      if (pattern_.innerIndexPtr()[k] == j) diagonal_[static_cast<std::size_t>(j)] = k;
    }
  }
}

template <typename Scalar>
BasicShiftedLowRankSolver<Scalar>::~BasicShiftedLowRankSolver() = default;

template <typename Scalar>
void BasicShiftedLowRankSolver<Scalar>::SolveSparse(Scalar* x, int columns) const {
  const int n = static_cast<int>(pattern_.rows());
  if constexpr (kComplex<Scalar>) {
    klu_z_solve(klu_->symbolic, klu_->numeric, n, columns, KluValues(x), &klu_->common);
  } else {
    klu_solve(klu_->symbolic, klu_->numeric, n, columns, x, &klu_->common);
  }
}

template <typename Scalar>
void BasicShiftedLowRankSolver<Scalar>::Factor(Scalar alpha, double beta) {
  klu_->ReleaseNumeric();
  factored_ = false;  // until the capacitance is known regular too
  auto& common = klu_->common;
  alpha_ = alpha;
  beta_ = beta;
  const int n = static_cast<int>(pattern_.rows());
  shifted_values_ = (beta * s_values_).template cast<Scalar>();
  for (const Eigen::Index k : diagonal_) shifted_values_(k) += alpha;
  if (klu_->symbolic == nullptr) {
    klu_->symbolic = klu_analyze(n, pattern_.outerIndexPtr(), pattern_.innerIndexPtr(), &common);
    if (klu_->symbolic == nullptr) {
      throw NumericalError(fmt::format("the sparse analysis of {} I + {:g} S ({} states) failed (KLU status {})",
                                       Shift(alpha), beta, n, common.status));
    }
  }
  int* const columns = pattern_.outerIndexPtr();
  int* const rows = pattern_.innerIndexPtr();
  if constexpr (kComplex<Scalar>) {
    klu_->numeric = klu_z_factor(columns, rows, KluValues(shifted_values_.data()), klu_->symbolic, &common);
  } else {
    klu_->numeric = klu_factor(columns, rows, shifted_values_.data(), klu_->symbolic, &common);
  }
  if (klu_->numeric == nullptr || common.status != KLU_OK) {
    throw NumericalError(fmt::format("the sparse LU of {} I + {:g} S ({} states) failed (KLU status {}{})", Shift(alpha),
                                     beta, n, common.status, common.status == KLU_SINGULAR ? ": singular" : ""));
  }
  const Eigen::Index r = m_.rank();
  if (r == 0) {
    factored_ = true;
    return;
  }
  // Z = G⁻¹ β P, one column at a time; the capacitance I_r + Q Z.
  z_ = (beta * Eigen::MatrixXd(m_.left)).template cast<Scalar>();
  SolveSparse(z_.data(), static_cast<int>(r));
  const Matrix capacitance = Matrix::Identity(r, r) + m_.right * z_;
  capacitance_.compute(capacitance);
  const double rcond = capacitance_.rcond();
  if (!(rcond > 1e-14)) {
    throw NumericalError(fmt::format("{} I + {:g} M ({} states, rank-{} update) is singular: the Woodbury "
                                     "capacitance has reciprocal condition {:.1e}",
                                     Shift(alpha), beta, n, r, rcond));
  }
  factored_ = true;
}

template <typename Scalar>
void BasicShiftedLowRankSolver<Scalar>::Solve(Scalar* x, bool refine) const {
  PDEODE_DEMAND(factored_);
  const Eigen::Index n = m_.rows();
  Eigen::Map<Vector> y(x, n);
  const auto solve = [&](Eigen::Map<Vector> v) {
    SolveSparse(v.data(), 1);
    if (m_.rank() == 0) return;
    const Vector reduced = capacitance_.solve(m_.right * v);
    v.noalias() -= z_ * reduced;
  };
  if (!refine || m_.rank() == 0) {
    solve(y);
    return;
  }
  SolveWithRefinement(m_, alpha_, beta_, x, solve);
}

template class BasicShiftedLowRankSolver<double>;
template class BasicShiftedLowRankSolver<std::complex<double>>;

}  // namespace pdeode::numerics
