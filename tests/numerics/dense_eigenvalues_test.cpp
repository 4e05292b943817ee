#include "pdeode/numerics/dense_eigenvalues.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <thread>
#include <vector>

#include "pdeode/core/error.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

/// A = Q D Qᵀ with Q orthogonal and D block diagonal: real eigenvalues −k/10 and pairs
/// a ± b i in 2 × 2 blocks [[a, b], [−b, a]]. A is normal, so every eigenvalue is perfectly
/// conditioned: dgeev (backward stable) must find each within a small multiple of n ε ‖A‖.
struct KnownSpectrum {
  Eigen::MatrixXd a;
  std::vector<std::complex<double>> eigenvalues;
};

KnownSpectrum NormalMatrixWithPairs(Eigen::Index pairs, Eigen::Index reals, unsigned seed) {
  const Eigen::Index n = 2 * pairs + reals;
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  KnownSpectrum out;
  for (Eigen::Index k = 0; k < pairs; ++k) {
    const double re = -0.5 + 0.03 * static_cast<double>(k) - 2.0;
    const double im = 1.0 + 0.7 * static_cast<double>(k);
    d(2 * k, 2 * k) = d(2 * k + 1, 2 * k + 1) = re;
    d(2 * k, 2 * k + 1) = im;
    d(2 * k + 1, 2 * k) = -im;
    out.eigenvalues.emplace_back(re, im);
    out.eigenvalues.emplace_back(re, -im);
  }
  for (Eigen::Index k = 0; k < reals; ++k) {
    const double value = -static_cast<double>(k + 1) / 10.0;
    d(2 * pairs + k, 2 * pairs + k) = value;
    out.eigenvalues.emplace_back(value, 0.0);
  }
  const Eigen::MatrixXd q = testing::RandomOrthogonal(n, seed);
  out.a = q * d * q.transpose();
  return out;
}

TEST(DenseEigenvalues, FindsTheEigenvaluesOfANormalMatrix) {
  const KnownSpectrum known = NormalMatrixWithPairs(90, 120, 11u);
  const Eigen::VectorXcd computed = DenseEigenvalues(known.a);
  ASSERT_EQ(computed.size(), known.a.rows());
  const double tolerance = 100.0 * static_cast<double>(known.a.rows()) * std::numeric_limits<double>::epsilon() *
                           known.a.norm();
  std::vector<bool> used(computed.size(), false);
  for (const auto& lambda : known.eigenvalues) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index at = -1;
    for (Eigen::Index i = 0; i < computed.size(); ++i) {
      if (!used[static_cast<std::size_t>(i)] && std::abs(computed(i) - lambda) < best) best = std::abs(computed(i) - lambda), at = i;
    }
    ASSERT_GE(at, 0);
    used[static_cast<std::size_t>(at)] = true;
    EXPECT_LE(best, tolerance) << "eigenvalue " << lambda.real() << " + " << lambda.imag() << "i";
  }
}

TEST(DenseEigenvalues, ConjugatePairsAreAdjacentPositiveImaginaryPartFirst) {
  const Eigen::VectorXcd computed = DenseEigenvalues(NormalMatrixWithPairs(5, 3, 12u).a);
  for (Eigen::Index i = 0; i < computed.size(); ++i) {
    if (computed(i).imag() == 0.0) continue;
    ASSERT_GT(computed(i).imag(), 0.0) << i;
    ASSERT_LT(i + 1, computed.size());
    EXPECT_EQ(computed(i + 1), std::conj(computed(i))) << i;
    ++i;
  }
}

// The verification and the margin search run two spectra at once: the same matrix gives the same
// digits on two threads as alone.
TEST(DenseEigenvalues, ConcurrentCallsAgreeWithOne) {
  const Eigen::MatrixXd a = testing::RandomMatrix(250, 250, 13u);
  const Eigen::VectorXcd alone = DenseEigenvalues(a);
  Eigen::VectorXcd first;
  Eigen::VectorXcd second;
  std::thread other([&] { first = DenseEigenvalues(a); });
  second = DenseEigenvalues(a);
  other.join();
  EXPECT_EQ(first, alone);
  EXPECT_EQ(second, alone);
}

TEST(DenseEigenvalues, RefusesWhatHasNoSpectrum) {
  EXPECT_THROW(DenseEigenvalues(Eigen::MatrixXd::Zero(3, 2)), InputError);
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(3, 3);
  a(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DenseEigenvalues(a), InputError);
  EXPECT_EQ(DenseEigenvalues(Eigen::MatrixXd(0, 0)).size(), 0);
}

}  // namespace
}  // namespace pdeode::numerics
