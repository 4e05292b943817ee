#include "pdeode/numerics/block_shifted_solver.h"

#include <Eigen/CholmodSupport>
#include <fmt/format.h>

#include <algorithm>
#include <mutex>
#include <optional>
#include <type_traits>

#include "pdeode/core/error.h"
#include "pdeode/numerics/shifted_low_rank_solver.h"

namespace pdeode::numerics {

namespace {

using Index = Eigen::Index;
using Triplet = Eigen::Triplet<double>;

template <typename Scalar>
constexpr bool kComplex = !std::is_same_v<Scalar, double>;

std::string Shift(double alpha) { return fmt::format("{:g}", alpha); }
std::string Shift(std::complex<double> alpha) { return fmt::format("({:g} + {:g} i)", alpha.real(), alpha.imag()); }

/// S(I, I) for an ascending index set I, in I's local numbering.
SparseMatrix Restrict(const SparseMatrix& s, const std::vector<Index>& states) {
  std::vector<Index> local(static_cast<std::size_t>(s.rows()), -1);
  for (std::size_t k = 0; k < states.size(); ++k) local[static_cast<std::size_t>(states[k])] = static_cast<Index>(k);
  std::vector<Triplet> entries;
  for (std::size_t k = 0; k < states.size(); ++k) {
    for (SparseMatrix::InnerIterator it(s, states[k]); it; ++it) {
      const Index i = local[static_cast<std::size_t>(it.row())];
      if (i >= 0) entries.emplace_back(i, static_cast<Index>(k), it.value());
    }
  }
  SparseMatrix block(static_cast<Index>(states.size()), static_cast<Index>(states.size()));
  block.setFromTriplets(entries.begin(), entries.end());
  block.makeCompressed();
  return block;
}

/// METIS draws from one random-number state for the whole process (GKlib's): two analyses on
/// two threads (a verification beside a run) would race on it, and their orderings, so their
/// results, would change from run to run. Every analysis here takes this lock, whatever Scalar.
std::mutex& MetisAnalyses() {
  static std::mutex one_for_the_process;
  return one_for_the_process;
}

bool Identical(const SparseMatrix& a, const SparseMatrix& b) {
  return a.rows() == b.rows() && a.nonZeros() == b.nonZeros() &&
         std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()) &&
         std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), b.valuePtr());
}

}  // namespace

/// One distinct block matrix S_bb and the blocks of the loop that have it.
template <typename Scalar>
struct BasicBlockShiftedSolver<Scalar>::Block {
  std::vector<std::size_t> members;  ///< indices into partition_.blocks
  Index size{0};
  SparsePlusLowRank matrix;          ///< S_bb (for KLU)
  std::optional<Eigen::VectorXd> scale;  ///< d: diag(d) S_bb symmetric
  SparseMatrix scaled_lower;         ///< the lower triangle of diag(d) S_bb, every diagonal entry stored
  Eigen::VectorXd scaled_lower_values;
  std::vector<Index> diagonal;       ///< where each diagonal entry sits in scaled_lower
  using Cholesky = Eigen::CholmodDecomposition<SparseMatrix, Eigen::Lower>;
  std::unique_ptr<Cholesky> cholesky;
  bool negated{false};               ///< Cholesky of −(α D + β D S_bb)
  std::unique_ptr<BasicShiftedLowRankSolver<Scalar>> lu;  ///< KLU: complex, no symmetrizer, or not definite

