#include "pdeode/numerics/pbh.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

using Complex = std::complex<double>;

namespace {

Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& e) {
  if (e.rows() == 0) return Eigen::VectorXcd(0);
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(Eigen::MatrixXcd(e.cast<Complex>()), false);
  if (schur.info() != Eigen::Success) throw DesignError("PBH test: Schur decomposition failed");
  return schur.matrixT().diagonal();
}

PbhMarginResult Margins(const Eigen::Ref<const Eigen::MatrixXd>& e,
                        const Eigen::Ref<const Eigen::MatrixXd>& extra, bool stack_right) {
  const Eigen::Index n = e.rows();
  PbhMarginResult out;
  out.eigenvalues = Eigenvalues(e);
  out.margins.resize(n);
  out.min_margin = std::numeric_limits<double>::infinity();
  out.scale = std::max(1.0, std::sqrt(e.squaredNorm() + extra.squaredNorm()));
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::MatrixXcd shifted = -e.cast<Complex>();
    shifted.diagonal().array() += out.eigenvalues(i);
    Eigen::MatrixXcd m;
    if (stack_right) {
      m.resize(n, n + extra.cols());
      m << shifted, extra.cast<Complex>();
    } else {
      m.resize(n + extra.rows(), n);
      m << shifted, extra.cast<Complex>();
    }
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(m);
    // min(rows, cols) = n singular values; the last is the smallest.
    out.margins(i) = svd.singularValues()(n - 1);
    if (out.margins(i) < out.min_margin) {
      out.min_margin = out.margins(i);
      out.weakest = i;
    }
  }
  return out;
}

}  // namespace

PbhMarginResult PbhMargins(const Eigen::Ref<const Eigen::MatrixXd>& e,
                           const Eigen::Ref<const Eigen::MatrixXd>& b) {
  PDEODE_THROW_UNLESS(e.rows() == e.cols() && b.rows() == e.rows(),
                      "PbhMargins: E is {}x{} and B is {}x{}", e.rows(), e.cols(), b.rows(),
                      b.cols());
  PDEODE_THROW_UNLESS(e.allFinite() && b.allFinite(), "PbhMargins: non-finite input");
  return Margins(e, b, /*stack_right=*/true);
}

PbhMarginResult PbhObserverMargins(const Eigen::Ref<const Eigen::MatrixXd>& e,
                                   const Eigen::Ref<const Eigen::MatrixXd>& c) {
  PDEODE_THROW_UNLESS(e.rows() == e.cols() && c.cols() == e.rows(),
                      "PbhObserverMargins: E is {}x{} and C is {}x{}", e.rows(), e.cols(),
                      c.rows(), c.cols());
  PDEODE_THROW_UNLESS(e.allFinite() && c.allFinite(), "PbhObserverMargins: non-finite input");
  return Margins(e, c, /*stack_right=*/false);
}

}  // namespace pdeode::numerics
