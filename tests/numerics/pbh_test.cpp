#include "pdeode/numerics/pbh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

// diag(1, 2) with b = e1: λ = 2 is uncontrollable (margin exactly 0 up to rounding), λ = 1 is
// not (σ_min([0 0 1; 0 1 0]) = 1).
TEST(PbhMargins, UncontrollableEigenvalueHasZeroMargin) {
  Eigen::MatrixXd e(2, 2);
  e << 1, 0, 0, 2;
  const PbhMarginResult r = PbhMargins(e, Eigen::Vector2d(1, 0));
  ASSERT_EQ(r.margins.size(), 2);
  for (Eigen::Index i = 0; i < 2; ++i) {
    if (std::abs(r.eigenvalues(i) - 2.0) < 1e-12) {
      EXPECT_LE(r.margins(i), 1e-15);
    } else {
      EXPECT_NEAR(r.margins(i), 1.0, 1e-14);
    }
  }
  EXPECT_LE(r.min_margin, 1e-15);
  EXPECT_NEAR(r.eigenvalues(r.weakest).real(), 2.0, 1e-14);
}

TEST(PbhMargins, UnobservableEigenvalueHasZeroMargin) {
  Eigen::MatrixXd e(2, 2);
  e << 1, 0, 0, 2;
  const PbhMarginResult r = PbhObserverMargins(e, Eigen::RowVector2d(0, 1));
  EXPECT_LE(r.min_margin, 1e-15);
  EXPECT_NEAR(r.eigenvalues(r.weakest).real(), 1.0, 1e-14);
}

// Example 5.1: (E, ΠB + J) and (G, E) are controllable / observable at 0, ±i with clear margins
// (the design is solvable, Proposition pr:act:stabcon with Remark rm:act:notcas).
TEST(PbhMargins, Example51MarginsArePositive) {
  Eigen::MatrixXd e(3, 3);
  e << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  const PbhMarginResult c = PbhMargins(e, Eigen::Vector3d(0.01923660, -0.16463752, 1.0));
  ASSERT_EQ(c.margins.size(), 3);
  EXPECT_GT(c.min_margin, 1e-2);
  const PbhMarginResult o = PbhObserverMargins(e, Eigen::RowVector3d(1, 0, 0));
  EXPECT_GT(o.min_margin, 1e-2);
  // Without J the actuator pair alone would be uncontrollable at 0 (ΠB has last entry 0 and the
  // third state is driven only through J): margin ~0.
  const PbhMarginResult no_j = PbhMargins(e, Eigen::Vector3d(0.01923660, -0.16463752, 0.0));
  EXPECT_LE(no_j.min_margin, 1e-14);
}

}  // namespace
}  // namespace pdeode::numerics
