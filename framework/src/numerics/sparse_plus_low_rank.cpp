#include "pdeode/numerics/sparse_plus_low_rank.h"

#include <utility>
#include <vector>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

namespace {

/// Column j of a column-major sparse matrix has outerIndex[j + 1] − outerIndex[j] entries.
Eigen::Index ColumnEntries(const SparseMatrix& m, Eigen::Index j) {
  return m.isCompressed() ? m.outerIndexPtr()[j + 1] - m.outerIndexPtr()[j] : m.innerNonZeroPtr()[j];
}

/// [a b] side by side (same rows).
SparseMatrix Beside(const SparseMatrix& a, const SparseMatrix& b) {
  SparseMatrix joined(a.rows(), a.cols() + b.cols());
  joined.reserve(a.nonZeros() + b.nonZeros());
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    joined.startVec(j);
    for (SparseMatrix::InnerIterator it(a, j); it; ++it) joined.insertBack(it.row(), j) = it.value();
  }
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    joined.startVec(a.cols() + j);
    for (SparseMatrix::InnerIterator it(b, j); it; ++it) joined.insertBack(it.row(), a.cols() + j) = it.value();
  }
  joined.finalize();
  return joined;
}

}  // namespace

double ProductEntries(const SparseMatrix& p, const SparseMatrix& q) {
  PDEODE_DEMAND(p.cols() == q.rows());
  std::vector<double> row_entries(static_cast<std::size_t>(q.rows()), 0.0);
  for (Eigen::Index k = 0; k < q.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(q, k); it; ++it) row_entries[static_cast<std::size_t>(it.row())] += 1.0;
  }
  double entries = 0.0;
  for (Eigen::Index j = 0; j < p.cols(); ++j) {
    entries += static_cast<double>(ColumnEntries(p, j)) * row_entries[static_cast<std::size_t>(j)];
  }
  return entries;
}

SparsePlusLowRank::SparsePlusLowRank(SparseMatrix s)
    : sparse(std::move(s)), left(sparse.rows(), 0), right(0, sparse.cols()) {}

void SparsePlusLowRank::Add(const SparseMatrix& p, const SparseMatrix& q, double fold_limit) {
  PDEODE_DEMAND(p.rows() == rows() && q.cols() == cols() && p.cols() == q.rows());
  if (p.cols() == 0) return;
  if (fold_limit < 0 || ProductEntries(p, q) <= fold_limit) {
    sparse = SparseMatrix(sparse + p * q);
    sparse.makeCompressed();
    return;
  }
  if (left.rows() != rows()) left.resize(rows(), 0), right.resize(0, cols());
  left = Beside(left, p);
  // Q's rows below: Qᵀ side by side, transposed back.
  right = SparseMatrix(Beside(SparseMatrix(right.transpose()), SparseMatrix(q.transpose())).transpose());
  left.makeCompressed();
  right.makeCompressed();
}

void SparsePlusLowRank::Apply(const double* x, double* y) const {
  Eigen::Map<const Eigen::VectorXd> in(x, cols());
  Eigen::Map<Eigen::VectorXd> out(y, rows());
  out.noalias() = sparse * in;
  if (rank() > 0) {
    const Eigen::VectorXd reduced = right * in;
    out.noalias() += left * reduced;
  }
}

Eigen::VectorXd SparsePlusLowRank::operator*(const Eigen::VectorXd& x) const {
  PDEODE_DEMAND(x.size() == cols());
  Eigen::VectorXd y(rows());
  Apply(x.data(), y.data());
  return y;
}

SparseMatrix SparsePlusLowRank::Assembled() const {
  if (rank() == 0) return sparse;
  SparseMatrix assembled = sparse + left * right;
  assembled.makeCompressed();
  return assembled;
}

SparsePlusLowRank SparsePlusLowRank::DiagonalBlock(Eigen::Index offset, Eigen::Index size) const {
  PDEODE_DEMAND(offset >= 0 && size >= 0 && offset + size <= rows() && offset + size <= cols());
  SparsePlusLowRank block(SparseMatrix(sparse.block(offset, offset, size, size)));
  if (rank() > 0) {
    block.left = SparseMatrix(left.block(offset, 0, size, left.cols()));
    block.right = SparseMatrix(right.block(0, offset, right.rows(), size));
  }
  return block;
}

void ApplyTo(const SparsePlusLowRank& m, const double* x, double* y) {
  m.Apply(x, y);
}

void ApplyTo(const SparsePlusLowRank& m, const std::complex<double>* x, std::complex<double>* y) {
  // M is real: M (a + i b) = M a + i M b.
  const Eigen::Map<const Eigen::VectorXcd> in(x, m.cols());
  const Eigen::VectorXd re = in.real(), im = in.imag();
  Eigen::VectorXd out_re(m.rows()), out_im(m.rows());
  m.Apply(re.data(), out_re.data());
  m.Apply(im.data(), out_im.data());
  Eigen::Map<Eigen::VectorXcd> out(y, m.rows());
  out.real() = out_re;
  out.imag() = out_im;
}

}  // namespace pdeode::numerics
