// BDF on a loop with a low-rank part (framework/src/simulation/cvode_stepper.cpp: GMRES with the
// exact Woodbury preconditioner) against the matrix exponential of the same matrix assembled
// densely, and against BDF with KLU on the assembled matrix. The system is stiff (a scaled 1-D
// Laplacian, |λ| up to 4·10⁴) with a gain term of a dense row and a dense column, like a plate's
// loop; the tolerance 1e-10 lets BDF's global error stay near 1e-8 of the state.

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <vector>

#include "pdeode/simulation/integrator.h"

namespace pdeode::simulation {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

numerics::SparsePlusLowRank StiffLoop(Eigen::Index n) {
  std::vector<Eigen::Triplet<double>> entries;
  const double scale = 10000.0 / 4.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    entries.emplace_back(i, i, -2.0 * scale);
    if (i > 0) entries.emplace_back(i, i - 1, scale);
    if (i + 1 < n) entries.emplace_back(i, i + 1, scale);
  }
  Sparse s(n, n);
  s.setFromTriplets(entries.begin(), entries.end());
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, 2), q = Eigen::MatrixXd::Zero(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    p(i, 1) = std::sin(0.3 * static_cast<double>(i));  // an observer gain's column
    q(0, i) = 3.0 * std::cos(0.1 * static_cast<double>(i));  // a state-feedback row
  }
  for (Eigen::Index i = 0; i < 6; ++i) p(i, 0) = 1.0, q(1, n - 1 - i) = 2.0;  // segments
  numerics::SparsePlusLowRank loop(s);
  loop.Add(p.sparseView(), q.sparseView(), 0.0);
  return loop;
}

TEST(BdfLowRank, MatchesTheMatrixExponentialAndTheAssembledKluPath) {
  const Eigen::Index n = 120;
  const numerics::SparsePlusLowRank a = StiffLoop(n);
  ASSERT_EQ(a.rank(), 2);
  Eigen::VectorXd x0(n);
  for (Eigen::Index i = 0; i < n; ++i) x0(i) = std::exp(-0.05 * static_cast<double>(i)) + 0.1;
  const double t_end = 0.5;
  const Eigen::MatrixXd dense(a.Assembled());
  const Eigen::VectorXd exact = (t_end * dense).exp() * x0;

  IntegratorOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  LinearOdeIntegrator low_rank(a, Sparse(n, 0), {}, x0, 0.0, options);
  low_rank.AdvanceTo(t_end);
  LinearOdeIntegrator assembled(a.Assembled(), Sparse(n, 0), {}, x0, 0.0, options);
  assembled.AdvanceTo(t_end);

  const double scale = exact.norm();
  EXPECT_LT((low_rank.state() - exact).norm(), 1e-7 * scale);
  EXPECT_LT((assembled.state() - exact).norm(), 1e-7 * scale);
  // The GMRES path ran, and with its exact preconditioner took about one iteration per solve.
  const IntegratorStats stats = low_rank.Stats();
  EXPECT_GT(stats.linear_setups, 0);
  EXPECT_GT(stats.linear_iterations, 0);
  EXPECT_LE(stats.linear_iterations, 3 * stats.nonlinear_iterations);
  EXPECT_EQ(assembled.Stats().linear_iterations, 0);
}

}  // namespace
}  // namespace pdeode::simulation
