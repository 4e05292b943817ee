#include "pdeode/numerics/pole_placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pdeode/core/error.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

using testing::Complex;
using testing::Poles;
using testing::SpectrumDistance;

Eigen::MatrixXd Example51E() {
  Eigen::MatrixXd e(3, 3);
  e << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  return e;
}

// Seed: K = [2.522576, −1.360868, −3.272576] for b = ΠB + J given to 8 decimals; the gain's
// sensitivity to b is O(10), so 1e-5 covers the rounding of b and of the seed.
TEST(PlacePoles, Example51StateFeedback) {
  const Eigen::Vector3d b(0.01923660, -0.16463752, 1.0);
  const PolePlacement p = PlacePoles(Example51E(), b, Poles({-0.5, -1.0, -1.5}));
  ASSERT_EQ(p.gain.rows(), 1);
  ASSERT_EQ(p.gain.cols(), 3);
  EXPECT_NEAR(p.gain(0, 0), 2.522576, 1e-5);
  EXPECT_NEAR(p.gain(0, 1), -1.360868, 1e-5);
  EXPECT_NEAR(p.gain(0, 2), -3.272576, 1e-5);
  EXPECT_EQ(p.method, "Schur");
  EXPECT_LE(p.max_pole_error, 1e-10);
  EXPECT_LE(SpectrumDistance(testing::Eigenvalues(Example51E() + b * p.gain),
                             Poles({-0.5, -1.0, -1.5})),
            1e-10);
}

// L = [−3, −1.75, −0.75]ᵀ is exact (the paper's values, recomputed): 1e-12.
TEST(PlaceObserverPoles, Example51Observer) {
  const Eigen::RowVector3d g(1, 0, 0);
  const PolePlacement p = PlaceObserverPoles(Example51E(), g, Poles({-0.5, -1.0, -1.5}));
  ASSERT_EQ(p.gain.rows(), 3);
  ASSERT_EQ(p.gain.cols(), 1);
  EXPECT_NEAR(p.gain(0, 0), -3.0, 1e-12);
  EXPECT_NEAR(p.gain(1, 0), -1.75, 1e-12);
  EXPECT_NEAR(p.gain(2, 0), -0.75, 1e-12);
}

// Seed to 6 decimals: 1e-6.
TEST(PlaceObserverPoles, Example52Observer) {
  Eigen::MatrixXd e(2, 2);
  e << 0, 1, -1, 0;
  const Eigen::RowVector2d c(std::cos(1.0), -std::sin(1.0));
  const PolePlacement p = PlaceObserverPoles(e, c, Poles({-1.0, -2.0}));
  EXPECT_NEAR(p.gain(0, 0), -2.462378, 1e-6);
  EXPECT_NEAR(p.gain(1, 0), 1.984111, 1e-6);
  EXPECT_LE(SpectrumDistance(testing::Eigenvalues(e + p.gain * c), Poles({-1.0, -2.0})), 1e-12);
}

// MIMO: KNV0. Eigenvalues of a diagonalizable closed loop are accurate to ~κ(X)·eps·‖A+BK‖.
TEST(PlacePoles, MimoRealPolesIsWellConditioned) {
  const Eigen::MatrixXd a = testing::RandomMatrix(6, 6, 101u);
  const Eigen::MatrixXd b = testing::RandomMatrix(6, 2, 102u);
  const Eigen::VectorXcd poles = Poles({-1, -2, -3, -4, -5, -6});
  const PolePlacement p = PlacePoles(a, b, poles);
  EXPECT_EQ(p.method, "KNV0");
  const Eigen::MatrixXd closed = a + b * p.gain;
  EXPECT_LE(SpectrumDistance(testing::Eigenvalues(closed), poles),
            1e-13 * p.eigenvector_condition * closed.norm());
  EXPECT_LE(p.max_pole_error, 1e-8);
  EXPECT_LT(p.eigenvector_condition, 1e4);
  EXPECT_GE(p.iterations, 1);
}

// Poles of 1e155 overflow every |λ − p| in the matching of achieved to requested eigenvalues
// (inf or NaN): that was an index of −1 written through (double free). Now a DesignError or a
// placement whose error says so; never memory corruption (the ASan build runs this too).
TEST(PlacePoles, HugePolesNeverCorruptMemory) {
  const Eigen::MatrixXd a = testing::RandomMatrix(4, 4, 11u);
  const Eigen::MatrixXd b = testing::RandomMatrix(4, 2, 12u);
  for (const double huge : {-1e155, -1e200, -1e300}) {
    try {
      const PolePlacement p = PlacePoles(a, b, Poles({huge, -1, -2, -3}));
      EXPECT_FALSE(p.max_pole_error <= 1e-8 * std::abs(huge)) << huge;
    } catch (const DesignError&) {
    } catch (const InputError&) {
    }
  }
}

// KNV0 improves on its random start; with m = n (B = I) the optimum is an orthogonal X: κ = 1.
TEST(PlacePoles, FullInputGivesOrthogonalEigenvectors) {
  const Eigen::MatrixXd a = testing::RandomMatrix(3, 3, 7u);
  const PolePlacement p =
      PlacePoles(a, Eigen::MatrixXd::Identity(3, 3), Poles({-1, Complex(-2, 1), Complex(-2, -1)}));
  EXPECT_EQ(p.method, "KNV0");
  EXPECT_LT(p.eigenvector_condition, 1.0 + 1e-6);
  EXPECT_LE(p.max_pole_error, 1e-10);
}

