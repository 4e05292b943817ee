#include "pdeode/numerics/schur_reorder.h"

#include <gtest/gtest.h>

#include "pdeode/core/error.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

using testing::Complex;

// Reordering is a sequence of unitary similarities: U T U* must reproduce M to rounding
// (‖M‖ ≈ 10 here, so 1e-12 leaves ~50 ulps per swap of headroom).
TEST(OrderedComplexSchur, SelectedEigenvaluesComeFirstAndFactorizationHolds) {
  const Eigen::MatrixXd m = testing::RandomMatrix(7, 7, 11u);
  const OrderedSchur s =
      OrderedComplexSchur(m.cast<Complex>(), [](Complex l) { return l.real() >= 0.0; });
  EXPECT_LE((s.u * s.t * s.u.adjoint() - m.cast<Complex>()).norm(), 1e-12 * m.norm());
  EXPECT_LE((s.u.adjoint() * s.u - Eigen::MatrixXcd::Identity(7, 7)).norm(), 1e-13);
  EXPECT_LE(s.t.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 1e-14);
  for (Eigen::Index i = 0; i < 7; ++i) {
    EXPECT_EQ(s.t(i, i).real() >= 0.0, i < s.selected) << "position " << i;
  }
}

TEST(RealInvariantSubspace, BasisIsInvariantAndReal) {
  // Block diagonal with a complex pair 1 ± 2i (unstable), −1, −3 ± i, rotated.
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(5, 5);
  d.block<2, 2>(0, 0) << 1, 2, -2, 1;
  d(2, 2) = -1;
  d.block<2, 2>(3, 3) << -3, 1, -1, -3;
  const Eigen::MatrixXd q = testing::RandomOrthogonal(5, 3u);
  const Eigen::MatrixXd m = q * d * q.transpose();
  const RealInvariantSubspace sub =
      ComputeRealInvariantSubspace(m, [](Complex l) { return l.real() >= 0.0; });
  ASSERT_EQ(sub.basis.cols(), 2);
  const Eigen::MatrixXd& v = sub.basis;
  EXPECT_LE((m * v - v * (v.transpose() * m * v)).norm(), 1e-13 * m.norm());
  EXPECT_LE((v.transpose() * sub.complement).norm(), 1e-14);
  EXPECT_LE(sub.realness_defect, 1e-13);
}

TEST(RealInvariantSubspace, SplittingAConjugatePairThrows) {
  Eigen::MatrixXd m(2, 2);
  m << 0, 1, -1, 0;  // ±i
  EXPECT_THROW(ComputeRealInvariantSubspace(m, [](Complex l) { return l.imag() > 0.0; }),
               DesignError);
}

}  // namespace
}  // namespace pdeode::numerics
