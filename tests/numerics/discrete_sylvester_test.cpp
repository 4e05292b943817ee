#include "pdeode/numerics/discrete_sylvester.h"

#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/numerics/contour_projection.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

using testing::Complex;

// 1-D Dirichlet Laplacian on N interior nodes of (0,1): σ ⊂ [−4/h², −π²(1 − O(h²))].
Eigen::SparseMatrix<double> Laplacian(int n) {
  const double h = 1.0 / (n + 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, -2.0 / (h * h));
    if (i > 0) t.emplace_back(i, i - 1, 1.0 / (h * h));
    if (i + 1 < n) t.emplace_back(i, i + 1, 1.0 / (h * h));
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

Eigen::SparseMatrix<double> Unit(int rows, int cols, int i, int j, double v) {
  Eigen::SparseMatrix<double> m(rows, cols);
  m.insert(i, j) = v;
  m.makeCompressed();
  return m;
}

// E1 = S (J2(0) ⊕ [[0.1, 1], [−1, 0.1]]) S⁻¹: a Jordan block on the axis plus a complex pair.
Eigen::MatrixXd JordanAndPair() {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(4, 4);
  d(0, 1) = 1.0;
  d.block<2, 2>(2, 2) << 0.1, 1, -1, 0.1;
  Eigen::MatrixXd s = testing::RandomMatrix(4, 4, 77u);
  s.diagonal().array() += 3.0;
  return s * d * s.inverse();
}

// Reference: the dense Kronecker form (4N × 4N), feasible for N = 40 only. Tolerance: the
// Sylvester operator has ‖·‖ ~ ‖A_h‖ ≈ 4/h² ≈ 7e3 and gap min|λ − μ| ≈ π², so its condition
// is ~1e3 and 1e-10 relative leaves two orders of margin over eps·cond.
TEST(DiscreteSylvester, ActuatorMatchesKroneckerWithJordanBlock) {
  const int n = 40;
  const Eigen::SparseMatrix<double> a = Laplacian(n);
  const Eigen::SparseMatrix<double> c = Unit(1, n, 0, 0, 1.0);
  const Eigen::MatrixXd e1 = JordanAndPair();
  const Eigen::Vector4d f1(0.3, -1.0, 2.0, 0.5);
  const DiscreteSylvesterSolution sol = SolveDiscreteSylvesterActuator(e1, a, f1, c);
  const Eigen::MatrixXd ref =
      testing::KroneckerActuator(e1, Eigen::MatrixXd(a), f1 * Eigen::MatrixXd(c));
  ASSERT_EQ(sol.pi.rows(), 4);
  ASSERT_EQ(sol.pi.cols(), n);
  EXPECT_LE((sol.pi - ref).norm(), 1e-10 * ref.norm());
  EXPECT_LE(sol.relative_residual, 1e-12);
  EXPECT_LE(sol.imaginary_part, 1e-10 * ref.norm());
  // One LU per distinct eigenvalue; the conjugate pair shares one: at most 3 for 4 eigenvalues.
  EXPECT_GE(sol.factorizations, 2);
  EXPECT_LE(sol.factorizations, 3);
}

TEST(DiscreteSylvester, SensorMatchesKroneckerWithJordanBlock) {
  const int n = 40;
  const Eigen::SparseMatrix<double> a = Laplacian(n);
  const Eigen::SparseMatrix<double> b = Unit(n, 1, n - 1, 0, 41.0 * 41.0);  // boundary input
  const Eigen::MatrixXd e1 = JordanAndPair();
  const Eigen::RowVector4d g1(1.0, 0.0, -0.5, 2.0);
  const DiscreteSylvesterSolution sol = SolveDiscreteSylvesterSensor(e1, a, b, g1);
  const Eigen::MatrixXd ref =
      testing::KroneckerSensor(e1, Eigen::MatrixXd(a), Eigen::MatrixXd(b) * g1);
  ASSERT_EQ(sol.pi.rows(), n);
  ASSERT_EQ(sol.pi.cols(), 4);
  EXPECT_LE((sol.pi - ref).norm(), 1e-10 * ref.norm());
  EXPECT_LE(sol.relative_residual, 1e-12);
}

TEST(DiscreteSylvester, ConjugatePairSharesOneFactorization) {
  Eigen::MatrixXd e1(2, 2);
  e1 << 0, 1, -1, 0;
  const int n = 30;
  const DiscreteSylvesterSolution sol = SolveDiscreteSylvesterActuator(
      e1, Laplacian(n), Eigen::Vector2d(0, 1), Unit(1, n, 0, 0, 1.0));
  EXPECT_EQ(sol.factorizations, 1);
  EXPECT_LE(sol.relative_residual, 1e-12);
}

// Regression: distinct eigenvalues of E1 (0 and ±i) must get their own factorizations however
// large ‖A_h‖ is (a fine grid has ‖A_h‖_F ~ √N·4/h²; at N = 1e5 an ‖A_h‖-relative "same shift"
// tolerance once merged them). Checked against the dense Kronecker solve at N = 40, with A_h
// scaled to ‖A_h‖ ~ 1e14. Tolerance: the scaled solve's backward error, ~eps·cond ≈ 1e-9.
TEST(DiscreteSylvester, DistinctShiftsStayDistinctForLargeOperators) {
  Eigen::MatrixXd e1(3, 3);
  e1 << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  const int n = 40;
  const Eigen::SparseMatrix<double> a = Laplacian(n) * 1e10;
  const Eigen::MatrixXd f1 = Eigen::Vector3d(0, 1, 0);
  const auto c = Unit(1, n, 0, 0, 1.0);
  const DiscreteSylvesterSolution sol = SolveDiscreteSylvesterActuator(e1, a, f1, c);
  EXPECT_EQ(sol.factorizations, 2);  // 0, and the pair ±i sharing one
  const Eigen::MatrixXd reference =
      testing::KroneckerActuator(e1, Eigen::MatrixXd(a), f1 * Eigen::MatrixXd(c));
  EXPECT_LE((sol.pi - reference).norm(), 1e-9 * reference.norm());
}

// Consistency of the two routes: Π_h B_h from the discrete Sylvester solve equals the contour
// integral with the discrete transfer function G_h(s) = C_h (sI − A_h)⁻¹ B_h (both ~1e-12).
TEST(DiscreteSylvester, AgreesWithContourProjectionOfDiscreteTransfer) {
  const int n = 60;
  const Eigen::SparseMatrix<double> a = Laplacian(n);
  const Eigen::SparseMatrix<double> c = Unit(1, n, 0, 0, 1.0);
  const Eigen::SparseMatrix<double> b = Unit(n, 1, n - 1, 0, 61.0 * 61.0);
  const Eigen::MatrixXd e1 = JordanAndPair();
  const Eigen::Vector4d f1(0.3, -1.0, 2.0, 0.5);
  const DiscreteSylvesterSolution sol = SolveDiscreteSylvesterActuator(e1, a, f1, c);
  const Eigen::MatrixXd pib = sol.pi * b;
  const Eigen::SparseMatrix<Complex> ac = a.cast<Complex>();
  auto g_h = [&](Complex s) {
    Eigen::SparseMatrix<Complex> id(n, n);
    id.setIdentity();
    Eigen::SparseMatrix<Complex> m = s * id - ac;
    Eigen::SparseLU<Eigen::SparseMatrix<Complex>> lu(m);
    const Eigen::VectorXcd x = lu.solve(Eigen::VectorXcd(Eigen::MatrixXd(b).cast<Complex>()));
    return Eigen::MatrixXcd(c.cast<Complex>() * x);
  };
  const ContourProjection p = ProjectedInputFromTransfer(e1, f1, g_h, -9.0);
  EXPECT_LE((p.value - pib).norm(), 1e-10 * pib.norm());
}

TEST(DiscreteSylvester, SharedEigenvalueThrows) {
  // A_h = diag(−1, 1) shares 1 with E1 = [1].
  Eigen::SparseMatrix<double> a(2, 2);
  a.insert(0, 0) = -1.0;
  a.insert(1, 1) = 1.0;
  a.makeCompressed();
  Eigen::MatrixXd e1(1, 1);
  e1 << 1.0;
  EXPECT_THROW(SolveDiscreteSylvesterActuator(e1, a, Eigen::MatrixXd::Ones(1, 1),
                                              Unit(1, 2, 0, 1, 1.0)),
               DesignError);
}

TEST(DiscreteSylvester, RejectsInconsistentSizes) {
  Eigen::MatrixXd e1 = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(SolveDiscreteSylvesterActuator(e1, Laplacian(5), Eigen::MatrixXd::Ones(3, 1),
                                              Unit(1, 5, 0, 0, 1.0)),
               InputError);
}

}  // namespace
}  // namespace pdeode::numerics