  void PrepareSymmetric() {
    const Eigen::VectorXd& d = *scale;
    SparseMatrix identity(size, size);
    identity.setIdentity();
    SparseMatrix scaled = d.asDiagonal() * matrix.sparse;
    scaled_lower = SparseMatrix(scaled.triangularView<Eigen::Lower>()) + 0.0 * identity;
    scaled_lower.makeCompressed();
    scaled_lower_values = Eigen::Map<const Eigen::VectorXd>(scaled_lower.valuePtr(), scaled_lower.nonZeros());
    diagonal.assign(static_cast<std::size_t>(size), -1);
    for (Index j = 0; j < size; ++j) {
      for (Index k = scaled_lower.outerIndexPtr()[j]; k < scaled_lower.outerIndexPtr()[j + 1]; ++k) {
        if (scaled_lower.innerIndexPtr()[k] == j) diagonal[static_cast<std::size_t>(j)] = k;
      }
    }
    cholesky = std::make_unique<Cholesky>();
    // L Lᵀ, not L D Lᵀ: CHOLMOD's L D Lᵀ factors an indefinite matrix without pivoting, and
    // only L Lᵀ tells that it is not definite (then the block goes to KLU).
    cholesky->setMode(Eigen::CholmodSimplicialLLt);
    cholesky->cholmod().print = 0;  // "not positive definite" is an answer here, not a warning
    // Nested dissection (METIS) only: on a 2-D grid its factor has about a fifth fewer entries
    // than AMD's, and the analysis is done once.
    cholesky->cholmod().nmethods = 1;
    cholesky->cholmod().method[0].ordering = CHOLMOD_METIS;
    const std::lock_guard<std::mutex> one_at_a_time(MetisAnalyses());
    cholesky->analyzePattern(scaled_lower);
  }

  /// Factors α I + β S_bb; false when the symmetric form is not definite (then use KLU).
  bool FactorSymmetric(double alpha, double beta) {
    Eigen::Map<Eigen::VectorXd> values(scaled_lower.valuePtr(), scaled_lower.nonZeros());
    // The sign that worked last first (a spectrum's shifts repeat it, BDF's never change it).
    for (const bool negate : {negated, !negated}) {
      const double sign = negate ? -1.0 : 1.0;
      values = (sign * beta) * scaled_lower_values;
      for (Index j = 0; j < size; ++j) values(diagonal[static_cast<std::size_t>(j)]) += sign * alpha * (*scale)(j);
      cholesky->factorize(scaled_lower);
      if (cholesky->info() == Eigen::Success) {
        negated = negate;
        return true;
      }
    }
    return false;
  }

  void Factor(Scalar alpha, double beta) {
    if constexpr (!kComplex<Scalar>) FactorReal(alpha, beta);
    if (!cholesky) {
      if (!lu) lu = std::make_unique<BasicShiftedLowRankSolver<Scalar>>(matrix);
      lu->Factor(alpha, beta);
    }
  }

  /// CHOLMOD where the block is symmetrizable and definite at this shift.
  void FactorReal(double alpha, double beta) {
    if (scale && !lu) {
      if (!cholesky) {
        PrepareSymmetric();
        // −σI + S_bb of a dissipative block (a spectrum's shift right of it) is negative definite.
        negated = alpha < 0 && beta > 0;
      }
      if (FactorSymmetric(alpha, beta)) return;
      cholesky.reset();  // indefinite at this shift: KLU from now on
    }
  }

  /// X ← (α I + β S_bb)⁻¹ X, one column per right-hand side.
  void Solve(Matrix& x) const {
    if (lu) {
      for (Index c = 0; c < x.cols(); ++c) lu->Solve(x.col(c).data());
      return;
    }
    if constexpr (!kComplex<Scalar>) {
      const Eigen::MatrixXd scaled = scale->asDiagonal() * x;
      x = cholesky->solve(scaled);
      if (negated) x = -x;
    }
  }
};

template <typename Scalar>
std::unique_ptr<BasicBlockShiftedSolver<Scalar>> BasicBlockShiftedSolver<Scalar>::Create(
    const SparsePlusLowRank& m, const BlockPartitionLimits& limits) {
  std::optional<BlockPartition> partition = PartitionLoop(m.sparse, limits);
  if (!partition) return nullptr;
  // Z = D⁻¹ U is dense where it is not zero: |Σ| × R in Σ's rows (checked first, as U's rows
  // there are kept dense too), and in each block its size times the columns of U that reach it.
  // Beyond limits.max_woodbury_bytes the whole-loop solver (whose Woodbury part has only P's r columns)
  // is the better one.
  const double rank = 2.0 * static_cast<double>(partition->coupling.size()) + static_cast<double>(m.rank());
  const double coupling_bytes = 2.0 * rank * static_cast<double>(partition->coupling.size()) * sizeof(Scalar);
  if (coupling_bytes > limits.max_woodbury_bytes) return nullptr;
  std::unique_ptr<BasicBlockShiftedSolver> solver(new BasicBlockShiftedSolver(m, std::move(*partition)));
  double z_bytes = coupling_bytes;
  for (std::size_t b = 0; b < solver->z_blocks_.size(); ++b) {
    z_bytes += static_cast<double>(solver->partition_.blocks[b].size()) *
               static_cast<double>(solver->z_blocks_[b].columns.size()) * sizeof(Scalar);
  }
  if (z_bytes > limits.max_woodbury_bytes) return nullptr;
  return solver;
}

