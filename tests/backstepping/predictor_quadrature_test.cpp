// The predictor's quadrature (docs/backstepping.md §7) against the continuous law of §1a,
//   U = K e^{AD} X + ∫_0^D K e^{A(D−y)} B u(y) dy,
// evaluated independently: matrix exponentials at 40 Gauss–Legendre nodes. The discrete law
// u = K_w X + K_z z_h must give K_w = K e^{AD} at every N (the input node's quadrature term is
// extrapolated, not solved for, so no O(h) loop factor multiplies it), and converge at second
// order on smooth line profiles.
#include <cstdio>

#include "bs_test_util.h"

namespace pdeode::synthesis::bstest {
namespace {

double Profile(double y) { return std::cos(1.3 * y) + 0.5 * y * y - 0.2; }

/// The continuous predictor's line integral for the profile above (D = ℓ / c).
double ExactIntegral(const Plant& p, double d) {
  const Quadrature q = GaussLegendre(40, 0.0, d);
  double sum = 0.0;
  for (Eigen::Index k = 0; k < q.x.size(); ++k) {
    sum += q.w(k) * (p.K * (p.A * (d - q.x(k))).exp() * p.B)(0, 0) * Profile(q.x(k));
  }
  return sum;
}

struct Discrete {
  double k_w_error;  ///< ‖K_w − K e^{AD}‖ / ‖K e^{AD}‖
  double integral;   ///< K_z z_h for the sampled profile
};

Discrete Predictor(double length, double speed, int n_grid) {
  const Plant p = TestPlant();
  const auto model = Transport(length, speed);
  const DiscreteSystem d = model.Discretize(n_grid);
  const BacksteppingDesign bs = DesignBackstepping(model, d, p.A, p.B, MatrixXd(), Role::kActuator, p.K);
  const MatrixXd k_exact = p.K * (p.A * bs.D).exp();
  const ProfileMap* pz = nullptr;
  for (const auto& profile : d.profiles) if (profile.name == "z") pz = &profile;
  Eigen::VectorXd f(d.nodes.size());
  for (Eigen::Index j = 0; j < f.size(); ++j) f(j) = Profile(d.nodes(j) / speed);
  const Eigen::VectorXd z = MatrixXd(pz->map).transpose() * f;  // the state holding these values
  return {(bs.K_w - k_exact).norm() / k_exact.norm(), (bs.K_z * z)(0, 0)};
}

TEST(PredictorQuadrature, OdeGainIsExactAtEveryResolution) {
  // Before: K_w = K e^{AD} / (1 − (h/2) K B), 0.75 % low at N = 200 on the oscillator's delay.
  for (const int n : {20, 50, 200}) EXPECT_LT(Predictor(1.0, 1.0, n).k_w_error, 1e-14) << "N = " << n;
}

TEST(PredictorQuadrature, LineIntegralConvergesAtSecondOrder) {
  const Plant p = TestPlant();
  for (const auto& [length, speed] : {std::pair{1.0, 1.0}, std::pair{2.0, 2.0}, std::pair{1.5, 0.75}}) {
    const double exact = ExactIntegral(p, length / speed);
    double previous = 0.0;
    for (const int n : {50, 100, 200, 400}) {
      const double error = std::abs(Predictor(length, speed, n).integral - exact);
      std::printf("l = %g, c = %g, N = %d: |quadrature - exact| = %.3e\n", length, speed, n, error);
      EXPECT_LT(error, 5.0 / (static_cast<double>(n) * n) * std::abs(exact) + 1e-13);
      // Halving h divides an O(h²) error by 4; 3 leaves room for the pre-asymptotic range.
      if (previous > 0.0) {
        EXPECT_GT(previous / error, 3.0) << "N = " << n;
      }
      previous = error;
    }
  }
}

}  // namespace
}  // namespace pdeode::synthesis::bstest
