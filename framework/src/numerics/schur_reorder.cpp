#include "pdeode/numerics/schur_reorder.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

using Complex = std::complex<double>;

void SwapAdjacentSchurEntries(Eigen::MatrixXcd& t, Eigen::MatrixXcd& u, Eigen::Index k) {
  const Eigen::Index n = t.rows();
  PDEODE_DEMAND(k >= 0 && k + 1 < n);
  const Complex a = t(k, k);
  const Complex b = t(k + 1, k + 1);
  const Complex off = t(k, k + 1);
  // The 2×2 block [[a, off], [0, b]] has the eigenvector v = [off, b − a]ᵀ for b. A unitary
  // G with first column v/|v| gives G* block G = [[b, *], [0, a]].
  const double nv = std::hypot(std::abs(off), std::abs(b - a));
  if (nv == 0.0) return;  // a == b and off == 0: the block is already diagonal, nothing to do
  const Complex c = off / nv;
  const Complex s = (b - a) / nv;
  // Rows k, k+1 (columns k..n-1): rows ← G* rows, G* = [[conj c, conj s], [−s, c]].
  for (Eigen::Index j = k; j < n; ++j) {
    const Complex x = t(k, j);
    const Complex y = t(k + 1, j);
    t(k, j) = std::conj(c) * x + std::conj(s) * y;
    t(k + 1, j) = -s * x + c * y;
  }
  // Columns k, k+1 (rows 0..k+1 of t, all rows of u): cols ← cols G, G = [[c, −conj s], [s, conj c]].
  auto rotate_columns = [&](Eigen::MatrixXcd& m, Eigen::Index rows) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Complex x = m(i, k);
      const Complex y = m(i, k + 1);
      m(i, k) = c * x + s * y;
      m(i, k + 1) = -std::conj(s) * x + std::conj(c) * y;
    }
  };
  rotate_columns(t, k + 2);
  rotate_columns(u, n);
  t(k + 1, k) = 0.0;  // exactly zero in exact arithmetic; rounding residue is of order eps·|t|
}

OrderedSchur OrderedComplexSchur(const Eigen::Ref<const Eigen::MatrixXcd>& m,
                                 const EigenvalueSelector& select) {
  PDEODE_THROW_UNLESS(m.rows() == m.cols(), "OrderedComplexSchur: matrix is {}x{}, not square",
                      m.rows(), m.cols());
  PDEODE_THROW_UNLESS(m.allFinite(), "OrderedComplexSchur: matrix has non-finite entries");
  OrderedSchur out;
  const Eigen::Index n = m.rows();
  if (n == 0) {
    out.t.resize(0, 0);
    out.u.resize(0, 0);
    return out;
  }
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(Eigen::MatrixXcd(m), /*computeU=*/true);
  if (schur.info() != Eigen::Success) {
    throw DesignError("complex Schur decomposition did not converge");
  }
  out.t = schur.matrixT();
  out.u = schur.matrixU();
  // Stable bubble ordering: each selected entry moves up past the unselected ones above it.
  Eigen::Index next = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!select(out.t(k, k))) continue;
    for (Eigen::Index j = k; j > next; --j) SwapAdjacentSchurEntries(out.t, out.u, j - 1);
    ++next;
  }
  out.selected = next;
  return out;
}

RealInvariantSubspace ComputeRealInvariantSubspace(const Eigen::Ref<const Eigen::MatrixXd>& m,
                                                   const EigenvalueSelector& select) {
  const OrderedSchur schur = OrderedComplexSchur(m.cast<Complex>(), select);
  const Eigen::Index n = m.rows();
  const Eigen::Index k = schur.selected;
  RealInvariantSubspace out;
  out.selected_eigenvalues = schur.t.diagonal().head(k);
  out.other_eigenvalues = schur.t.diagonal().tail(n - k);
  if (k == 0 || k == n) {
    out.basis = Eigen::MatrixXd::Identity(n, n).leftCols(k);
    out.complement = Eigen::MatrixXd::Identity(n, n).rightCols(n - k);
    return out;
  }
  const Eigen::MatrixXcd v = schur.u.leftCols(k);
  Eigen::MatrixXd re_im(n, 2 * k);
  re_im << v.real(), v.imag();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(re_im, Eigen::ComputeFullU);
  const Eigen::VectorXd& sv = svd.singularValues();
  out.realness_defect = (2 * k > k && sv.size() > k) ? sv(k) : 0.0;
  // Exact values are 1 (k times) then 0 (see the file comment); anything else means the selected
  // set was not closed under conjugation (e.g. a pair split by a threshold through it).
  if (sv(k - 1) < 0.5 || out.realness_defect > 1e-6) {
    throw DesignError(fmt::format(
        "the selected eigenvalue set is not closed under complex conjugation (singular values "
        "{:.3e}, {:.3e} of the subspace basis); move the selection threshold away from the "
        "eigenvalues",
        sv(k - 1), out.realness_defect));
  }
  out.basis = svd.matrixU().leftCols(k);
  out.complement = svd.matrixU().rightCols(n - k);
  return out;
}

}  // namespace pdeode::numerics
