#include "pdeode/analysis/spectrum.h"

#include <Eigen/Eigenvalues>
#include <Spectra/GenEigsRealShiftSolver.h>
#include <Spectra/GenEigsSolver.h>
#include <Spectra/MatOp/SparseGenMatProd.h>
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>

#include "pdeode/core/error.h"
#include "pdeode/numerics/block_shifted_solver.h"
#include "pdeode/numerics/dense_eigenvalues.h"
#include "pdeode/numerics/shifted_low_rank_solver.h"

namespace pdeode::analysis {

Eigen::VectorXcd ClosedLoopEigenvalues(const SparseMatrix& a, Eigen::Index max_size) {
  PDEODE_DEMAND(a.rows() == a.cols());
  if (a.rows() > max_size) {
    throw InputError(fmt::format(
        "the closed loop has {} states; its full spectrum is computed densely up to {} states "
        "(lower pde.resolution for the spectral analysis)",
        a.rows(), max_size));
  }
  if (a.rows() == 0) return {};
  try {
    return numerics::DenseEigenvalues(Eigen::MatrixXd(a));
  } catch (const NumericalError& error) {
    throw NumericalError(fmt::format("the closed-loop spectrum: {}", error.what()));
  }
}

namespace {

/// y = (A − σI)⁻¹ x for Spectra. A loop with a low-rank part (a plate's gains) is solved by its
/// blocks where it has them (numerics/block_shifted_solver.h); otherwise KLU on the whole loop,
/// which orders its few dense rows and columns last (Eigen's SparseLU, Spectra's own operator,
/// fills in on them: 3 GB at 4·10⁴ states), the low-rank part by Woodbury.
class ShiftInvert {
 public:
  using Scalar = double;
  ShiftInvert(const numerics::SparsePlusLowRank& a, bool by_blocks)
      : blocks_(a.rank() > 0 || by_blocks ? numerics::BlockShiftedSolver::Create(a) : nullptr),
        whole_(blocks_ ? nullptr : std::make_unique<numerics::ShiftedLowRankSolver>(a)),
        rows_(a.rows()) {}
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return rows_; }
  void set_shift(double sigma) {
    try {
      if (blocks_) {
        blocks_->Factor(-sigma, 1.0);
      } else {
        whole_->Factor(-sigma, 1.0);
      }
    } catch (const NumericalError& error) {
      throw std::invalid_argument(error.what());
    }
  }
  void perform_op(const double* x_in, double* y_out) const {
    std::copy(x_in, x_in + rows(), y_out);
    if (blocks_) {
      blocks_->Solve(y_out, /*refine=*/true);
    } else {
      whole_->Solve(y_out, /*refine=*/true);
    }
  }
  /// How the solves are done, for the verification's record.
  std::string Describe() const { return blocks_ ? "by the loop's blocks: " + blocks_->Describe() : ""; }

 private:
  std::unique_ptr<numerics::BlockShiftedSolver> blocks_;
  std::unique_ptr<numerics::ShiftedLowRankSolver> whole_;
  Eigen::Index rows_;
};

}  // namespace

Eigen::VectorXcd DecisiveEigenvalues(const SparseMatrix& a, Eigen::Index count, double shift,
                                     Eigen::Index dense_limit, std::string* how, const std::string& what,
                                     bool by_blocks) {
  return DecisiveEigenvalues(numerics::SparsePlusLowRank(a), count, shift, dense_limit, how, what, {}, by_blocks);
}

GramSimilarity GramSimilarity::For(const SparseMatrix& gram,
                                   const std::vector<std::pair<Eigen::Index, Eigen::Index>>& blocks) {
  GramSimilarity similarity;
  for (const auto& [offset, size] : blocks) {
    if (size == gram.rows() && size > 0) similarity.offsets.push_back(offset);
  }
  if (similarity.offsets.empty()) return similarity;
  const Eigen::LLT<Eigen::MatrixXd> cholesky{Eigen::MatrixXd(gram)};
  if (cholesky.info() != Eigen::Success) return {};
  similarity.lower = cholesky.matrixL();
  return similarity;
}

namespace {

// All eigenvalues of S A S⁻¹ (the blocks' rows times Lᵀ, their columns times L⁻ᵀ).
Eigen::VectorXcd DenseEigenvaluesIn(const SparseMatrix& a, Eigen::Index max_size, const GramSimilarity& similarity) {
  if (similarity.empty()) return ClosedLoopEigenvalues(a, max_size);
  if (a.rows() > max_size) return ClosedLoopEigenvalues(a, max_size);  // its refusal
  Eigen::MatrixXd m(a);
  const Eigen::Index nz = similarity.lower.rows();
  const auto lower = similarity.lower.triangularView<Eigen::Lower>();
  for (const Eigen::Index offset : similarity.offsets) {
    PDEODE_DEMAND(offset >= 0 && offset + nz <= m.rows());
    m.middleRows(offset, nz) = similarity.lower.transpose() * m.middleRows(offset, nz);
    // X L⁻ᵀ = (L⁻¹ Xᵀ)ᵀ
    m.middleCols(offset, nz) = lower.solve(m.middleCols(offset, nz).transpose()).transpose();
  }
  try {
    return numerics::DenseEigenvalues(m);
  } catch (const NumericalError& error) {
    throw NumericalError(fmt::format("the closed-loop spectrum: {}", error.what()));
  }
}

}  // namespace