template <typename Scalar>
BasicBlockShiftedSolver<Scalar>::BasicBlockShiftedSolver(const SparsePlusLowRank& m, BlockPartition partition)
    : m_(m), partition_(std::move(partition)) {
  PDEODE_DEMAND(m.rows() == m.cols());
  for (std::size_t b = 0; b < partition_.blocks.size(); ++b) {
    SparseMatrix s = Restrict(m.sparse, partition_.blocks[b]);
    const auto same = std::find_if(blocks_.begin(), blocks_.end(),
                                   [&](const std::unique_ptr<Block>& known) { return Identical(known->matrix.sparse, s); });
    if (same != blocks_.end()) {
      (*same)->members.push_back(b);
      continue;
    }
    auto block = std::make_unique<Block>();
    block->members.push_back(b);
    block->size = s.rows();
    if constexpr (!kComplex<Scalar>) block->scale = DiagonalSymmetrizer(s);
    block->matrix = SparsePlusLowRank(std::move(s));
    blocks_.push_back(std::move(block));
  }
  // U₀ = [S[:, Σ], 0, P] and V₀ = [I[Σ, :]; S[Σ, not Σ]; Q] (the rows without Σ's columns,
  // which the columns already hold): U V = (α I + β M) − D with U = β U₀ plus, in Σ's rows,
  // (α − 1) I in the first |Σ| columns and I in the next, and V = diag(1, β, 1) V₀.
  const Index n = m.rows();
  const auto sigma = static_cast<Index>(partition_.coupling.size());
  const Index r = 2 * sigma + m.rank();
  std::vector<Index> coupling_index(static_cast<std::size_t>(n), -1);
  for (Index c = 0; c < sigma; ++c) coupling_index[static_cast<std::size_t>(partition_.coupling[c])] = c;
  std::vector<Triplet> u_entries, v_entries;
  for (Index c = 0; c < sigma; ++c) v_entries.emplace_back(c, partition_.coupling[static_cast<std::size_t>(c)], 1.0);
  for (Index j = 0; j < n; ++j) {
    const Index column_coupling = coupling_index[static_cast<std::size_t>(j)];
    for (SparseMatrix::InnerIterator it(m.sparse, j); it; ++it) {
      const Index row_coupling = coupling_index[static_cast<std::size_t>(it.row())];
      if (column_coupling >= 0) {
        u_entries.emplace_back(it.row(), column_coupling, it.value());
      } else if (row_coupling >= 0) {
        v_entries.emplace_back(sigma + row_coupling, j, it.value());
      }
    }
  }
  for (Index j = 0; j < m.rank(); ++j) {
    for (SparseMatrix::InnerIterator it(m.left, j); it; ++it) u_entries.emplace_back(it.row(), 2 * sigma + j, it.value());
  }
  for (Index j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(m.right, j); it; ++it) v_entries.emplace_back(2 * sigma + it.row(), j, it.value());
  }
  SparseMatrix u0(n, r);
  u0.setFromTriplets(u_entries.begin(), u_entries.end());
  v0_.resize(r, n);
  v0_.setFromTriplets(v_entries.begin(), v_entries.end());
  v_scale_ = Eigen::VectorXd::Ones(r);

  // Each block's rows of U₀ (only the columns that reach it) and columns of V₀; Σ's of both.
  std::vector<Index> owner(static_cast<std::size_t>(n), -1), local(static_cast<std::size_t>(n), -1);
  for (std::size_t b = 0; b < partition_.blocks.size(); ++b) {
    const auto& states = partition_.blocks[b];
    for (std::size_t k = 0; k < states.size(); ++k) {
      owner[static_cast<std::size_t>(states[k])] = static_cast<Index>(b);
      local[static_cast<std::size_t>(states[k])] = static_cast<Index>(k);
    }
  }
  const SparseMatrix v0_columns = v0_;  // column-major: V₀'s columns by state
  z_blocks_.resize(partition_.blocks.size());
  std::vector<std::vector<Triplet>> block_u(partition_.blocks.size());
  std::vector<Index> last_column(partition_.blocks.size(), -1);
  u_coupling_ = Eigen::MatrixXd::Zero(sigma, r);
  for (Index j = 0; j < r; ++j) {
    for (SparseMatrix::InnerIterator it(u0, j); it; ++it) {
      const Index b = owner[static_cast<std::size_t>(it.row())];
      if (b < 0) {
        u_coupling_(coupling_index[static_cast<std::size_t>(it.row())], j) = it.value();
        continue;
      }
      auto& block = z_blocks_[static_cast<std::size_t>(b)];
      if (last_column[static_cast<std::size_t>(b)] != j) {
        last_column[static_cast<std::size_t>(b)] = j;
        block.columns.push_back(j);
      }
      block_u[static_cast<std::size_t>(b)].emplace_back(local[static_cast<std::size_t>(it.row())],
                                                        static_cast<Index>(block.columns.size()) - 1, it.value());
    }
  }
  for (std::size_t b = 0; b < partition_.blocks.size(); ++b) {
    auto& block = z_blocks_[b];
    const auto size = static_cast<Index>(partition_.blocks[b].size());
    block.u.resize(size, static_cast<Index>(block.columns.size()));
    block.u.setFromTriplets(block_u[b].begin(), block_u[b].end());
    std::vector<Triplet> v_block;
    for (Index k = 0; k < size; ++k) {
      for (SparseMatrix::InnerIterator it(v0_columns, partition_.blocks[b][static_cast<std::size_t>(k)]); it; ++it) {
        v_block.emplace_back(it.row(), k, it.value());
      }
    }
    block.v.resize(r, size);
    block.v.setFromTriplets(v_block.begin(), v_block.end());
  }
  std::vector<Triplet> v_sigma;
  for (Index c = 0; c < sigma; ++c) {
    for (SparseMatrix::InnerIterator it(v0_columns, partition_.coupling[static_cast<std::size_t>(c)]); it; ++it) {
      v_sigma.emplace_back(it.row(), c, it.value());
    }
  }
  v0_coupling_.resize(r, sigma);
  v0_coupling_.setFromTriplets(v_sigma.begin(), v_sigma.end());
}

