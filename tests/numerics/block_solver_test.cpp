// numerics::PartitionLoop, DiagonalSymmetrizer and BlockShiftedSolver on a loop built like a
// plate's output-feedback loop: x = [w (2); z (grid); ŵ (2); ẑ (the grid's copy)], w₁ reading an
// output segment of z, the law's and the observer's terms in the low-rank part. Solves are
// checked against a dense LU of the same assembled matrix.

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <complex>
#include <random>
#include <thread>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/numerics/block_partition.h"
#include "pdeode/numerics/block_shifted_solver.h"
#include "pdeode/numerics/sparse_plus_low_rank.h"

namespace pdeode::numerics {
namespace {

using Index = Eigen::Index;
using Triplet = Eigen::Triplet<double>;

constexpr Index kGrid = 12;              // nodes per side
constexpr Index kNodes = kGrid * kGrid;  // 144
constexpr Index kZ = 2, kWHat = 2 + kNodes, kZHat = 4 + kNodes, kStates = 4 + 2 * kNodes;

/// The cell weights of a nonuniform grid (positive, not constant).
Eigen::VectorXd Weights() {
  Eigen::VectorXd w(kNodes);
  for (Index j = 0; j < kGrid; ++j) {
    for (Index i = 0; i < kGrid; ++i) w(i + kGrid * j) = (1.0 + 0.3 * i) * (1.0 + 0.1 * j) * ((i == 0 || j == 0) ? 0.5 : 1.0);
  }
  return w;
}

/// W⁻¹K at `offset`: K a 5-point stiffness with varying link weights, W = Weights().
void AddGrid(std::vector<Triplet>& entries, Index offset, const Eigen::VectorXd& w) {
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(kNodes);
  const auto link = [&](Index p, Index q, double c) {
    entries.emplace_back(offset + p, offset + q, c / w(p));
    entries.emplace_back(offset + q, offset + p, c / w(q));
    diagonal(p) += c, diagonal(q) += c;
  };
  for (Index j = 0; j < kGrid; ++j) {
    for (Index i = 0; i < kGrid; ++i) {
      const Index p = i + kGrid * j;
      if (i + 1 < kGrid) link(p, p + 1, 1.0 + 0.05 * j);
      if (j + 1 < kGrid) link(p, p + kGrid, 2.0 - 0.03 * i);
    }
  }
  for (Index p = 0; p < kNodes; ++p) entries.emplace_back(offset + p, offset + p, -diagonal(p) / w(p));
}

/// The loop M = S + P Q; `skew_copy` makes ẑ's block differ from z's and lose its symmetrizer.
SparsePlusLowRank Loop(bool skew_copy) {
  const Eigen::VectorXd w = Weights();
  std::vector<Triplet> entries;
  AddGrid(entries, kZ, w);
  AddGrid(entries, kZHat, w);
  if (skew_copy) {
    for (Index p = 0; p + 1 < kNodes; p += 3) entries.emplace_back(kZHat + p, kZHat + p + 1, 0.7);
  }
  // The oscillator w' = [[0, 1], [-1, 0]] w + [0, 1]ᵀ ȳ, ȳ the mean of 40 nodes of z.
  entries.emplace_back(0, 1, 1.0);
  entries.emplace_back(1, 0, -1.0);
  for (Index p = 0; p < 40; ++p) entries.emplace_back(1, kZ + p, 1.0 / 40);
  entries.emplace_back(0, 0, 0.0);  // a stored zero, as the loop's explicit diagonal has
  // ŵ' = E ŵ + L (w₁ − ŵ₁).
  entries.emplace_back(kWHat, kWHat + 1, 1.0);
  entries.emplace_back(kWHat + 1, kWHat, -1.0);
  entries.emplace_back(kWHat, 0, 2.0);
  entries.emplace_back(kWHat, kWHat, -2.0);
  entries.emplace_back(kWHat + 1, 0, 1.5);
  entries.emplace_back(kWHat + 1, kWHat, -1.5);
  SparseMatrix s(kStates, kStates);
  s.setFromTriplets(entries.begin(), entries.end());
  SparsePlusLowRank m(s);
  // u = K x through an input segment of both z and ẑ; the observer's gain into every node of ẑ.
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(kStates, 2), q = Eigen::MatrixXd::Zero(2, kStates);
  for (Index i = 0; i < kGrid; ++i) p(kZ + kNodes - 1 - i, 0) = p(kZHat + kNodes - 1 - i, 0) = 0.3;
  for (Index i = 0; i < kStates; ++i) q(0, i) = 0.1 * uniform(generator);
  for (Index i = 0; i < kNodes; ++i) p(kZHat + i, 1) = uniform(generator);
  for (Index i = 0; i < 40; ++i) q(1, kZ + i) = 0.02;
  m.Add(p.sparseView(), q.sparseView(), 0.0);
  return m;
}

std::vector<Index> Range(Index from, Index count) {
  std::vector<Index> states(static_cast<std::size_t>(count));
  for (Index k = 0; k < count; ++k) states[static_cast<std::size_t>(k)] = from + k;
  return states;
}

const BlockPartitionLimits kLimits{/*hub_degree=*/32, /*min_block=*/100, /*max_coupling=*/16};

TEST(PartitionLoop, FindsTheGridAndItsCopyAndTheCouplingOdeStates) {
  const SparsePlusLowRank m = Loop(false);
  const auto partition = PartitionLoop(m.sparse, kLimits);
  ASSERT_TRUE(partition.has_value());
  ASSERT_EQ(partition->blocks.size(), 2U);
  EXPECT_EQ(partition->blocks[0], Range(kZ, kNodes));
  EXPECT_EQ(partition->blocks[1], Range(kZHat, kNodes));
  // w₁ reads 40 nodes (a hub); w₂ and ŵ hang on it alone (components smaller than 100).
  EXPECT_EQ(partition->coupling, (std::vector<Index>{0, 1, kWHat, kWHat + 1}));
  // Without hubs w₁ still stays out: its links to the grid run one way (it reads, is not read).
  const auto without_hubs = PartitionLoop(m.sparse, {64, 100, 16});
  ASSERT_TRUE(without_hubs.has_value());
  EXPECT_EQ(without_hubs->blocks, partition->blocks);
  EXPECT_EQ(without_hubs->coupling, partition->coupling);
}

TEST(PartitionLoop, RefusesALoopWithoutLargeBlocksOrWithTooManyCouplingStates) {
  const SparsePlusLowRank m = Loop(false);
  EXPECT_FALSE(PartitionLoop(m.sparse, {32, kNodes + 1, 16}).has_value());  // no component is large
  EXPECT_FALSE(PartitionLoop(m.sparse, {32, 100, 3}).has_value());          // Σ has 4 states
  EXPECT_FALSE(PartitionLoop(m.sparse, {3, 100, 16}).has_value());          // every grid node is a hub
  // A one-way link between the grid and its copy joins them into one block.
  SparseMatrix linked = m.sparse;
  linked.coeffRef(kZHat + 5, kZ + 7) = 0.25;
  const auto joined = PartitionLoop(linked, kLimits);
  ASSERT_TRUE(joined.has_value());
  ASSERT_EQ(joined->blocks.size(), 1U);
  EXPECT_EQ(joined->blocks[0].size(), static_cast<std::size_t>(2 * kNodes));
}

TEST(DiagonalSymmetrizer, RecoversTheCellWeightsOfALumpedMassOperator) {
  const Eigen::VectorXd w = Weights();
  std::vector<Triplet> entries;
  AddGrid(entries, 0, w);
  SparseMatrix a(kNodes, kNodes);
  a.setFromTriplets(entries.begin(), entries.end());
  const auto d = DiagonalSymmetrizer(a);
  ASSERT_TRUE(d.has_value());
  EXPECT_LT((*d - w / w.maxCoeff()).cwiseAbs().maxCoeff(), 1e-14);
  const SparseMatrix scaled = d->asDiagonal() * a;
  EXPECT_LT((Eigen::MatrixXd(scaled) - Eigen::MatrixXd(scaled).transpose()).norm(), 1e-13 * Eigen::MatrixXd(scaled).norm());
}

TEST(DiagonalSymmetrizer, RefusesAsymmetricPatternsOppositeSignsAndInconsistentCycles) {
  const auto matrix = [](std::vector<Triplet> entries) {
    SparseMatrix m(3, 3);
    m.setFromTriplets(entries.begin(), entries.end());
    return m;
  };
  EXPECT_FALSE(DiagonalSymmetrizer(matrix({{0, 1, 1.0}, {1, 2, 1.0}, {2, 1, 1.0}})).has_value());
  EXPECT_FALSE(DiagonalSymmetrizer(matrix({{0, 1, 1.0}, {1, 0, -1.0}})).has_value());
  // Ratios 2 (0→1), 1 (1→2), 1 (2→0) around the cycle: their product is not 1.
  EXPECT_FALSE(DiagonalSymmetrizer(
                   matrix({{0, 1, 2.0}, {1, 0, 1.0}, {1, 2, 1.0}, {2, 1, 1.0}, {2, 0, 1.0}, {0, 2, 1.0}}))
                   .has_value());
  EXPECT_TRUE(DiagonalSymmetrizer(
                  matrix({{0, 1, 2.0}, {1, 0, 1.0}, {1, 2, 1.0}, {2, 1, 1.0}, {2, 0, 1.0}, {0, 2, 2.0}}))
                  .has_value());
}

/// Backward error near rounding, and the forward error within the condition number times that.
void ExpectSolvesLikeADenseLu(BlockShiftedSolver& solver, const SparsePlusLowRank& m, double alpha, double beta) {
  const Eigen::MatrixXd shifted =
      alpha * Eigen::MatrixXd::Identity(kStates, kStates) + beta * Eigen::MatrixXd(m.Assembled());
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(kStates, 1.0, -3.0);
  const Eigen::VectorXd expected = shifted.partialPivLu().solve(b);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(shifted);
  const double condition = svd.singularValues()(0) / svd.singularValues()(kStates - 1);
  solver.Factor(alpha, beta);
  for (const bool refine : {false, true}) {
    Eigen::VectorXd x = b;
    solver.Solve(x.data(), refine);
    EXPECT_LT((shifted * x - b).norm(), 1e-12 * svd.singularValues()(0) * x.norm()) << alpha << ", " << beta;
    EXPECT_LT((x - expected).norm(), 1e-13 * condition * expected.norm()) << alpha << ", " << beta;
  }
}

TEST(BlockShiftedSolver, SharesTheRepeatedBlockAndSolvesLikeADenseLu) {
  const SparsePlusLowRank m = Loop(false);
  auto solver = BlockShiftedSolver::Create(m, kLimits);
  ASSERT_NE(solver, nullptr);
  // BDF's Newton matrices I − γM (mild and stiff γ): the symmetrized blocks are definite.
  ExpectSolvesLikeADenseLu(*solver, m, 1.0, -0.01);
  ExpectSolvesLikeADenseLu(*solver, m, 1.0, -3.0);
  EXPECT_EQ(solver->Describe(),
            "2 blocks of 144 states (Cholesky); 4 coupling states and a rank-10 part by Woodbury");
  // A shift right of the grid's spectrum: −(σI − S_bb) is definite, still Cholesky.
  ExpectSolvesLikeADenseLu(*solver, m, -0.7, 1.0);
  EXPECT_NE(solver->Describe().find("(Cholesky)"), std::string::npos);
  // A shift inside it (S_bb has eigenvalues on both sides of −0.5): indefinite, so KLU.
  ExpectSolvesLikeADenseLu(*solver, m, 0.5, 1.0);
  EXPECT_NE(solver->Describe().find("(KLU)"), std::string::npos);
  ExpectSolvesLikeADenseLu(*solver, m, 1.0, -0.01);
}

TEST(ComplexBlockShiftedSolver, SolvesAComplexShiftLikeADenseLu) {
  // The regulation check's (σ + i ω) I − M by the blocks, each by KLU's complex LU, against
  // Eigen's dense complex LU, on both loops (a symmetrizable copy and one without).
  using Complex = std::complex<double>;
  for (const bool unsymmetric : {false, true}) {
    const SparsePlusLowRank m = Loop(unsymmetric);
    auto solver = ComplexBlockShiftedSolver::Create(m, kLimits);
    ASSERT_NE(solver, nullptr);
    const Eigen::MatrixXcd dense = Eigen::MatrixXd(m.Assembled()).cast<Complex>();
    const Eigen::VectorXcd b = Eigen::VectorXd::LinSpaced(kStates, 1.0, -3.0).cast<Complex>() +
                               Complex(0.0, 1.0) * Eigen::VectorXd::LinSpaced(kStates, 0.5, 2.0).cast<Complex>();
    for (const Complex alpha : {Complex(1e-6, 3.14159), Complex(0.1, -0.5)}) {
      solver->Factor(alpha, -1.0);
      const Eigen::MatrixXcd shifted = alpha * Eigen::MatrixXcd::Identity(kStates, kStates) - dense;
      const Eigen::VectorXcd expected = shifted.partialPivLu().solve(b);
      const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(shifted);
      const double condition = svd.singularValues()(0) / svd.singularValues()(kStates - 1);
      for (const bool refine : {false, true}) {
        Eigen::VectorXcd x = b;
        solver->Solve(x.data(), refine);
        EXPECT_LT((shifted * x - b).norm(), 1e-12 * svd.singularValues()(0) * x.norm()) << alpha;
        EXPECT_LT((x - expected).norm(), 1e-13 * condition * expected.norm()) << alpha;
      }
    }
    EXPECT_NE(solver->Describe().find("(KLU)"), std::string::npos);
    EXPECT_EQ(solver->Describe().find("(Cholesky)"), std::string::npos);
  }
}

TEST(BlockShiftedSolver, CountsOnlyTheDenseSizeOfZAgainstItsMemoryLimit) {
  // Z is kept only where it is not zero: Σ's rows twice (U's and Z's, |Σ| × R each) and, in each
  // block, its 144 rows for the columns of U that reach it (three in all here), in doubles:
  // 2 · 4 · 10 · 8 + 144 · 3 · 8 = 4096 bytes, against 292 · 10 · 8 = 23,360 for a dense n × R.
  const SparsePlusLowRank m = Loop(false);
  auto solver = BlockShiftedSolver::Create(m, kLimits);
  ASSERT_NE(solver, nullptr);
  ASSERT_NE(solver->Describe().find("4 coupling states and a rank-10 part"), std::string::npos) << solver->Describe();
  BlockPartitionLimits limits = kLimits;
  limits.max_woodbury_bytes = 4096.0;
  EXPECT_NE(BlockShiftedSolver::Create(m, limits), nullptr);
  limits.max_woodbury_bytes = 4095.0;
  EXPECT_EQ(BlockShiftedSolver::Create(m, limits), nullptr);
}

TEST(BlockShiftedSolver, FactorsABlockWithoutSymmetrizerByKlu) {
  const SparsePlusLowRank m = Loop(true);
  auto solver = BlockShiftedSolver::Create(m, kLimits);
  ASSERT_NE(solver, nullptr);
  ExpectSolvesLikeADenseLu(*solver, m, 1.0, -0.05);
  EXPECT_EQ(solver->Describe(),
            "1 block of 144 states (Cholesky), 1 block of 144 states (KLU); 4 coupling states and a rank-10 part "
            "by Woodbury");
}

TEST(BlockShiftedSolver, SolvesAGridAloneWithoutWoodbury) {
  std::vector<Triplet> entries;
  AddGrid(entries, 0, Weights());
  SparseMatrix s(kNodes, kNodes);
  s.setFromTriplets(entries.begin(), entries.end());
  const SparsePlusLowRank m(s);
  auto solver = BlockShiftedSolver::Create(m, kLimits);
  ASSERT_NE(solver, nullptr);
  solver->Factor(-1.0, 1.0);  // S − I: negative definite
  EXPECT_EQ(solver->Describe(), "1 block of 144 states (Cholesky); 0 coupling states and a rank-0 part by Woodbury");
  const Eigen::MatrixXd shifted = Eigen::MatrixXd(s) - Eigen::MatrixXd::Identity(kNodes, kNodes);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(kNodes, -1.0, 2.0);
  Eigen::VectorXd x = b;
  solver->Solve(x.data());
  EXPECT_LT((shifted * x - b).norm(), 1e-13 * shifted.norm() * x.norm());
}

/// The 5-point W⁻¹K of a `side` × `side` grid with cell weights 1 + 0.01 (i + j) (symmetrizable).
SparseMatrix LargeGrid(Index side) {
  const Index nodes = side * side;
  std::vector<Triplet> entries;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(nodes);
  const auto weight = [&](Index p) { return 1.0 + 0.01 * static_cast<double>(p % side + p / side); };
  const auto link = [&](Index p, Index q) {
    entries.emplace_back(p, q, 1.0 / weight(p));
    entries.emplace_back(q, p, 1.0 / weight(q));
    diagonal(p) += 1.0, diagonal(q) += 1.0;
  };
  for (Index j = 0; j < side; ++j) {
    for (Index i = 0; i < side; ++i) {
      if (i + 1 < side) link(i + side * j, i + 1 + side * j);
      if (j + 1 < side) link(i + side * j, i + side * (j + 1));
    }
  }
  for (Index p = 0; p < nodes; ++p) entries.emplace_back(p, p, -diagonal(p) / weight(p));
  SparseMatrix s(nodes, nodes);
  s.setFromTriplets(entries.begin(), entries.end());
  return s;
}

TEST(BlockShiftedSolver, GivesTheSameBitsWhenSolversAreMadeOnSeveralThreadsAtOnce) {
  // A run verifies on a second thread while it simulates, and both threads order a plate's
  // block by METIS, whose random-number state is the process's: two analyses at once would
  // race on it, and the orderings (so the rounding of every solve) would change from run to run.
  const SparsePlusLowRank m(LargeGrid(70));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.rows(), -1.0, 2.0);
  const auto solve = [&] {
    auto solver = BlockShiftedSolver::Create(m, kLimits);
    solver->Factor(-0.5, 1.0);
    Eigen::VectorXd x = b;
    solver->Solve(x.data());
    return x;
  };
  const Eigen::VectorXd reference = solve();
  constexpr int kThreads = 4, kRounds = 6;
  std::vector<std::vector<Eigen::VectorXd>> found(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < kRounds; ++round) found[static_cast<std::size_t>(t)].push_back(solve());
    });
  }
  for (auto& thread : threads) thread.join();
  int differing = 0;
  for (const auto& answers : found) {
    for (const auto& x : answers) differing += (x.array() != reference.array()).any() ? 1 : 0;
  }
  EXPECT_EQ(differing, 0) << "of " << kThreads * kRounds << " solves";
}

TEST(BlockShiftedSolver, RefusesASingularSumWhoseBlocksAreRegular) {
  // A definite grid (W⁻¹K − I) and one hub state whose column reads 40 nodes and whose row is
  // zero: at α = 0, β = 1 the blocks factor and the capacitance is singular.
  std::vector<Triplet> entries;
  AddGrid(entries, 1, Weights());
  for (Index p = 0; p < kNodes; ++p) entries.emplace_back(1 + p, 1 + p, -1.0);
  for (Index p = 0; p < 40; ++p) entries.emplace_back(1 + p, 0, 0.5);
  SparseMatrix s(1 + kNodes, 1 + kNodes);
  s.setFromTriplets(entries.begin(), entries.end());
  const SparsePlusLowRank m(s);
  auto solver = BlockShiftedSolver::Create(m, kLimits);
  ASSERT_NE(solver, nullptr);
  try {
    solver->Factor(0.0, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const NumericalError& error) {
    EXPECT_NE(std::string(error.what()).find("capacitance"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(solver->Factor(1.0, -0.1));
}

}  // namespace
}  // namespace pdeode::numerics
