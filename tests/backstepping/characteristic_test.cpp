// Test 1 (docs/backstepping.md §8): the characteristic-function identities. Inserting e^{st}(X0, φ(x))
// into the original closed loop (plant + law, or observer error system) gives a scalar Δ(s)
// whose zeros are the closed-loop eigenvalues; the kernels are right iff
//     Δ(s) = f_target(s) · det(sI − A − BK) / det(sI − A)      (A − LC for observers),
// with f_target = e^{sD} (transport), cosh(√s D) (heat, Neumann at 0), sinh(√s D)/√s (heat,
// Dirichlet at 0), cosh(sD) + c sinh(sD) (damped string). The kernels come from the library
// (ActuatorStateGain / ActuatorKernel / ActuatorVelocityKernel / ObserverOdeGain /
// ObserverPdeGain), Δ(s) is assembled here independently with 80-node Gauss–Legendre quadrature
// (the integrands are entire and smooth, so the quadrature error is at rounding level).
// Tolerance 1e-9 relative (the Python reference reaches ≤ 3e-12; the rounded K, L of §8 enter
// both sides identically, so they do not limit the identity).
#include <random>

#include "bs_test_util.h"

namespace pdeode::synthesis::bstest {
namespace {

using Cx = std::complex<double>;
using Law = BacksteppingLaw;
constexpr double kTol = 1e-9;

struct Points {
  std::vector<Cx> s;
};
Points SixPoints() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> re(-3, 3), im(-6, 6);
  Points p;
  for (int i = 0; i < 6; ++i) {
    const double a = re(rng), b = im(rng);
    p.s.emplace_back(a, b);
  }
  return p;
}

Eigen::MatrixXcd Resolvent(const MatrixXd& a, Cx s) {
  const Eigen::Index n = a.rows();
  return (s * Eigen::MatrixXcd::Identity(n, n) - a.cast<Cx>()).inverse();
}
Cx Ratio(const MatrixXd& a, const MatrixXd& closed, Cx s) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXcd i = Eigen::MatrixXcd::Identity(n, n);
  return (s * i - closed.cast<Cx>()).determinant() / (s * i - a.cast<Cx>()).determinant();
}
Cx Sq(Cx s) { return std::sqrt(s); }
Cx Snc(Cx s, double x) { return std::sinh(Sq(s) * x) / Sq(s); }

template <class DeltaFn, class TargetFn>
double WorstError(const MatrixXd& a, const MatrixXd& closed, DeltaFn delta, TargetFn target) {
  double worst = 0.0;
  for (const Cx s : SixPoints().s) {
    const Cx t = target(s) * Ratio(a, closed, s);
    worst = std::max(worst, std::abs(delta(s) - t) / std::max(1.0, std::abs(t)));
  }
  return worst;
}

class Characteristic : public ::testing::TestWithParam<double> {};

TEST_P(Characteristic, ActuatorLaws) {
  const double d = GetParam();
  const Plant p = TestPlant();
  const Quadrature q = GaussLegendre(80, 0.0, d);
  const MatrixXd abk = p.A + p.B * p.K;
  auto actuator = [&](Law law, double c, auto profile, auto target) {
    const Eigen::RowVectorXd gamma = ActuatorStateGain(law, p.A, p.B, p.K, d, c);
    std::vector<double> k(q.x.size()), sig(q.x.size());
    for (Eigen::Index j = 0; j < q.x.size(); ++j) {
      k[j] = ActuatorKernel(law, p.A, p.B, p.K, d - q.x(j), c);
      sig[j] = ActuatorVelocityKernel(law, p.A, p.B, p.K, d - q.x(j), c);
    }
    auto delta = [&](Cx s) {
      Cx v = profile(s, d) - (gamma.cast<Cx>() * Resolvent(p.A, s) * p.B.cast<Cx>())(0, 0);
      for (Eigen::Index j = 0; j < q.x.size(); ++j) {
        v -= q.w(j) * (k[j] + s * sig[j]) * profile(s, q.x(j));
      }
      return v;
    };
    return WorstError(p.A, abk, delta, target);
  };
  const auto exp_profile = [](Cx s, double x) { return std::exp(s * x); };
  const auto cosh_profile = [](Cx s, double x) { return std::cosh(Sq(s) * x); };
  const auto sinh_profile = [](Cx s, double x) { return Snc(s, x); };
  const double e1 = actuator(Law::kTransport, 1.0, exp_profile, [&](Cx s) { return std::exp(s * d); });
  const double e2 = actuator(Law::kHeat, 1.0, cosh_profile, [&](Cx s) { return std::cosh(Sq(s) * d); });
  const double e4 = actuator(Law::kHeatNeumannInterconnection, 1.0, sinh_profile,
                             [&](Cx s) { return Snc(s, d); });
  EXPECT_LT(e1, kTol) << "§1a transport, D = " << d;
  EXPECT_LT(e2, kTol) << "§2a heat, D = " << d;
  EXPECT_LT(e4, kTol) << "§4 Neumann interconnection, D = " << d;
  for (const double c : {0.5, 1.0, 2.0}) {
    const auto wave_profile = [](Cx s, double x) { return std::cosh(s * x); };
    const double e3 = actuator(Law::kString, c, wave_profile,
                               [&](Cx s) { return std::cosh(s * d) + c * std::sinh(s * d); });
    EXPECT_LT(e3, kTol) << "§3a string c = " << c << ", D = " << d;
  }
  RecordProperty("transport_err", std::to_string(e1));
}

