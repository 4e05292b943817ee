#include "pdeode/numerics/riccati.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pdeode/core/error.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

// Scalar: 2ax − b²x²/r + q = 0 ⇒ x = r(a + √(a² + b²q/r))/b²; a=1, b=2, q=3, r=4 ⇒ x = 3,
// K = −bx/r = −1.5, a + bK = −√(a² + b²q/r) = −2.
TEST(SolveCare, ScalarClosedForm) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, 1, 1.0);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Constant(1, 1, 2.0);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Constant(1, 1, 3.0);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, 4.0);
  const CareSolution care = SolveCare(a, b, q, r);
  EXPECT_NEAR(care.x(0, 0), 3.0, 1e-14);
  const LqrSolution lqr = Lqr(a, b, q, r);
  EXPECT_NEAR(lqr.k(0, 0), -1.5, 1e-14);
  EXPECT_NEAR(lqr.closed_loop_eigenvalues(0).real(), -2.0, 1e-14);
}

// Double integrator, Q = I, R = 1: X = [[√3, 1], [1, √3]], K = −[1, √3] (A + BK has
// characteristic polynomial s² + √3 s + 1).
TEST(SolveCare, DoubleIntegratorClosedForm) {
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, 0, 0;
  const Eigen::Vector2d b(0, 1);
  const LqrSolution lqr =
      Lqr(a, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  Eigen::Matrix2d x;
  x << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  EXPECT_LE((lqr.x - x).norm(), 1e-13);
  EXPECT_NEAR(lqr.k(0, 0), -1.0, 1e-13);
  EXPECT_NEAR(lqr.k(0, 1), -std::sqrt(3.0), 1e-13);
}

// Random unstable MIMO: residual at rounding level (relative 1e-13), X symmetric positive
// definite (Q > 0), closed loop Hurwitz.
TEST(SolveCare, RandomMimoResidualSymmetryStability) {
  const Eigen::MatrixXd a = testing::RandomMatrix(6, 6, 201u) + Eigen::MatrixXd::Identity(6, 6);
  const Eigen::MatrixXd b = testing::RandomMatrix(6, 2, 202u);
  const Eigen::MatrixXd c = testing::RandomMatrix(3, 6, 203u);
  const Eigen::MatrixXd q = c.transpose() * c + 0.1 * Eigen::MatrixXd::Identity(6, 6);
  Eigen::Matrix2d r;
  r << 2, 0.5, 0.5, 1;
  const CareSolution care = SolveCare(a, b, q, r);
  EXPECT_LE(care.relative_residual, 1e-13);
  EXPECT_LE(care.asymmetry, 1e-10);
  EXPECT_EQ(care.x, care.x.transpose());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(care.x).eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(care.closed_loop_eigenvalues.real().maxCoeff(), 0.0);
  // Independent residual check.
  const Eigen::MatrixXd res = a.transpose() * care.x + care.x * a -
                              care.x * b * r.inverse() * b.transpose() * care.x + q;
  EXPECT_LE(res.norm(), 1e-11 * (q.norm() + 2 * (a.transpose() * care.x).norm()));
  const LqrSolution lqr = Lqr(a, b, q, r);
  EXPECT_LT(lqr.closed_loop_eigenvalues.real().maxCoeff(), 0.0);
  EXPECT_LE(testing::SpectrumDistance(testing::Eigenvalues(a + b * lqr.k),
                                      care.closed_loop_eigenvalues),
            1e-10);
}

TEST(SolveCare, EigenvaluesOnTheImaginaryAxisThrow) {
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, -1, 0;  // ±i, and B = 0: nothing can move them
  EXPECT_THROW(SolveCare(a, Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Identity(2, 2),
                         Eigen::MatrixXd::Identity(1, 1)),
               DesignError);
}

TEST(SolveCare, RejectsIndefiniteR) {
  EXPECT_THROW(SolveCare(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1),
                         Eigen::MatrixXd::Identity(1, 1), -Eigen::MatrixXd::Identity(1, 1)),
               InputError);
}

}  // namespace
}  // namespace pdeode::numerics