Eigen::VectorXcd DecisiveEigenvalues(const numerics::SparsePlusLowRank& a, Eigen::Index count, double shift,
                                     Eigen::Index dense_limit, std::string* how, const std::string& what,
                                     const GramSimilarity& similarity, bool by_blocks) {
  const Eigen::Index n = a.rows();
  if (n <= dense_limit) {
    if (how != nullptr) *how = fmt::format("dense{}: all {} eigenvalues", similarity.empty() ? "" : " (Gram norm)", n);
    return DenseEigenvaluesIn(a.Assembled(), dense_limit, similarity);
  }
  const Eigen::Index nev = std::max<Eigen::Index>(1, std::min(count, n - 2));
  const Eigen::Index ncv = std::min(n, std::max<Eigen::Index>(2 * nev + 1, 30));
  // The later attempts also accept a Ritz residual of 1e-8 instead of 1e-10: the solves with
  // A − σI of a stiff operator (‖A‖ ∝ N⁴) carry ε cond(A − σI) and cannot reach 1e-10; an
  // eigenvalue to 1e-8 |λ − σ| is ample for the verification (tolerance 2e-2).
  // Second, half as many eigenvalues: the count-th nearest may sit in the accumulating cluster
  // (hundreds of a beam's overdamped grid modes near −1/β), where no Krylov space separates it;
  // the verification looks for a promised eigenvalue the list lacks with a shift of its own.
  struct Attempt {
    double shift;
    Eigen::Index nev, ncv;
    double tolerance;
  };
  const double moved = shift + 10.0 * std::max(1.0, std::abs(shift));
  const Eigen::Index wider = std::min(n, 2 * ncv);
  const Eigen::Index fewer = std::max<Eigen::Index>(1, nev / 2);
  const std::vector<Attempt> attempts{{shift, nev, ncv, 1e-10},
                                      {shift, fewer, std::min(n, std::max<Eigen::Index>(2 * fewer + 1, 30)), 1e-8},
                                      {shift, nev, wider, 1e-8},
                                      {moved, nev, wider, 1e-8}};
  std::string tried;
  for (const auto& attempt : attempts) {
    try {
      ShiftInvert op(a, by_blocks);
      Spectra::GenEigsRealShiftSolver<ShiftInvert> solver(op, attempt.nev, attempt.ncv, attempt.shift);
      solver.init();
      solver.compute(Spectra::SortRule::LargestMagn, &attempt == &attempts.front() ? 1000 : 300, attempt.tolerance);
      if (solver.info() == Spectra::CompInfo::Successful) {
        if (how != nullptr) {
          *how = fmt::format("shift-invert Arnoldi: the {} eigenvalues nearest to {:g} of {}{}", attempt.nev, attempt.shift, n,
                             !op.Describe().empty() ? fmt::format(" ({})", op.Describe())
                             : a.rank() > 0         ? fmt::format(" (a rank-{} part by Woodbury)", a.rank())
                                                    : "");
        }
        return solver.eigenvalues();
      }
    } catch (const std::invalid_argument& error) {
      tried += fmt::format(" ({})", error.what());
    }
    tried += fmt::format("{}{} eigenvalues at shift {:g} with {} Krylov vectors to {:g}", tried.empty() ? "" : "; ",
                         attempt.nev, attempt.shift, attempt.ncv, attempt.tolerance);
  }
  const Eigen::Index dense_fallback = 4 * dense_limit;
  if (n <= dense_fallback) {
    if (how != nullptr) {
      *how = fmt::format("dense{}: all {} eigenvalues (shift-invert Arnoldi did not converge)",
                         similarity.empty() ? "" : " (Gram norm)", n);
    }
    return DenseEigenvaluesIn(a.Assembled(), dense_fallback, similarity);
  }
  throw NumericalError(fmt::format(
      "the spectrum of {} ({} states): shift-invert Arnoldi for its {} eigenvalues nearest to {:g} did not converge "
      "({}); its spectrum accumulates near the shift, as a Kelvin-Voigt beam's does at -1/beta. Try another "
      "pde.resolution, or at most {} states for a dense spectrum",
      what, n, nev, shift, tried, dense_fallback));
}

double SpectralRadius(const SparseMatrix& a) {
  PDEODE_DEMAND(a.rows() == a.cols());
  const Eigen::Index n = a.rows();
  if (n == 0) return 0.0;
  if (n < 64) return ClosedLoopEigenvalues(a, 64).cwiseAbs().maxCoeff();
  // Three values: the fastest modes come in conjugate pairs, often nearly double (a wave's two
  // copies in an observer loop).
  Spectra::SparseGenMatProd<double> product(a);
  Spectra::GenEigsSolver<Spectra::SparseGenMatProd<double>> solver(product, 3, std::min<Eigen::Index>(n, 40));
  try {
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 2000, 1e-4);
  } catch (const std::exception&) {
    // Spectra's small dense Schur steps throw on overflowing entries (a speed of 1e200 over h):
    // no estimate, as when it does not converge.
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (solver.info() != Spectra::CompInfo::Successful) return std::numeric_limits<double>::quiet_NaN();
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

double SpectralAbscissa(const Eigen::VectorXcd& eigenvalues) {
  double abscissa = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) abscissa = std::max(abscissa, eigenvalues(i).real());
  return abscissa;
}

}  // namespace pdeode::analysis