TEST_P(Characteristic, Observers) {
  const double d = GetParam();
  const Plant p = TestPlant();
  const Quadrature q = GaussLegendre(80, 0.0, d);
  const MatrixXd alc = p.A - p.L * p.C;
  auto observer = [&](Law law, auto kernel, auto target, double c) {
    const Eigen::VectorXd lx = ObserverOdeGain(law, p.A, p.L, d, c);
    std::vector<double> l(q.x.size());
    for (Eigen::Index j = 0; j < q.x.size(); ++j) l[j] = ObserverPdeGain(law, p.A, p.C, p.L, q.x(j), c);
    auto delta = [&](Cx s) {
      Cx v = target(s) + (p.C.cast<Cx>() * Resolvent(p.A, s) * lx.cast<Cx>())(0, 0);
      for (Eigen::Index j = 0; j < q.x.size(); ++j) v += q.w(j) * kernel(s, d - q.x(j)) * l[j];
      return v;
    };
    return WorstError(p.A, alc, delta, target);
  };
  const double e1 = observer(Law::kTransport, [](Cx s, double x) { return std::exp(s * x); },
                             [&](Cx s) { return std::exp(s * d); }, 1.0);
  const double e2 = observer(Law::kHeat, [](Cx s, double x) { return Snc(s, x); },
                             [&](Cx s) { return std::cosh(Sq(s) * d); }, 1.0);
  EXPECT_LT(e1, kTol) << "§1b delay observer, D = " << d;
  EXPECT_LT(e2, kTol) << "§2b heat observer, D = " << d;

  // §3b (derived in docs/backstepping.md only): Δ(s) = cosh(sD) + c(s + CL) sinh(sD)/s + C R(s) G(D) L
  //   + ∫ sinh(s(D−y))/s · C G(y) (A + s) L dy.
  for (const double c : {0.5, 1.0, 2.0}) {
    const Eigen::VectorXd gd = ObserverOdeGain(Law::kString, p.A, p.L, d, c);
    std::vector<double> l0(q.x.size()), l1(q.x.size());
    for (Eigen::Index j = 0; j < q.x.size(); ++j) {
      l0[j] = ObserverPdeGain(Law::kString, p.A, p.C, p.L, q.x(j), c);
      l1[j] = (p.C * StringObserverShape(p.A, q.x(j), c) * p.A * p.L)(0, 0);
    }
    const double cl = (p.C * p.L)(0, 0);
    const auto target = [&](Cx s) { return std::cosh(s * d) + c * std::sinh(s * d); };
    auto delta = [&](Cx s) {
      Cx v = std::cosh(s * d) + c * (s + cl) * std::sinh(s * d) / s +
             (p.C.cast<Cx>() * Resolvent(p.A, s) * gd.cast<Cx>())(0, 0);
      for (Eigen::Index j = 0; j < q.x.size(); ++j) {
        v += q.w(j) * std::sinh(s * (d - q.x(j))) / s * (l1[j] + s * l0[j]);
      }
      return v;
    };
    EXPECT_LT(WorstError(p.A, alc, delta, target), kTol) << "§3b string observer c = " << c;
  }
}

// Negative control (docs/backstepping.md §0 pitfall): the block [I 0] e^{Mx} [0; I] = A·Sh is NOT Sh; a heat
// kernel built from it must fail the identity by O(1).
TEST(CharacteristicControl, WrongHeatBlockFails) {
  const double d = 1.0;
  const Plant p = TestPlant();
  const Quadrature q = GaussLegendre(80, 0.0, d);
  const Eigen::RowVectorXd gamma = ActuatorStateGain(Law::kHeat, p.A, p.B, p.K, d);
  double worst = 0.0;
  for (const Cx s : SixPoints().s) {
    Cx v = std::cosh(Sq(s) * d) - (gamma.cast<Cx>() * Resolvent(p.A, s) * p.B.cast<Cx>())(0, 0);
    for (Eigen::Index j = 0; j < q.x.size(); ++j) {
      const double wrong = (p.K * p.A * MatrixCoshSinh(p.A, d - q.x(j)).sh * p.B)(0, 0);
      v -= q.w(j) * wrong * std::cosh(Sq(s) * q.x(j));
    }
    const Cx t = std::cosh(Sq(s) * d) * Ratio(p.A, p.A + p.B * p.K, s);
    worst = std::max(worst, std::abs(v - t) / std::max(1.0, std::abs(t)));
  }
  EXPECT_GT(worst, 1e-2);
}

TEST(MatrixFunctions, CoshSinhIdentities) {
  const Plant p = TestPlant();
  const CoshSinh a = MatrixCoshSinh(p.A, 0.7), b = MatrixCoshSinh(p.A, 0.3), ab = MatrixCoshSinh(p.A, 0.4);
  // Sh(a−b) = Sh(a)Ch(b) − Ch(a)Sh(b);  Ch² − A Sh² = I.
  EXPECT_LT((ab.sh - (a.sh * b.ch - a.ch * b.sh)).norm(), 1e-13);
  EXPECT_LT((a.ch * a.ch - p.A * a.sh * a.sh - MatrixXd::Identity(3, 3)).norm(), 1e-13);
  // Φ(x) = ∫ e^{Aτ} dτ: A Φ = e^{Ax} − I.
  EXPECT_LT((p.A * IntegratedExponential(p.A, 0.9) - ((p.A * 0.9).exp() - MatrixXd::Identity(3, 3))).norm(),
            1e-13);
}

INSTANTIATE_TEST_SUITE_P(Lengths, Characteristic, ::testing::Values(1.0, 2.0));

}  // namespace
}  // namespace pdeode::synthesis::bstest
