#include "pdeode/numerics/dense_sylvester.h"

#include <gtest/gtest.h>

#include "pdeode/core/error.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

// Against the Kronecker form: E1 X − X A = Q is A' X + X B' = Q with A' = E1, B' = −A.
// Both are backward stable; the problem is well conditioned (spectra separated by ≥ 1), so
// 1e-11 relative is generous.
TEST(SolveDenseSylvester, MatchesKroneckerForm) {
  Eigen::MatrixXd e1 = testing::RandomMatrix(4, 4, 5u);
  e1.diagonal().array() += 6.0;  // σ(E1) in the right half plane, away from σ(A)
  Eigen::MatrixXd a = testing::RandomMatrix(6, 6, 6u);
  a.diagonal().array() -= 6.0;
  const Eigen::MatrixXd q = testing::RandomMatrix(4, 6, 7u);
  const Eigen::MatrixXd x = SolveDenseSylvester(e1, Eigen::MatrixXd(-a), q);
  const Eigen::MatrixXd ref = testing::KroneckerActuator(e1, a, q);
  EXPECT_LE((x - ref).norm(), 1e-11 * ref.norm());
  EXPECT_LE((e1 * x - x * a - q).norm(), 1e-12 * q.norm() * (e1.norm() + a.norm()));
}

TEST(SolveDenseSylvester, CommonEigenvalueThrows) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd b = -Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(SolveDenseSylvester(a, b, Eigen::MatrixXd::Ones(2, 2)), DesignError);
}

}  // namespace
}  // namespace pdeode::numerics
