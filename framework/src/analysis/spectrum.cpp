#include "pdeode/analysis/spectrum.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <limits>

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

double SpectralAbscissa(const Eigen::VectorXcd& eigenvalues) {
  double abscissa = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) abscissa = std::max(abscissa, eigenvalues(i).real());
  return abscissa;
}

}  // namespace pdeode::analysis
