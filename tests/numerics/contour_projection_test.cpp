#include "pdeode/numerics/contour_projection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pdeode/core/error.h"
#include "tests/numerics/test_util.h"

namespace pdeode::numerics {
namespace {

using testing::Complex;

// Example 5.1's stable actuator part: G(s) = 1/(√s sinh √s) − 1/s. With
// S(s) = sinh(√s)/√s = Σ_k s^k/(2k+1)! (entire, no branch cut) and S1 = (S − 1)/s,
// G = (1/S − 1)/s = −S1/S, analytic at 0 (G(0) = −1/6); poles at −n²π², n ≥ 1.
Complex Example51Transfer(Complex s) {
  Complex term = 1.0;  // s^k / (2k+1)!
  Complex sum = 1.0, sum1 = 0.0;
  for (int k = 1; k < 80; ++k) {
    term *= s / (2.0 * k * (2.0 * k + 1.0));
    sum += term;
    sum1 += term / s;
    if (std::abs(term) < 1e-18 * std::abs(sum)) break;
  }
  if (s == Complex(0.0)) return -1.0 / 6.0;
  return -sum1 / sum;
}

TransferFunctionCallback Scalar(std::function<Complex(Complex)> f) {
  return [f](Complex s) {
    Eigen::MatrixXcd g(1, 1);
    g(0, 0) = f(s);
    return g;
  };
}

// The series form agrees with the closed form away from 0 (1e-12: cancellation in 1/(√s sinh)−1/s).
TEST(ContourProjection, Example51TransferSeriesMatchesClosedForm) {
  for (Complex s : {Complex(0, 1), Complex(2, -1), Complex(-5, 0.5), Complex(3, 0)}) {
    const Complex r = std::sqrt(s);
    EXPECT_LE(std::abs(Example51Transfer(s) - (1.0 / (r * std::sinh(r)) - 1.0 / s)), 1e-12);
  }
}

// Seed value (the paper's value, recomputed independently to 8 decimals): tolerance 1e-7 covers
// the seed's rounding (5e-9) with margin; the quadrature itself is converged to ~1e-13.
TEST(ContourProjection, Example51PiB) {
  Eigen::MatrixXd e1(3, 3);
  e1 << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  const Eigen::Vector3d f1(0, 1, 0);
  const Eigen::Vector3d expected(0.01923660, -0.16463752, 0.0);
  // σ(A_s) = {−n²π²}: −9 is to its right. Also a pessimistic −1 (three small circles).
  for (double abscissa : {-9.0, -1.0}) {
    const ContourProjection p =
        ProjectedInputFromTransfer(e1, f1, Scalar(Example51Transfer), abscissa);
    ASSERT_EQ(p.value.rows(), 3);
    ASSERT_EQ(p.value.cols(), 1);
    EXPECT_LE((p.value.col(0) - expected).cwiseAbs().maxCoeff(), 1e-7) << "a = " << abscissa;
    EXPECT_LE(p.error_estimate, 1e-11);
    EXPECT_LE(p.imaginary_part, 1e-12);
    EXPECT_EQ(p.circles.size(), abscissa == -9.0 ? 1u : 3u);
  }
}

// Example 5.2: G(s) = e^{−s}, Ḡ = [1, 0]; C1Π = Ḡ e^{−E} = [cos 1, −sin 1] exactly.
TEST(ContourProjection, Example52CPi) {
  Eigen::MatrixXd e1(2, 2);
  e1 << 0, 1, -1, 0;
  const Eigen::RowVector2d g1(1, 0);
  const ContourProjection p = ProjectedOutputFromTransfer(
      e1, g1, Scalar([](Complex s) { return std::exp(-s); }), -1.0);
  ASSERT_EQ(p.value.rows(), 1);
  ASSERT_EQ(p.value.cols(), 2);
  EXPECT_NEAR(p.value(0, 0), std::cos(1.0), 1e-12);
  EXPECT_NEAR(p.value(0, 1), -std::sin(1.0), 1e-12);
}

// Jordan block, closed form: for SISO G, ΠB1 = G(E1) F1; E1 = [[1,1],[0,1]], G = 1/(s+2):
// G(E1) = (E1 + 2I)⁻¹ = [[1/3, −1/9], [0, 1/3]], so ΠB1 = [−1/9, 1/3]ᵀ. No derivative of G is
// supplied: the contour integral produces the G′ term by itself.
TEST(ContourProjection, JordanBlockClosedForm) {
  Eigen::MatrixXd e1(2, 2);
  e1 << 1, 1, 0, 1;
  const Eigen::Vector2d f1(0, 1);
  const ContourProjection p = ProjectedInputFromTransfer(
      e1, f1, Scalar([](Complex s) { return 1.0 / (s + 2.0); }), -1.5);
  EXPECT_NEAR(p.value(0, 0), -1.0 / 9.0, 1e-13);
  EXPECT_NEAR(p.value(1, 0), 1.0 / 3.0, 1e-13);
}

// A stable realization (A, B, C): G(s) = C (sI − A)⁻¹ B; the finite-dimensional Sylvester
// equation E1 Π = Π A + F1 C, solved densely in Kronecker form, gives an independent ΠB.
struct Realization {
  Eigen::MatrixXd a, b, c;
  double abscissa;  // max Re σ(A)
  TransferFunctionCallback g() const {
    const Realization self = *this;
    return [self](Complex s) {
      Eigen::MatrixXcd m = -self.a.cast<Complex>();
      m.diagonal().array() += s;
      return Eigen::MatrixXcd(self.c.cast<Complex>() * m.partialPivLu().solve(self.b.cast<Complex>()));
    };
  }
};

Realization MakeRealization(Eigen::Index n, Eigen::Index m, Eigen::Index p, unsigned seed) {
  Realization r;
  r.a = testing::RandomMatrix(n, n, seed);
  r.a.diagonal().array() -= 4.0;
  r.b = testing::RandomMatrix(n, m, seed + 1);
  r.c = testing::RandomMatrix(p, n, seed + 2);
  r.abscissa = testing::Eigenvalues(r.a).real().maxCoeff();
  EXPECT_LT(r.abscissa, -0.5);
  return r;
}

// Tolerance 1e-10 relative: both sides are backward stable, the Sylvester operator is well
// conditioned (spectra ≥ 0.5 apart) and the quadrature tolerance is 1e-12.
TEST(ContourProjection, JordanBlockAgainstRealization) {
  const Realization r = MakeRealization(4, 1, 1, 31u);
  Eigen::MatrixXd j(3, 3);
  j << 0.5, 1, 0, 0, 0.5, 1, 0, 0, 0.5;  // J3(0.5)
  Eigen::MatrixXd s = testing::RandomMatrix(3, 3, 9u);
  s.diagonal().array() += 2.0;
  const Eigen::MatrixXd e1 = s * j * s.inverse();  // eigenvalues split ~eps^(1/3) numerically
  const Eigen::Vector3d f1(1.0, -2.0, 0.5);
  const ContourProjection p = ProjectedInputFromTransfer(e1, f1, r.g(), r.abscissa);
  const Eigen::MatrixXd pi = testing::KroneckerActuator(e1, r.a, f1 * r.c);
  const Eigen::MatrixXd ref = pi * r.b;
  EXPECT_LE((p.value - ref).norm(), 1e-10 * ref.norm());
  EXPECT_EQ(p.circles.size(), 1u);
}

TEST(ContourProjection, MimoActuatorAgainstRealization) {
  const Realization r = MakeRealization(6, 2, 3, 41u);  // G: 3 × 2
  // E1 with eigenvalues 0.3, ±2i, 1 (diagonalizable, rotated).
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(4, 4);
  d(0, 0) = 0.3;
  d.block<2, 2>(1, 1) << 0, 2, -2, 0;
  d(3, 3) = 1.0;
  Eigen::MatrixXd s = testing::RandomMatrix(4, 4, 42u);
  s.diagonal().array() += 3.0;
  const Eigen::MatrixXd e1 = s * d * s.inverse();
  const Eigen::MatrixXd f1 = testing::RandomMatrix(4, 3, 43u);
  const ContourProjection p = ProjectedInputFromTransfer(e1, f1, r.g(), r.abscissa);
  const Eigen::MatrixXd ref = testing::KroneckerActuator(e1, r.a, f1 * r.c) * r.b;
  ASSERT_EQ(p.value.rows(), 4);
  ASSERT_EQ(p.value.cols(), 2);
  EXPECT_LE((p.value - ref).norm(), 1e-10 * ref.norm());
  // The estimate is pessimistic: it bounds the actual error.
  EXPECT_LE((p.value - ref).norm(), std::max(p.error_estimate, 1e-12 * ref.norm()));
}

TEST(ContourProjection, MimoSensorAgainstRealization) {
  const Realization r = MakeRealization(5, 2, 3, 51u);  // G: p × q = 3 × 2
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 3);
  d(0, 0) = 0.0;
  d.block<2, 2>(1, 1) << 0.2, 1.5, -1.5, 0.2;
  Eigen::MatrixXd s = testing::RandomMatrix(3, 3, 52u);
  s.diagonal().array() += 3.0;
  const Eigen::MatrixXd e1 = s * d * s.inverse();
  const Eigen::MatrixXd g1 = testing::RandomMatrix(2, 3, 53u);  // q × n1
  const ContourProjection p = ProjectedOutputFromTransfer(e1, g1, r.g(), r.abscissa);
  // Π E1 = A Π + B G1 (Lemma 4.3), C1Π = C Π.
  const Eigen::MatrixXd ref = r.c * testing::KroneckerSensor(e1, r.a, r.b * g1);
  ASSERT_EQ(p.value.rows(), 3);
  ASSERT_EQ(p.value.cols(), 3);
  EXPECT_LE((p.value - ref).norm(), 1e-10 * ref.norm());
}

// A G evaluated with noise (rounding after a cancellation in a plugin, modelled here as a
// deterministic relative perturbation of size eta that keeps G(conj s) = conj G(s)): the
// quadrature's estimate stops falling at the noise. At 1e-11 that is the answer (accurate to
// the noise, not refused after 16,384 nodes); at 1e-5 it is refused at once, saying why.
TEST(ContourProjection, ANoisyTransferFunctionIsAcceptedAtItsNoiseOrRefusedSayingSo) {
  Eigen::MatrixXd e1(3, 3);
  e1 << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  const Eigen::Vector3d f1(0, 1, 0);
  const Eigen::Vector3d expected(0.01923660, -0.16463752, 0.0);  // as in Example51PiB
  const auto noisy = [](double eta) {
    return Scalar([eta](Complex s) {
      return Example51Transfer(s) * (1.0 + eta * std::sin(1e7 * s.real() + 3e7 * std::abs(s.imag())));
    });
  };
  const ContourProjection quiet = ProjectedInputFromTransfer(e1, f1, noisy(1e-11), -9.0);
  EXPECT_LE((quiet.value.col(0) - expected).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LE(quiet.error_estimate, 1e-8 * quiet.value.norm());
  EXPECT_LT(quiet.nodes_per_circle, 16384);
  try {
    ProjectedInputFromTransfer(e1, f1, noisy(1e-5), -9.0);
    ADD_FAILURE() << "a G with 1e-5 noise was integrated";
  } catch (const DesignError& error) {
    EXPECT_NE(std::string(error.what()).find("the contour quadrature stalls at a relative error of"),
              std::string::npos)
        << error.what();
  }
}

TEST(ContourProjection, RejectsEigenvalueLeftOfAbscissa) {
  Eigen::MatrixXd e1(1, 1);
  e1 << -2.0;
  EXPECT_THROW(ProjectedInputFromTransfer(e1, Eigen::MatrixXd::Ones(1, 1),
                                          Scalar([](Complex) { return Complex(1.0); }), -1.0),
               InputError);
}

TEST(ContourProjection, NonRealTransferFunctionThrows) {
  Eigen::MatrixXd e1(2, 2);
  e1 << 0, 1, -1, 0;
  EXPECT_THROW(ProjectedInputFromTransfer(e1, Eigen::MatrixXd::Ones(2, 1),
                                          Scalar([](Complex) { return Complex(0.0, 1.0); }),
                                          -1.0),
               DesignError);
}

}  // namespace
}  // namespace pdeode::numerics
