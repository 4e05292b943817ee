#include "pdeode/numerics/dense_sylvester.h"

#include <fmt/format.h>

#include <complex>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

using Complex = std::complex<double>;

Eigen::MatrixXcd SolveDenseSylvester(const Eigen::Ref<const Eigen::MatrixXcd>& a,
                                     const Eigen::Ref<const Eigen::MatrixXcd>& b,
                                     const Eigen::Ref<const Eigen::MatrixXcd>& c) {
  const Eigen::Index m = a.rows();
  const Eigen::Index n = b.rows();
  PDEODE_THROW_UNLESS(a.cols() == m && b.cols() == n && c.rows() == m && c.cols() == n,
                      "SolveDenseSylvester: sizes A {}x{}, B {}x{}, C {}x{} are inconsistent",
                      a.rows(), a.cols(), b.rows(), b.cols(), c.rows(), c.cols());
  PDEODE_THROW_UNLESS(a.allFinite() && b.allFinite() && c.allFinite(),
                      "SolveDenseSylvester: non-finite input");
  if (m == 0 || n == 0) return Eigen::MatrixXcd::Zero(m, n);
  Eigen::ComplexSchur<Eigen::MatrixXcd> sa(a), sb(b);
  if (sa.info() != Eigen::Success || sb.info() != Eigen::Success) {
    throw DesignError("SolveDenseSylvester: complex Schur decomposition did not converge");
  }
  const Eigen::MatrixXcd& ta = sa.matrixT();
  const Eigen::MatrixXcd& tb = sb.matrixT();
  const Eigen::MatrixXcd d = sa.matrixU().adjoint() * c * sb.matrixU();
  const double scale = a.norm() + b.norm();
  Eigen::MatrixXcd y(m, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXcd rhs = d.col(k);
    if (k > 0) rhs.noalias() -= y.leftCols(k) * tb.col(k).head(k);
    Eigen::MatrixXcd shifted = ta;
    shifted.diagonal().array() += tb(k, k);
    const double gap = shifted.diagonal().cwiseAbs().minCoeff();
    if (!(gap > 1e-14 * scale)) {
      throw DesignError(fmt::format(
          "Sylvester equation A X + X B = C is singular: A and -B share the eigenvalue near "
          "{:.6g}{:+.6g}i",
          -tb(k, k).real(), -tb(k, k).imag()));
    }
    y.col(k) = shifted.triangularView<Eigen::Upper>().solve(rhs);
  }
  return sa.matrixU() * y * sb.matrixU().adjoint();
}

Eigen::MatrixXd SolveDenseSylvester(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                    const Eigen::Ref<const Eigen::MatrixXd>& b,
                                    const Eigen::Ref<const Eigen::MatrixXd>& c) {
  const Eigen::MatrixXcd x =
      SolveDenseSylvester(Eigen::MatrixXcd(a.cast<Complex>()), Eigen::MatrixXcd(b.cast<Complex>()),
                          Eigen::MatrixXcd(c.cast<Complex>()));
  return x.real();
}

}  // namespace pdeode::numerics