TEST(PlacePoles, MimoRepeatedPoles) {
  const Eigen::MatrixXd a = testing::RandomMatrix(4, 4, 111u);
  const Eigen::MatrixXd b = testing::RandomMatrix(4, 2, 112u);
  const Eigen::VectorXcd poles = Poles({-1, -1, -2, -2});  // multiplicity 2 = rank B
  const PolePlacement p = PlacePoles(a, b, poles);
  EXPECT_EQ(p.method, "KNV0");
  // Diagonalizable closed loop (multiplicity ≤ rank B): still ~κ·eps accurate.
  EXPECT_LE(p.max_pole_error, 1e-8);
  EXPECT_LT(p.eigenvector_condition, 1e6);
}

TEST(PlacePoles, MimoComplexPoles) {
  const Eigen::MatrixXd a = testing::RandomMatrix(6, 6, 121u);
  const Eigen::MatrixXd b = testing::RandomMatrix(6, 3, 122u);
  const Eigen::VectorXcd poles =
      Poles({Complex(-1, 2), Complex(-1, -2), -3, Complex(-0.5, 1), Complex(-0.5, -1), -2});
  const PolePlacement p = PlacePoles(a, b, poles);
  EXPECT_EQ(p.method, "KNV0");
  EXPECT_LE(SpectrumDistance(testing::Eigenvalues(a + b * p.gain), poles), 1e-8);
  EXPECT_LT(p.eigenvector_condition, 1e4);
}

TEST(PlacePoles, SingleInputComplexPoles) {
  const Eigen::MatrixXd a = testing::RandomMatrix(4, 4, 131u);
  const Eigen::VectorXd b = testing::RandomMatrix(4, 1, 132u);
  const Eigen::VectorXcd poles = Poles({Complex(-1, 1), Complex(-1, -1), -2, -3});
  const PolePlacement p = PlacePoles(a, b, poles);
  EXPECT_LE(SpectrumDistance(testing::Eigenvalues(a + b * p.gain), poles), 1e-9);
}

// A triple pole with one input forces a Jordan block: eigenvalues are then only accurate to
// ~eps^(1/3); check the exact algebraic statement (A + bK + I)³ = 0 instead (1e-9 relative).
TEST(PlacePoles, SingleInputTriplePole) {
  Eigen::MatrixXd a(3, 3);
  a << 1, 2, 0, 0, -1, 1, 3, 0, 2;
  const Eigen::Vector3d b(0, 0, 1);
  const PolePlacement p = PlacePoles(a, b, Poles({-1, -1, -1}));
  const Eigen::MatrixXd m = a + b * p.gain + Eigen::MatrixXd::Identity(3, 3);
  EXPECT_LE((m * m * m).norm(), 1e-9 * std::pow(m.norm(), 3));
}

// Multiplicity 3 > rank B = 2: reduced to a single input.
TEST(PlacePoles, MimoMultiplicityAboveRankFallsBackToSchur) {
  const Eigen::MatrixXd a = testing::RandomMatrix(3, 3, 141u);
  const Eigen::MatrixXd b = testing::RandomMatrix(3, 2, 142u);
  const PolePlacement p = PlacePoles(a, b, Poles({-2, -2, -2}));
  EXPECT_EQ(p.method, "Schur");
  const Eigen::MatrixXd m = a + b * p.gain + 2.0 * Eigen::MatrixXd::Identity(3, 3);
  EXPECT_LE((m * m * m).norm(), 1e-9 * std::pow(m.norm(), 3));
}

TEST(PlacePoles, UncontrollableEigenvalueIsNamed) {
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 0, 2;
  const Eigen::Vector2d b(1, 0);
  try {
    PlacePoles(a, b, Poles({-1, -2}));
    FAIL() << "expected DesignError";
  } catch (const DesignError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("uncontrollable"), std::string::npos) << what;
    EXPECT_NE(what.find("eigenvalue 2"), std::string::npos) << what;
  }
}

TEST(PlacePoles, UnobservableEigenvalueIsNamed) {
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 0, 2;
  const Eigen::RowVector2d c(0, 1);
  try {
    PlaceObserverPoles(a, c, Poles({-1, -2}));
    FAIL() << "expected DesignError";
  } catch (const DesignError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unobservable"), std::string::npos) << what;
    EXPECT_NE(what.find("eigenvalue 1"), std::string::npos) << what;
  }
}

TEST(PlacePoles, PolesNotClosedUnderConjugationThrow) {
  const Eigen::MatrixXd a = testing::RandomMatrix(2, 2, 5u);
  EXPECT_THROW(PlacePoles(a, Eigen::Vector2d(1, 1), Poles({Complex(-1, 1), Complex(-1, 2)})),
               DesignError);
  EXPECT_THROW(PlacePoles(a, Eigen::Vector2d(1, 1), Poles({Complex(-1, 1), -2.0})), DesignError);
}

TEST(PlacePoles, WrongPoleCountIsInputError) {
  EXPECT_THROW(PlacePoles(Eigen::MatrixXd::Zero(2, 2), Eigen::Vector2d(0, 1), Poles({-1.0})),
               InputError);
}

}  // namespace
}  // namespace pdeode::numerics
