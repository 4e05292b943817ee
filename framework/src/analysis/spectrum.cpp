#include "pdeode/analysis/spectrum.h"

#include <Eigen/Eigenvalues>
#include <Spectra/GenEigsRealShiftSolver.h>
#include <Spectra/MatOp/SparseGenRealShiftSolve.h>
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "pdeode/core/error.h"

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
  const Eigen::MatrixXd dense(a);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(dense, false);
  PDEODE_DEMAND_MSG(solver.info() == Eigen::Success, "the closed-loop eigenvalue iteration did not converge");
  return solver.eigenvalues();
}

Eigen::VectorXcd DecisiveEigenvalues(const SparseMatrix& a, Eigen::Index count, double shift,
                                     Eigen::Index dense_limit, std::string* how) {
  const Eigen::Index n = a.rows();
  if (n <= dense_limit) {
    if (how != nullptr) *how = fmt::format("dense: all {} eigenvalues", n);
    return ClosedLoopEigenvalues(a, dense_limit);
  }
  const Eigen::Index nev = std::max<Eigen::Index>(1, std::min(count, n - 2));
  const Eigen::Index ncv = std::min(n, std::max<Eigen::Index>(2 * nev + 1, 30));
  try {
    Spectra::SparseGenRealShiftSolve<double> op(a);
    Spectra::GenEigsRealShiftSolver<Spectra::SparseGenRealShiftSolve<double>> solver(op, nev, ncv, shift);
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
    if (solver.info() != Spectra::CompInfo::Successful) {
      throw NumericalError(fmt::format(
          "the closed-loop spectrum ({} states): shift-invert Arnoldi for {} eigenvalues near {:g} "
          "did not converge; lower pde.resolution below {} states for a dense spectrum",
          n, nev, shift, dense_limit));
    }
    if (how != nullptr) {
      *how = fmt::format("shift-invert Arnoldi: the {} eigenvalues nearest to {:g} of {}", nev, shift, n);
    }
    return solver.eigenvalues();
  } catch (const std::invalid_argument& error) {
    throw NumericalError(fmt::format("the closed-loop spectrum ({} states): {} (shift {:g})", n, error.what(), shift));
  }
}

double SpectralAbscissa(const Eigen::VectorXcd& eigenvalues) {
  double abscissa = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) abscissa = std::max(abscissa, eigenvalues(i).real());
  return abscissa;
}

}  // namespace pdeode::analysis