template <typename Scalar>
BasicBlockShiftedSolver<Scalar>::~BasicBlockShiftedSolver() = default;

template <typename Scalar>
void BasicBlockShiftedSolver<Scalar>::ApplyBlockInverse(Eigen::Ref<Matrix> x) const {
  for (const auto& block : blocks_) {
    // Every member block's part of every column, side by side: one multi-column solve.
    const auto k = static_cast<Index>(block->members.size());
    Matrix gathered(block->size, k * x.cols());
    for (Index m = 0; m < k; ++m) {
      const auto& states = partition_.blocks[block->members[static_cast<std::size_t>(m)]];
      for (Index c = 0; c < x.cols(); ++c) {
        for (Index i = 0; i < block->size; ++i) gathered(i, m * x.cols() + c) = x(states[static_cast<std::size_t>(i)], c);
      }
    }
    block->Solve(gathered);
    for (Index m = 0; m < k; ++m) {
      const auto& states = partition_.blocks[block->members[static_cast<std::size_t>(m)]];
      for (Index c = 0; c < x.cols(); ++c) {
        for (Index i = 0; i < block->size; ++i) x(states[static_cast<std::size_t>(i)], c) = gathered(i, m * x.cols() + c);
      }
    }
  }
}

template <typename Scalar>
void BasicBlockShiftedSolver<Scalar>::Factor(Scalar alpha, double beta) {
  factored_ = false;
  alpha_ = alpha;
  beta_ = beta;
  for (const auto& block : blocks_) block->Factor(alpha, beta);
  const auto sigma = static_cast<Index>(partition_.coupling.size());
  const Index r = v0_.rows();
  // Z = D⁻¹ U: in Σ's rows U itself; in each block the solves of the columns that reach it, all
  // member blocks of one distinct matrix side by side.
  z_coupling_ = (beta * u_coupling_).template cast<Scalar>();
  for (Index c = 0; c < sigma; ++c) {
    z_coupling_(c, c) += alpha - 1.0;
    z_coupling_(c, sigma + c) = 1.0;
  }
  for (const auto& block : blocks_) {
    Index width = 0;
    for (const std::size_t member : block->members) width += z_blocks_[member].u.cols();
    if (width == 0) continue;
    Matrix gathered(block->size, width);
    Index at = 0;
    for (const std::size_t member : block->members) {
      const SparseMatrix& u = z_blocks_[member].u;
      gathered.middleCols(at, u.cols()) = (beta * Eigen::MatrixXd(u)).template cast<Scalar>();
      at += u.cols();
    }
    block->Solve(gathered);
    at = 0;
    for (const std::size_t member : block->members) {
      auto& part = z_blocks_[member];
      part.z = gathered.middleCols(at, part.u.cols());
      at += part.u.cols();
    }
  }
  if (r == 0) {  // one block and nothing else: a PDE's grid alone
    factored_ = true;
    return;
  }
  v_scale_.segment(sigma, sigma).setConstant(beta);
  // I + V Z = I + diag(v_scale) (V₀[:, Σ] Z_Σ + Σ_b V₀[:, b] Z_b).
  Matrix vz = v0_coupling_ * z_coupling_;
  for (const auto& part : z_blocks_) {
    if (part.columns.empty()) continue;
    const Matrix product = part.v * part.z;
    for (std::size_t k = 0; k < part.columns.size(); ++k) vz.col(part.columns[k]) += product.col(static_cast<Index>(k));
  }
  const Matrix capacitance = Matrix::Identity(r, r) + v_scale_.asDiagonal() * vz;
  capacitance_.compute(capacitance);
  const double rcond = capacitance_.rcond();
  if (!(rcond > 1e-14)) {
    throw NumericalError(fmt::format("{} I + {:g} M ({} states, {} coupling states, rank-{} part) is singular: the "
                                     "Woodbury capacitance has reciprocal condition {:.1e}",
                                     Shift(alpha), beta, m_.rows(), sigma, m_.rank(), rcond));
  }
  factored_ = true;
}

