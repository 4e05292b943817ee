#include "pdeode/analysis/spectrum.h"

#include <Eigen/Eigenvalues>
#include <Spectra/GenEigsRealShiftSolver.h>
#include <Spectra/GenEigsSolver.h>
#include <Spectra/MatOp/SparseGenMatProd.h>
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "pdeode/core/error.h"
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

/// y = (A − σI)⁻¹ x for Spectra. KLU orders the loop's few dense rows and columns last (Eigen's
/// SparseLU, Spectra's own operator, fills in on them: 3 GB at 4·10⁴ states), and a low-rank part
/// (a plate's gains) never enters the LU at all.
class ShiftInvert {
 public:
  using Scalar = double;
  explicit ShiftInvert(const numerics::SparsePlusLowRank& a) : solver_(a) {}
  Eigen::Index rows() const { return solver_.rows(); }
  Eigen::Index cols() const { return solver_.rows(); }
  void set_shift(double sigma) {
    try {
      solver_.Factor(-sigma, 1.0);
    } catch (const NumericalError& error) {
      throw std::invalid_argument(error.what());
    }
  }
  void perform_op(const double* x_in, double* y_out) const {
    std::copy(x_in, x_in + rows(), y_out);
    solver_.Solve(y_out, /*refine=*/true);
  }

 private:
  numerics::ShiftedLowRankSolver solver_;
};

}  // namespace

Eigen::VectorXcd DecisiveEigenvalues(const SparseMatrix& a, Eigen::Index count, double shift,
                                     Eigen::Index dense_limit, std::string* how) {
  return DecisiveEigenvalues(numerics::SparsePlusLowRank(a), count, shift, dense_limit, how);
}

Eigen::VectorXcd DecisiveEigenvalues(const numerics::SparsePlusLowRank& a, Eigen::Index count, double shift,
                                     Eigen::Index dense_limit, std::string* how) {
  const Eigen::Index n = a.rows();
  if (n <= dense_limit) {
    if (how != nullptr) *how = fmt::format("dense: all {} eigenvalues", n);
    return ClosedLoopEigenvalues(a.Assembled(), dense_limit);
  }
  const Eigen::Index nev = std::max<Eigen::Index>(1, std::min(count, n - 2));
  const Eigen::Index ncv = std::min(n, std::max<Eigen::Index>(2 * nev + 1, 30));
  try {
    ShiftInvert op(a);
    Spectra::GenEigsRealShiftSolver<ShiftInvert> solver(op, nev, ncv, shift);
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
    if (solver.info() != Spectra::CompInfo::Successful) {
      throw NumericalError(fmt::format(
          "the closed-loop spectrum ({} states): shift-invert Arnoldi for {} eigenvalues near {:g} "
          "did not converge; lower pde.resolution below {} states for a dense spectrum",
          n, nev, shift, dense_limit));
    }
    if (how != nullptr) {
      *how = fmt::format("shift-invert Arnoldi: the {} eigenvalues nearest to {:g} of {}{}", nev, shift, n,
                         a.rank() > 0 ? fmt::format(" (a rank-{} part by Woodbury)", a.rank()) : "");
    }
    return solver.eigenvalues();
  } catch (const std::invalid_argument& error) {
    throw NumericalError(fmt::format("the closed-loop spectrum ({} states): {} (shift {:g})", n, error.what(), shift));
  }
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
