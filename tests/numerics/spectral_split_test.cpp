#include "pdeode/numerics/spectral_split.h"

#include <gtest/gtest.h>

#include "pdeode/core/error.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

using testing::Complex;
using testing::SpectrumDistance;

// Checks T⁻¹ E T = diag(E1, E2) and T T⁻¹ = I; the tolerance scales with κ(T) ‖E‖ eps
// (with a margin of 100 for the Schur/Sylvester steps).
void ExpectBlockDiagonal(const Eigen::MatrixXd& e, const SpectralSplit& s, double threshold = 0.0) {
  const Eigen::Index n = e.rows();
  const double tol = 100.0 * 2.2e-16 * s.condition_t * s.condition_t * std::max(1.0, e.norm());
  EXPECT_LE((s.t * s.t_inv - Eigen::MatrixXd::Identity(n, n)).norm(), tol);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  d.topLeftCorner(s.n1, s.n1) = s.e1;
  d.bottomRightCorner(s.n2, s.n2) = s.e2;
  EXPECT_LE((s.t_inv * e * s.t - d).norm(), tol);
  for (Eigen::Index i = 0; i < s.eigenvalues1.size(); ++i) {
    EXPECT_GE(s.eigenvalues1(i).real(), threshold - 1e-7);
  }
  for (Eigen::Index i = 0; i < s.eigenvalues2.size(); ++i) {
    EXPECT_LT(s.eigenvalues2(i).real(), threshold);
  }
}

TEST(SplitSpectrum, DiagonalizableWithComplexPairs) {
  // Eigenvalues 2, 1 ± 2i (unstable), −1, −0.5 ± 3i (stable), mixed by a non-orthogonal S.
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(6, 6);
  d(0, 0) = -1.0;
  d.block<2, 2>(1, 1) << 1, 2, -2, 1;
  d.block<2, 2>(3, 3) << -0.5, 3, -3, -0.5;
  d(5, 5) = 2.0;
  Eigen::MatrixXd s = testing::RandomMatrix(6, 6, 21u);
  s.diagonal().array() += 3.0;
  const Eigen::MatrixXd e = s * d * s.inverse();
  const SpectralSplit split = SplitSpectrum(e);
  ASSERT_EQ(split.n1, 3);
  ASSERT_EQ(split.n2, 3);
  ExpectBlockDiagonal(e, split);
  // Eigenvalue accuracy ~ κ(S) eps ‖E‖: 1e-10 is ample for this S.
  EXPECT_LE(SpectrumDistance(split.eigenvalues1,
                             testing::Poles({2.0, Complex(1, 2), Complex(1, -2)})),
            1e-10);
  EXPECT_LE(SpectrumDistance(testing::Eigenvalues(split.e1), split.eigenvalues1), 1e-10);
  EXPECT_LE(SpectrumDistance(testing::Eigenvalues(split.e2),
                             testing::Poles({-1.0, Complex(-0.5, 3), Complex(-0.5, -3)})),
            1e-10);
}

TEST(SplitSpectrum, JordanBlock) {
  // Jordan block J2(1) ⊕ (−2) ⊕ J2(−1), mixed: E1 must carry the whole Jordan block at 1.
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(5, 5);
  j(0, 0) = j(1, 1) = 1.0;
  j(0, 1) = 1.0;
  j(2, 2) = -2.0;
  j(3, 3) = j(4, 4) = -1.0;
  j(3, 4) = 1.0;
  Eigen::MatrixXd s = testing::RandomMatrix(5, 5, 4u);
  s.diagonal().array() += 3.0;
  const Eigen::MatrixXd e = s * j * s.inverse();
  const SpectralSplit split = SplitSpectrum(e);
  ASSERT_EQ(split.n1, 2);
  ExpectBlockDiagonal(e, split);
  // E1 − I is nilpotent and nonzero (a genuine Jordan block): (E1 − I)² = 0.
  const Eigen::MatrixXd n1 = split.e1 - Eigen::MatrixXd::Identity(2, 2);
  EXPECT_GT(n1.norm(), 0.1);
  EXPECT_LE((n1 * n1).norm(), 1e-9);
}

TEST(SplitSpectrum, Example51AllOnTheImaginaryAxis) {
  Eigen::MatrixXd e(3, 3);
  e << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  const SpectralSplit split = SplitSpectrum(e);
  EXPECT_EQ(split.n1, 3);
  EXPECT_EQ(split.n2, 0);
  EXPECT_EQ(split.t, Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(split.e1, e);
  EXPECT_LE(SpectrumDistance(split.eigenvalues1,
                             testing::Poles({0.0, Complex(0, 1), Complex(0, -1)})),
            1e-14);
}

TEST(SplitSpectrum, AlreadySplitBlockDiagonalInput) {
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(4, 4);
  e.block<2, 2>(0, 0) << 0, 1, -1, 0;
  e.block<2, 2>(2, 2) << -1, 0, 0, -2;
  const SpectralSplit split = SplitSpectrum(e);
  ASSERT_EQ(split.n1, 2);
  ExpectBlockDiagonal(e, split);
  EXPECT_NEAR(split.condition_t, 1.0, 1e-12);  // nothing to decouple: T is orthogonal
}

TEST(SplitSpectrum, AllStableAndThreshold) {
  Eigen::MatrixXd e(2, 2);
  e << -1, 5, 0, -3;
  EXPECT_EQ(SplitSpectrum(e).n1, 0);
  const SpectralSplit split = SplitSpectrum(e, -2.0);  // Re λ ≥ −2: only −1
  ASSERT_EQ(split.n1, 1);
  EXPECT_NEAR(split.e1(0, 0), -1.0, 1e-14);
  EXPECT_NEAR(split.e2(0, 0), -3.0, 1e-14);
  ExpectBlockDiagonal(e, split, -2.0);
}

TEST(SplitSpectrum, RejectsNonSquare) {
  EXPECT_THROW(SplitSpectrum(Eigen::MatrixXd::Zero(2, 3)), InputError);
}

}  // namespace
}  // namespace pdeode::numerics