template <typename Scalar>
void BasicBlockShiftedSolver<Scalar>::Solve(Scalar* x, bool refine) const {
  PDEODE_DEMAND(factored_);
  const Index n = m_.rows();
  Eigen::Map<Vector> y(x, n);
  const auto solve = [&](Eigen::Map<Vector> v) {
    ApplyBlockInverse(v);
    if (v0_.rows() == 0) return;
    const Vector reduced = capacitance_.solve(v_scale_.cwiseProduct(v0_ * v));
    // v −= Z reduced, where Z is not zero.
    const Vector at_coupling = z_coupling_ * reduced;
    for (std::size_t c = 0; c < partition_.coupling.size(); ++c) v(partition_.coupling[c]) -= at_coupling(static_cast<Index>(c));
    Vector picked, correction;
    for (std::size_t b = 0; b < z_blocks_.size(); ++b) {
      const auto& part = z_blocks_[b];
      if (part.columns.empty()) continue;
      picked.resize(static_cast<Index>(part.columns.size()));
      for (std::size_t k = 0; k < part.columns.size(); ++k) picked(static_cast<Index>(k)) = reduced(part.columns[k]);
      correction.noalias() = part.z * picked;
      const auto& states = partition_.blocks[b];
      for (std::size_t i = 0; i < states.size(); ++i) v(states[i]) -= correction(static_cast<Index>(i));
    }
  };
  if (!refine) {
    solve(y);
    return;
  }
  SolveWithRefinement(m_, alpha_, beta_, x, solve);
}

template <typename Scalar>
std::string BasicBlockShiftedSolver<Scalar>::Describe() const {
  std::string text;
  for (const auto& block : blocks_) {
    if (!text.empty()) text += ", ";
    text += fmt::format("{} {} of {} states ({})", block->members.size(), block->members.size() == 1 ? "block" : "blocks",
                        block->size, block->lu ? "KLU" : block->cholesky ? "Cholesky" : "not factored yet");
  }
  return fmt::format("{}; {} coupling states and a rank-{} part by Woodbury", text, partition_.coupling.size(),
                     static_cast<std::size_t>(v0_.rows()));
}

template class BasicBlockShiftedSolver<double>;
template class BasicBlockShiftedSolver<std::complex<double>>;

}  // namespace pdeode::numerics
