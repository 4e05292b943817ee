// numerics::SparsePlusLowRank and ShiftedLowRankSolver against dense Eigen on the same matrices:
// products, folding, blocks, and (α I + β (S + P Q)) x = b by KLU and Woodbury against a dense LU.
// The matrices are a 1-D Laplacian-like S and a gain term with a dense row (K) and a dense
// column (L), as a plate's loop has them.

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <complex>
#include <random>

#include "pdeode/core/error.h"
#include "pdeode/numerics/shifted_low_rank_solver.h"
#include "pdeode/numerics/sparse_plus_low_rank.h"

namespace pdeode::numerics {
namespace {

SparseMatrix Laplacian(Eigen::Index n) {
  SparseMatrix s(n, n);
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index i = 0; i < n; ++i) {
    entries.emplace_back(i, i, -2.0);
    if (i > 0) entries.emplace_back(i, i - 1, 1.0);
    if (i + 1 < n) entries.emplace_back(i, i + 1, 1.3);
  }
  s.setFromTriplets(entries.begin(), entries.end());
  return s;
}

/// P: a column on a few rows (a boundary segment) and a dense column (an observer gain);
/// Q: a dense row (a gain) and a row on a few columns (an output segment).
std::pair<SparseMatrix, SparseMatrix> GainTerms(Eigen::Index n) {
  std::mt19937 generator(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, 2), q = Eigen::MatrixXd::Zero(2, n);
  for (Eigen::Index i = 0; i < 5; ++i) p(n - 1 - i, 0) = 0.2;
  for (Eigen::Index i = 0; i < n; ++i) p(i, 1) = uniform(generator), q(0, i) = uniform(generator);
  for (Eigen::Index i = 0; i < 4; ++i) q(1, i) = 0.25;
  return {p.sparseView(), q.sparseView()};
}

TEST(SparsePlusLowRank, ProductsBlocksAndAssemblyAgreeWithTheDenseSum) {
  const Eigen::Index n = 40;
  const auto [p, q] = GainTerms(n);
  SparsePlusLowRank m(Laplacian(n));
  m.Add(p, q, 0.0);
  ASSERT_EQ(m.rank(), 2);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(Laplacian(n)) + Eigen::MatrixXd(p) * Eigen::MatrixXd(q);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  EXPECT_LT((m * x - dense * x).norm(), 1e-13 * (dense * x).norm());
  EXPECT_LT((Eigen::MatrixXd(m.Assembled()) - dense).norm(), 1e-14 * dense.norm());
  const SparsePlusLowRank block = m.DiagonalBlock(7, 20);
  EXPECT_LT((Eigen::MatrixXd(block.Assembled()) - dense.block(7, 7, 20, 20)).norm(), 1e-14 * dense.norm());
}

TEST(SparsePlusLowRank, FoldsATermOnlyWhenItsProductIsSmall) {
  const Eigen::Index n = 40;
  const auto [p, q] = GainTerms(n);
  // Column 0 of P has 5 entries and row 0 of Q has n; column 1 has n and row 1 has 4.
  EXPECT_EQ(ProductEntries(p, q), 5.0 * n + n * 4.0);
  SparsePlusLowRank kept(Laplacian(n));
  kept.Add(p, q, 5.0 * n + n * 4.0 - 1.0);
  EXPECT_EQ(kept.rank(), 2);
  SparsePlusLowRank folded(Laplacian(n));
  folded.Add(p, q, 5.0 * n + n * 4.0);
  EXPECT_EQ(folded.rank(), 0);
  EXPECT_LT((Eigen::MatrixXd(folded.sparse) - Eigen::MatrixXd(kept.Assembled())).norm(), 1e-14);
}

TEST(ShiftedLowRankSolver, SolvesTheShiftedSumLikeADenseLu) {
  const Eigen::Index n = 60;
  const auto [p, q] = GainTerms(n);
  SparsePlusLowRank m(Laplacian(n));
  m.Add(p, q, 0.0);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(m.Assembled());
  ShiftedLowRankSolver solver(m);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, -3.0);
  // The spectrum's shift-invert (α = −σ, β = 1) and BDF's Newton matrix (α = 1, β = −γ); the
  // analysis is reused between them. At (1, −7), G = I − 7S is 1000 times worse conditioned
  // (9·10⁴) than the sum (1·10²): one step of refinement brings the solve back to the sum's.
  for (const auto& [alpha, beta] : {std::pair{-0.5, 1.0}, std::pair{1.0, -0.03}, std::pair{1.0, -7.0}}) {
    solver.Factor(alpha, beta);
    Eigen::VectorXd x = b;
    solver.Solve(x.data(), /*refine=*/true);
    const Eigen::MatrixXd shifted = alpha * Eigen::MatrixXd::Identity(n, n) + beta * dense;
    const Eigen::VectorXd expected = shifted.partialPivLu().solve(b);
    // Backward error near rounding; forward error within the condition number times that.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(shifted);
    const double condition = svd.singularValues()(0) / svd.singularValues()(n - 1);
    EXPECT_LT((shifted * x - b).norm(), 1e-13 * svd.singularValues()(0) * x.norm()) << alpha << ", " << beta;
    EXPECT_LT((x - expected).norm(), 1e-14 * condition * expected.norm()) << alpha << ", " << beta;
  }
}

TEST(ComplexShiftedLowRankSolver, SolvesTheComplexShiftedSumLikeADenseLu) {
  // The regulation check's (σ + i ω) I − M: KLU's complex LU against Eigen's dense complex LU.
  const Eigen::Index n = 60;
  const auto [p, q] = GainTerms(n);
  SparsePlusLowRank m(Laplacian(n));
  m.Add(p, q, 0.0);
  const Eigen::MatrixXcd dense = Eigen::MatrixXd(m.Assembled()).cast<std::complex<double>>();
  ComplexShiftedLowRankSolver solver(m);
  const Eigen::VectorXcd b =
      Eigen::VectorXd::LinSpaced(n, 1.0, -3.0).cast<std::complex<double>>() + std::complex<double>(0.0, 1.0) * Eigen::VectorXd::LinSpaced(n, -2.0, 0.5).cast<std::complex<double>>();
  for (const std::complex<double> alpha : {std::complex<double>(1e-6, 3.14159), std::complex<double>(0.5, -20.0), std::complex<double>(1.0, 0.0)}) {
    solver.Factor(alpha, -1.0);
    for (const bool refine : {false, true}) {
      Eigen::VectorXcd x = b;
      solver.Solve(x.data(), refine);
      const Eigen::MatrixXcd shifted = alpha * Eigen::MatrixXcd::Identity(n, n) - dense;
      const Eigen::VectorXcd expected = shifted.partialPivLu().solve(b);
      const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(shifted);
      const double condition = svd.singularValues()(0) / svd.singularValues()(n - 1);
      EXPECT_LT((shifted * x - b).norm(), 1e-13 * svd.singularValues()(0) * x.norm()) << alpha;
      EXPECT_LT((x - expected).norm(), 1e-14 * condition * expected.norm()) << alpha;
      EXPECT_GT(x.imag().norm(), 1e-3 * x.norm()) << alpha;  // a complex answer, not its real part
    }
  }
}

TEST(ShiftedLowRankSolver, RefusesASingularSumWhoseSparsePartIsRegular) {
  // I − e1 e1ᵀ: S = I is regular, the capacitance 1 − 1 = 0 is not.
  const Eigen::Index n = 8;
  SparseMatrix identity(n, n), p(n, 1), q(1, n);
  identity.setIdentity();
  p.insert(0, 0) = 1.0;
  q.insert(0, 0) = -1.0;
  SparsePlusLowRank m(identity);
  m.Add(p, q, 0.0);
  ShiftedLowRankSolver solver(m);
  EXPECT_THROW(solver.Factor(0.0, 1.0), NumericalError);
  EXPECT_NO_THROW(solver.Factor(1.0, 1.0));
}

}  // namespace
}  // namespace pdeode::numerics
