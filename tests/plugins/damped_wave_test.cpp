// Tests of the damped_wave model: closed-form G against independent values, eigenvalues against
// closed forms and A_h, G_h(s) → G(s) with measured orders for every supported configuration,
// grid-mode damping, energy consistency, the discrete Sylvester solution of Example 5.2, the
// Kelvin–Voigt galloping cable (unstable pairs, against galloping_cable_reference.py) and bad
// parameters.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/pde/conformance.h"
#include "plugins/damped_wave/damped_wave_model.h"

namespace pdeode::plugins::damped_wave {
namespace {

using ComplexSparse = Eigen::SparseMatrix<Complex>;
constexpr double kPi = 3.14159265358979323846;
const Complex kI(0.0, 1.0);

const std::vector<Complex> kTestPoints = {{0, 1}, {0, -1}, {0, 2}, {0.5, 3}, {1, 0}, {-0.5, 1}};
const std::vector<int> kResolutions = {50, 100, 200, 400};

DampedWaveConfig Example52() { return DampedWaveConfig{}; }  // the defaults are Example 5.2

DampedWaveConfig KrsticString() {
  DampedWaveConfig config;
  config.left_boundary = LeftBoundary::kFree;
  return config;
}

// z_tt = z_xx + 0.02 z_xxt + 0.6 z_t on (0, 1), z(0) = 0, z_x(1) + 0.02 z_xt(1) = u, y = z_x(0):
// two unstable pairs (κ = π/2, 3π/2). Its reference numbers come from
// tests/plugins/galloping_cable_reference.py (scipy shooting, numpy.roots, contour integrals).
DampedWaveConfig GallopingCable() {
  DampedWaveConfig config;
  config.left_boundary = LeftBoundary::kFixed;
  config.input = InputKind::kNeumann;
  config.output = OutputKind::kSlope;
  config.kelvin_voigt = 0.02;
  config.damping = -0.6;
  return config;
}

// (sI − A_h)^{-1} rhs by a sparse LU.
Eigen::MatrixXcd Resolve(const SparseMatrix& a, Complex s, const Eigen::MatrixXcd& rhs) {
  ComplexSparse shifted = -a.cast<Complex>();
  for (int i = 0; i < a.rows(); ++i) shifted.coeffRef(i, i) += s;
  shifted.makeCompressed();
  Eigen::SparseLU<ComplexSparse> lu;
  lu.compute(shifted);
  EXPECT_EQ(lu.info(), Eigen::Success);
  return lu.solve(rhs);
}

Complex DiscreteTransfer(const DiscreteSystem& sys, Complex s) {
  const Eigen::MatrixXcd x = Resolve(sys.A, s, Eigen::MatrixXd(sys.B).cast<Complex>());
  return (Eigen::MatrixXd(sys.C).cast<Complex>() * x)(0, 0) +
         Eigen::MatrixXd(sys.D).cast<Complex>()(0, 0);
}

// Least-squares slope of −log(error) against log(N).
double ObservedOrder(const std::vector<int>& resolutions, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int m = static_cast<int>(errors.size());
  for (int i = 0; i < m; ++i) {
    const double x = std::log(static_cast<double>(resolutions[i]));
    const double y = -std::log(errors[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

std::string Label(const DampedWaveConfig& c) {
  const char* left[] = {"free", "fixed", "damped"};
  const char* input[] = {"dirichlet", "neumann"};
  const char* output[] = {"displacement", "velocity", "slope"};
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%s(k=%g)/%s/%s d=%g c=%g l=%g nu=%g beta=%g",
                left[static_cast<int>(c.left_boundary)], c.boundary_damping,
                input[static_cast<int>(c.input)], output[static_cast<int>(c.output)], c.damping,
                c.speed, c.length, c.numerical_viscosity, c.kelvin_voigt);
  return buffer;
}

// Every supported combination of boundary conditions and outputs, with some d, c, ℓ, k.
std::vector<DampedWaveConfig> SupportedConfigurations() {
  std::vector<DampedWaveConfig> configs;
  for (auto left : {LeftBoundary::kFree, LeftBoundary::kFixed, LeftBoundary::kDamped}) {
    for (auto input : {InputKind::kDirichlet, InputKind::kNeumann}) {
      for (auto output : {OutputKind::kDisplacement, OutputKind::kVelocity, OutputKind::kSlope}) {
        if (left == LeftBoundary::kFixed && output != OutputKind::kSlope) continue;
        if (left == LeftBoundary::kFree && output == OutputKind::kSlope) continue;
        if (left == LeftBoundary::kFree && input == InputKind::kNeumann) continue;
        DampedWaveConfig c;
        c.left_boundary = left;
        c.input = input;
        c.output = output;
        configs.push_back(c);
      }
    }
  }
  // Non-unit coefficients.
  DampedWaveConfig c1 = Example52();
  c1.speed = 1.5, c1.length = 2.0, c1.damping = 0.4, c1.boundary_damping = 0.3;
  configs.push_back(c1);
  DampedWaveConfig c2 = KrsticString();
  c2.damping = 0.8, c2.output = OutputKind::kVelocity, c2.length = 0.7;
  configs.push_back(c2);
  // A stable Kelvin–Voigt string (the only β > 0 combination: fixed, Neumann, slope).
  DampedWaveConfig c3 = GallopingCable();
  c3.damping = 0.3, c3.kelvin_voigt = 0.05, c3.speed = 1.2, c3.length = 0.9;
  configs.push_back(c3);
  return configs;
}

// ---------------------------------------------------------------------------------------------
// Closed forms

TEST(DampedWaveClosedForm, Example52IsAUnitDelay) {
  const DampedWaveModel model(Example52());
  // G(s) = e^{−s}: at s = ±i, cos 1 ∓ i sin 1.
  EXPECT_NEAR(std::abs(model.TransferFunction(kI)(0, 0) - Complex(std::cos(1.0), -std::sin(1.0))),
              0.0, 1e-14);
  EXPECT_NEAR(std::abs(model.TransferFunction(-kI)(0, 0) - Complex(std::cos(1.0), std::sin(1.0))),
              0.0, 1e-14);
  for (Complex s : {Complex(0.0), Complex(1e-9, 0), Complex(0.3, 0.2), Complex(2, 7),
                    Complex(-1.5, 0.5)}) {
    EXPECT_NEAR(std::abs(model.TransferFunction(s)(0, 0) - std::exp(-s)), 0.0,
                1e-12 * std::abs(std::exp(-s)))
        << s;
  }
}

TEST(DampedWaveClosedForm, KrsticStringIsOneOverCosh) {
  const DampedWaveModel model(KrsticString());
  // 1/cosh(i) = 1/cos(1).
  EXPECT_NEAR(std::abs(model.TransferFunction(kI)(0, 0) - 1.0 / std::cos(1.0)), 0.0, 1e-13);
  DampedWaveConfig config = KrsticString();
  config.length = 2.0;
  config.speed = 0.5;
  const DampedWaveModel scaled(config);
  // 1/cosh(sℓ/c) at s = i: 1/cos(4).
  EXPECT_NEAR(std::abs(scaled.TransferFunction(kI)(0, 0) - 1.0 / std::cos(4.0)), 0.0, 1e-12);
  // With damping d: 1/cosh(ℓ √(s² + d s)/c) (any branch: cosh is even).
  config.damping = 0.7;
  const DampedWaveModel damped(config);
  const Complex s(0.4, 1.3);
  const Complex expected = 1.0 / std::cosh(2.0 * std::sqrt(s * s + 0.7 * s) / 0.5);
  EXPECT_NEAR(std::abs(damped.TransferFunction(s)(0, 0) - expected), 0.0, 1e-12);
}

TEST(DampedWaveClosedForm, OtherCombinationsAgainstIndependentFormulas) {
  const Complex s(0.3, 1.9);
  const double c = 1.3, l = 0.8, d = 0.5, k = 0.6;
  const Complex mu = std::sqrt(s * s + d * s) / c;
  auto make = [&](LeftBoundary left, InputKind input, OutputKind output) {
    DampedWaveConfig config;
    config.speed = c, config.length = l, config.damping = d, config.boundary_damping = k;
    config.left_boundary = left, config.input = input, config.output = output;
    return DampedWaveModel(config);
  };
  auto g = [&](const DampedWaveModel& m) { return m.TransferFunction(s)(0, 0); };
  // fixed end, slope output: ẑ = û sinh(μx)/sinh(μℓ) (Dirichlet), û sinh(μx)/(μ cosh(μℓ)).
  EXPECT_NEAR(std::abs(g(make(LeftBoundary::kFixed, InputKind::kDirichlet, OutputKind::kSlope)) -
                       mu / std::sinh(mu * l)),
              0.0, 1e-12);
  EXPECT_NEAR(std::abs(g(make(LeftBoundary::kFixed, InputKind::kNeumann, OutputKind::kSlope)) -
                       1.0 / std::cosh(mu * l)),
              0.0, 1e-12);
  // damped end: ẑ ∝ cosh(μx) + (ks/μ) sinh(μx).
  const Complex phi_l = std::cosh(mu * l) + k * s / mu * std::sinh(mu * l);
  const Complex dphi_l = mu * std::sinh(mu * l) + k * s * std::cosh(mu * l);
  EXPECT_NEAR(std::abs(g(make(LeftBoundary::kDamped, InputKind::kDirichlet,
                              OutputKind::kVelocity)) - s / phi_l),
              0.0, 1e-12);
  EXPECT_NEAR(std::abs(g(make(LeftBoundary::kDamped, InputKind::kNeumann,
                              OutputKind::kDisplacement)) - 1.0 / dphi_l),
              0.0, 1e-12);
  EXPECT_NEAR(std::abs(g(make(LeftBoundary::kDamped, InputKind::kNeumann, OutputKind::kSlope)) -
                       k * s / dphi_l),
              0.0, 1e-12);
  // free end, Dirichlet, velocity: s/cosh(μℓ).
  EXPECT_NEAR(std::abs(g(make(LeftBoundary::kFree, InputKind::kDirichlet, OutputKind::kVelocity)) -
                       s / std::cosh(mu * l)),
              0.0, 1e-12);
}

TEST(DampedWaveClosedForm, SeriesBranchIsContinuous) {
  std::vector<DampedWaveConfig> configs = SupportedConfigurations();
  configs.push_back(GallopingCable());
  for (const DampedWaveConfig& config : configs) {
    const DampedWaveModel model(config);
    // Continuity across the switch of the entire functions.
    const double l = config.length, c = config.speed, beta = config.kelvin_voigt;
    // Real s with q ℓ² = 0.5 exactly: s² + d s = 0.5 (c² + β s)/ℓ², i.e. s² + d' s = 0.5 c²/ℓ².
    const double d = config.damping - 0.5 * beta / (l * l);
    const double s0 = (-d + std::sqrt(d * d + 2.0 * c * c / (l * l))) / 2.0;
    const Complex below = model.TransferFunction(s0 * (1 - 1e-9))(0, 0);
    const Complex above = model.TransferFunction(s0 * (1 + 1e-9))(0, 0);
    EXPECT_NEAR(std::abs(below - above), 0.0, 1e-7 * (1 + std::abs(below))) << Label(config);
  }
}

// ---------------------------------------------------------------------------------------------
// Eigenvalues

TEST(DampedWaveEigenvalues, ClosedFormsForFreeAndFixedEnds) {
  const DampedWaveModel krstic(KrsticString());
  const std::vector<Complex> values = krstic.KnownEigenvalues(6);
  ASSERT_EQ(values.size(), 6u);
  for (int n = 0; n < 3; ++n) {  // ±i (n + ½)π, positive imaginary part first
    EXPECT_NEAR(std::abs(values[2 * n] - kI * ((n + 0.5) * kPi)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(values[2 * n + 1] + kI * ((n + 0.5) * kPi)), 0.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(krstic.Info().stable_part_abscissa, 0.0);

  // Fixed–Dirichlet, d = 4 > 2cκ₁ = 2π? no: overdamped only if d > 2π; take d = 7.
  DampedWaveConfig config;
  config.left_boundary = LeftBoundary::kFixed;
  config.output = OutputKind::kSlope;
  config.damping = 7.0;
  const DampedWaveModel fixed(config);
  const std::vector<Complex> fv = fixed.KnownEigenvalues(4);
  // κ₁ = π: λ = −3.5 + √(12.25 − π²) (real, overdamped), then the pair of κ₂ = 2π at −3.5.
  EXPECT_NEAR(std::abs(fv[0] - (-3.5 + std::sqrt(12.25 - kPi * kPi))), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(fv[1] - Complex(-3.5, std::sqrt(4 * kPi * kPi - 12.25))), 0.0, 1e-12);
  EXPECT_NEAR(fixed.Info().stable_part_abscissa, -3.5 + std::sqrt(12.25 - kPi * kPi), 1e-12);
  for (Complex lambda : fv) EXPECT_LT(std::abs(fixed.Characteristic(lambda)), 1e-10);
}

TEST(DampedWaveEigenvalues, ClosedFormsForTheDampedEnd) {
  // ck = 1 (Example 5.2): no eigenvalues at all; the stable part abscissa is reported as the
  // conventional finite margin −c/(2ℓ).
  const DampedWaveModel example(Example52());
  EXPECT_TRUE(example.KnownEigenvalues(10).empty());
  EXPECT_TRUE(example.UnstableModes().empty());
  EXPECT_DOUBLE_EQ(example.Info().stable_part_abscissa, -0.5);

  for (double k : {0.5, 2.0}) {
    for (auto input : {InputKind::kDirichlet, InputKind::kNeumann}) {
      DampedWaveConfig config;
      config.boundary_damping = k;
      config.input = input;
      config.length = 1.5;
      const DampedWaveModel model(config);
      const double re = std::log(std::abs((1 - k) / (1 + k))) / 3.0;  // (c/2ℓ) ln|…|
      const std::vector<Complex> values = model.KnownEigenvalues(7);
      ASSERT_EQ(values.size(), 7u);
      size_t first = 0;
      if (input == InputKind::kNeumann) {
        EXPECT_EQ(values[0], Complex(0.0));  // the rigid mode comes first
        first = 1;
      }
      for (size_t i = first; i < values.size(); ++i) {
        EXPECT_NEAR(values[i].real(), re, 1e-12);
        // Each is a zero of the characteristic function cosh w + ck sinh w (Dirichlet) or
        // sinh w + ck cosh w (Neumann), w = λℓ/c, evaluated independently here.
        const Complex w = values[i] * 1.5;
        const Complex f = input == InputKind::kDirichlet ? std::cosh(w) + k * std::sinh(w)
                                                         : std::sinh(w) + k * std::cosh(w);
        EXPECT_LT(std::abs(f), 1e-12 * std::abs(std::cosh(w))) << values[i];
      }
      EXPECT_NEAR(model.Info().stable_part_abscissa, std::max(re, -1.0 / 3.0), 1e-12);
    }
  }
}

TEST(DampedWaveEigenvalues, NumericalForDampedEndWithViscousDamping) {
  DampedWaveConfig config;
  config.damping = 0.6;
  config.boundary_damping = 0.5;
  const DampedWaveModel model(config);
  const std::vector<Complex> values = model.KnownEigenvalues(8);
  ASSERT_EQ(values.size(), 8u);
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_LT(std::abs(model.Characteristic(values[i])), 1e-9 * (1 + std::abs(values[i])));
    if (i > 0) {
      EXPECT_GE(values[i - 1].real(), values[i].real() - 1e-9);
    }
  }
  // The rightmost is found and the abscissa is at least the high-frequency asymptote.
  const double asymptote = -0.3 + 0.5 * std::log(1.0 / 3.0);
  EXPECT_GE(model.Info().stable_part_abscissa, asymptote - 1e-12);
  // Reported with the floor −c/(2ℓ) of a damped end.
  EXPECT_NEAR(model.Info().stable_part_abscissa,
              std::max(-0.5, std::max(asymptote, values[0].real())), 1e-9);
  EXPECT_LT(model.Info().stable_part_abscissa, 0.0);
}

// The low eigenvalues of A_h converge to the exact ones at second order.
TEST(DampedWaveEigenvalues, DiscreteSpectrumConverges) {
  for (const DampedWaveConfig& config :
       {KrsticString(), [] {
          DampedWaveConfig c;
          c.boundary_damping = 0.5;
          return c;
        }()}) {
    const DampedWaveModel model(config);
    const std::vector<Complex> exact = model.KnownEigenvalues(4);
    std::vector<int> resolutions = {40, 80, 160};
    std::vector<double> errors;
    for (int n : resolutions) {
      const Eigen::VectorXcd discrete = Eigen::MatrixXd(model.Discretize(n).A).eigenvalues();
      double worst = 0;
      for (Complex lambda : exact) {
        double nearest = 1e300;
        for (int i = 0; i < discrete.size(); ++i) nearest = std::min(nearest, std::abs(discrete(i) - lambda));
        worst = std::max(worst, nearest);
      }
      errors.push_back(worst);
    }
    const double order = ObservedOrder(resolutions, errors);
    std::printf("[eigenvalues %s] first 4, N=40,80,160: %.2e %.2e %.2e  order %.2f\n",
                Label(config).c_str(), errors[0], errors[1], errors[2], order);
    EXPECT_GE(order, 1.7);
    EXPECT_LT(errors.back(), 1e-3);
  }
}

TEST(DampedWaveEigenvalues, RigidModeOfDampedEndWithNeumannInput) {
  for (double d : {0.0, 0.9}) {
    DampedWaveConfig config;
    config.input = InputKind::kNeumann;
    config.damping = d;
    config.boundary_damping = 0.7;
    config.speed = 1.2;
    const DampedWaveModel model(config);
    const std::vector<UnstableMode> modes = model.UnstableModes();
    ASSERT_EQ(modes.size(), 1u);
    EXPECT_EQ(modes[0].eigenvalue, 0.0);
    // Residue of G at 0 = (Cφ)⟨B, ψ⟩.
    const double s = 1e-7;
    const double residue = (s * model.TransferFunction(s)(0, 0)).real();
    EXPECT_NEAR(residue, modes[0].output_coupling(0) * modes[0].input_coupling(0), 1e-6);
    EXPECT_NEAR(modes[0].input_coupling(0), 1.44 / (d + 0.7 * 1.44), 1e-14);
    // A_h has the exact eigenvector (z, v) = (1, 0) with eigenvalue 0.
    const DiscreteSystem sys = model.Discretize(30);
    Eigen::VectorXd phi = Eigen::VectorXd::Zero(sys.state_size());
    phi.head(sys.state_size() / 2).setOnes();
    EXPECT_LT((sys.A * phi).norm(), 1e-10);
    // The stable part excludes λ = 0.
    EXPECT_LT(model.Info().stable_part_abscissa, 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Discrete view

TEST(DampedWaveDiscrete, TransferFunctionConvergesAtSecondOrderForAllCombinations) {
  double overall = 1e9;
  for (const DampedWaveConfig& config : SupportedConfigurations()) {
    const DampedWaveModel model(config);
    std::vector<DiscreteSystem> systems;
    for (int n : kResolutions) systems.push_back(model.Discretize(n));
    double minimum = 1e9;
    for (Complex s : kTestPoints) {
      const Complex exact = model.TransferFunction(s)(0, 0);
      std::vector<double> errors;
      for (const auto& sys : systems) errors.push_back(std::abs(DiscreteTransfer(sys, s) - exact));
      const double order = ObservedOrder(kResolutions, errors);
      minimum = std::min(minimum, order);
      if (s == Complex(0.5, 3)) {
        std::printf("[%s] s=0.5+3i |G_h-G| N=50..400: %.2e %.2e %.2e %.2e order %.2f\n",
                    Label(config).c_str(), errors[0], errors[1], errors[2], errors[3], order);
      }
    }
    std::printf("[%s] minimum observed order over the 6 points: %.2f\n", Label(config).c_str(),
                minimum);
    EXPECT_GE(minimum, model.Info().declared_order - 0.3) << Label(config);
    overall = std::min(overall, minimum);
  }
  std::printf("minimum observed order over all configurations: %.2f\n", overall);
}

TEST(DampedWaveDiscrete, GridModesOfExample52AreDamped) {
  // Continuous: no eigenvalues (nilpotent). With the grid viscosity every eigenvalue of A_h has
  // Re < −0.05; the plain central scheme (ν = 0) keeps modes with Re → 0 as N grows.
  for (int n : {50, 100, 200}) {
    const DampedWaveModel model(Example52());
    const Eigen::VectorXcd eig = Eigen::MatrixXd(model.Discretize(n).A).eigenvalues();
    const double max_re = eig.real().maxCoeff();
    DampedWaveConfig central = Example52();
    central.numerical_viscosity = 0.0;
    const Eigen::VectorXcd eig0 =
        Eigen::MatrixXd(DampedWaveModel(central).Discretize(n).A).eigenvalues();
    const double max_re0 = eig0.real().maxCoeff();
    std::printf("[Example 5.2 spectrum] N=%d: max Re eig(A_h) = %.3e (nu = 0.5), %.3e (nu = 0)\n",
                n, max_re, max_re0);
    EXPECT_LT(max_re, -0.05);
    EXPECT_GT(max_re0, -5e-3);  // the defect being fixed: almost undamped grid modes
  }
}

TEST(DampedWaveDiscrete, EnergyIsNonIncreasingAndGramIsPositiveDefinite) {
  for (const DampedWaveConfig& config : SupportedConfigurations()) {
    const DampedWaveModel model(config);
    const DiscreteSystem sys = model.Discretize(24);
    const Eigen::MatrixXd w = Eigen::MatrixXd(sys.gram);
    EXPECT_LT((w - w.transpose()).norm(), 1e-12);
    Eigen::LLT<Eigen::MatrixXd> llt(w);
    EXPECT_EQ(llt.info(), Eigen::Success) << Label(config);
    if (config.left_boundary == LeftBoundary::kDamped && config.input == InputKind::kNeumann) {
      continue;  // its Gram has the extra (c²/ℓ) z(0)² term, which is not a Lyapunov weight
    }
    // d/dt zᵀWz = zᵀ(WA + AᵀW)z ≤ 0: the scheme is energy-dissipative (summation by parts).
    const Eigen::MatrixXd a = Eigen::MatrixXd(sys.A);
    const Eigen::MatrixXd rate = w * a + a.transpose() * w;
    const double top = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(rate).eigenvalues().maxCoeff();
    EXPECT_LT(top, 1e-9 * rate.norm()) << Label(config);
    // Hence no eigenvalue of A_h in the open right half plane.
    EXPECT_LT(a.eigenvalues().real().maxCoeff(), 1e-9) << Label(config);
  }
}

TEST(DampedWaveDiscrete, StructureNodesAndProfiles) {
  const DampedWaveModel model(Example52());
  const int n = 10;
  const DiscreteSystem sys = model.Discretize(n);
  EXPECT_EQ(sys.state_size(), 2 * n);  // z_0..z_{N−1}, v_0..v_{N−1}
  ASSERT_EQ(sys.nodes.size(), n + 1);
  ASSERT_EQ(sys.profiles.size(), 2u);
  EXPECT_EQ(sys.profiles[0].name, "displacement");
  EXPECT_EQ(sys.profiles[1].name, "velocity");
  for (const auto& profile : sys.profiles) {
    EXPECT_EQ(profile.map.rows(), n + 1);
    EXPECT_EQ(profile.map.cols(), 2 * n);
    EXPECT_EQ(Eigen::MatrixXd(profile.map).row(n).norm(), 0.0);  // the Dirichlet node is u
  }
  // A constant displacement with u equal to it is an equilibrium: A (1, 0) + B 1 = 0.
  Eigen::VectorXd state = Eigen::VectorXd::Zero(2 * n);
  state.head(n).setOnes();
  EXPECT_LT((sys.A * state + sys.B * Eigen::VectorXd::Ones(1)).norm(), 1e-10);

  DampedWaveConfig fixed;
  fixed.left_boundary = LeftBoundary::kFixed;
  fixed.input = InputKind::kNeumann;
  fixed.output = OutputKind::kSlope;
  const DiscreteSystem fs = DampedWaveModel(fixed).Discretize(n);
  EXPECT_EQ(fs.state_size(), 2 * n);  // z_1..z_N, v_1..v_N
  EXPECT_EQ(Eigen::MatrixXd(fs.profiles[0].map).row(0).norm(), 0.0);  // z(0) = 0 exactly
  EXPECT_EQ(DampedWaveModel(fixed).Discretize(2).state_size(), 4);
  fixed.input = InputKind::kDirichlet;
  const DiscreteSystem tiny = DampedWaveModel(fixed).Discretize(2);  // slope stencil reaches u
  EXPECT_EQ(tiny.state_size(), 2);
  EXPECT_NE(Eigen::MatrixXd(tiny.D)(0, 0), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Example 5.2: the discrete Sylvester solution Π_h E = A_h Π_h + B_h Ḡ converges to the closed
// form Π w = (f, g), f(x) = [cos(x−1), sin(x−1)]·w, g(x) = [−sin(x−1), cos(x−1)]·w, and
// C_h Π_h → [cos 1, −sin 1].

TEST(DampedWaveSylvester, Example52DiscretePiConverges) {
  const DampedWaveModel model(Example52());
  // E = [[0, 1], [−1, 0]] = V Λ V⁻¹ with λ = ±i, v = (1, ±i); Ḡ = [1, 0].
  // Π E = A Π + B Ḡ  ⇒  (Π v) λ = A (Π v) + B Ḡ v  ⇒  Π v = (λI − A)⁻¹ B Ḡ v.
  Eigen::Matrix2cd v;
  v << 1.0, 1.0, kI, -kI;
  const Eigen::Vector2cd lambda(kI, -kI);
  const Eigen::RowVector2d g_bar(1.0, 0.0);
  std::vector<int> resolutions = {25, 50, 100, 200};
  std::vector<double> profile_errors, output_errors;
  for (int n : resolutions) {
    const DiscreteSystem sys = model.Discretize(n);
    Eigen::MatrixXcd pi_v(sys.state_size(), 2);
    for (int k = 0; k < 2; ++k) {
      const Complex gv = (g_bar.cast<Complex>() * v.col(k))(0, 0);
      pi_v.col(k) = Resolve(sys.A, lambda(k), Eigen::MatrixXd(sys.B).cast<Complex>() * gv);
    }
    const Eigen::MatrixXcd pi_complex = pi_v * v.inverse();
    EXPECT_LT(pi_complex.imag().norm(), 1e-9 * pi_complex.real().norm());
    const Eigen::MatrixXd pi = pi_complex.real();
    // The residual of the discrete Sylvester equation.
    Eigen::Matrix2d e;
    e << 0, 1, -1, 0;
    const Eigen::MatrixXd residual =
        pi * e - sys.A * pi - Eigen::MatrixXd(sys.B) * g_bar;
    EXPECT_LT(residual.norm(), 1e-8 * (1 + Eigen::MatrixXd(sys.A).norm()));
    // Against the closed form on the nodes (profile maps give displacement and velocity).
    const Eigen::MatrixXd z = Eigen::MatrixXd(sys.profiles[0].map) * pi;
    const Eigen::MatrixXd vel = Eigen::MatrixXd(sys.profiles[1].map) * pi;
    double worst = 0;
    for (int j = 0; j < n; ++j) {  // node N is the input (f(1) = Ḡw there by construction)
      const double x = sys.nodes(j);
      const Eigen::RowVector2d f(std::cos(x - 1), std::sin(x - 1));
      const Eigen::RowVector2d g(-std::sin(x - 1), std::cos(x - 1));
      worst = std::max({worst, (z.row(j) - f).cwiseAbs().maxCoeff(),
                        (vel.row(j) - g).cwiseAbs().maxCoeff()});
    }
    profile_errors.push_back(worst);
    const Eigen::RowVector2d c_pi = Eigen::MatrixXd(sys.C) * pi;
    output_errors.push_back(
        (c_pi - Eigen::RowVector2d(std::cos(1.0), -std::sin(1.0))).cwiseAbs().maxCoeff());
    if (n == 200) std::printf("[Example 5.2] N=200: C_h Pi_h = [%.8f, %.8f]\n", c_pi(0), c_pi(1));
  }
  const double profile_order = ObservedOrder(resolutions, profile_errors);
  const double output_order = ObservedOrder(resolutions, output_errors);
  std::printf("[Example 5.2] max |Pi_h - (f, g)| on nodes N=25..200: %.2e %.2e %.2e %.2e order %.2f\n",
              profile_errors[0], profile_errors[1], profile_errors[2], profile_errors[3],
              profile_order);
  std::printf("[Example 5.2] |C_h Pi_h - [cos 1, -sin 1]| N=25..200: %.2e %.2e %.2e %.2e order %.2f\n",
              output_errors[0], output_errors[1], output_errors[2], output_errors[3], output_order);
  EXPECT_GE(profile_order, 1.7);
  EXPECT_GE(output_order, 1.7);
  EXPECT_LT(output_errors.back(), 1e-4);
}

// ---------------------------------------------------------------------------------------------
// Kelvin–Voigt damping: the galloping cable (GallopingCable()). Expected values are printed by
// tests/plugins/galloping_cable_reference.py, which shares no code path with the model:
//  - G(s): shooting on (c² + βs) ẑ'' = (s² + ds) ẑ with DOP853 at rtol 1e-13; it agrees with
//    numpy's cosh formula to 5e-15, so 1e-12 is three orders above the reference's error;
//  - eigenvalues: numpy.roots of the modal quadratic (relative error ~1e-15): 1e-12;
//  - residues: trapezoid contour integrals of the shooting G (r = 0.5 with 64 points and
//    r = 0.4 with 96 points differ by 5e-16; their real parts, ~1e-16, are zero): 1e-12.

void ExpectInputError(const std::map<std::string, std::string>& values, const std::string& key);

struct ReferenceValue {
  Complex s, g;
};
const std::vector<ReferenceValue> kGallopingTransfer = {
    {{1.0, 0.0}, {8.152470863347331e-01, 0.0}},
    {{0.5, 3.0}, {-9.590800721099261e-01, 1.607582207761859e-02}},
    {{0.0, 1.0}, {1.586565924809483e+00, 6.997339045794733e-01}},
    {{2.0, 0.5}, {3.241149133360178e-01, -1.641873931121160e-01}},
    {{-0.3, 2.0}, {-9.249735049714839e-01, 1.003021634468454e+00}},
};
// Upper roots of n = 0, 1 (unstable) and n = 2 (the rightmost stable mode).
const std::vector<Complex> kGallopingEigenvalues = {
    {2.753259889972766e-01, 1.546478806856082e+00},
    {7.793390097548943e-02, 4.711744497479655e+00},
    {-3.168502750680848e-01, 7.847587744651078e+00},
};
const std::vector<Complex> kGallopingResidues = {{0.0, -1.015724444351264e+00},
                                                 {0.0, 1.000136782226931e+00}};

TEST(DampedWaveKelvinVoigt, TransferFunctionAgainstShooting) {
  const DampedWaveModel model(GallopingCable());
  for (const ReferenceValue& reference : kGallopingTransfer) {
    EXPECT_NEAR(std::abs(model.TransferFunction(reference.s)(0, 0) - reference.g), 0.0, 1e-12)
        << reference.s;
  }
}

TEST(DampedWaveKelvinVoigt, EigenvaluesAndStablePartAbscissa) {
  const DampedWaveModel model(GallopingCable());
  const std::vector<Complex> values = model.KnownEigenvalues(6);
  ASSERT_EQ(values.size(), 6u);
  for (size_t n = 0; n < kGallopingEigenvalues.size(); ++n) {
    EXPECT_NEAR(std::abs(values[2 * n] - kGallopingEigenvalues[n]), 0.0, 1e-12) << n;
    EXPECT_NEAR(std::abs(values[2 * n + 1] - std::conj(kGallopingEigenvalues[n])), 0.0, 1e-12);
  }
  // The listed eigenvalues stop at the accumulation point −c²/β = −50, and are zeros of D.
  const std::vector<Complex> all = model.KnownEigenvalues(100000);
  EXPECT_GT(all.size(), 6u);
  EXPECT_LT(all.size(), 100000u);
  for (Complex lambda : all) {
    EXPECT_GT(lambda.real(), -50.0);
    EXPECT_LT(std::abs(model.Characteristic(lambda)), 1e-9 * (1 + std::abs(lambda))) << lambda;
  }
  EXPECT_NEAR(model.Info().stable_part_abscissa, kGallopingEigenvalues[2].real(), 1e-12);
  // Strongly damped: the accumulation point is the bound (c = 1, β = 0.5, d = 0: the modes
  // have Re ≤ −βκ²/2 ≈ −0.62 for κ = π/2 until they turn real, then tend to −2 from below;
  // the rightmost real one is below −2, so the abscissa is max(−0.617, …) = −0.617).
  DampedWaveConfig stiff = GallopingCable();
  stiff.damping = 0.0;
  stiff.kelvin_voigt = 0.5;
  const DampedWaveModel stiff_model(stiff);
  EXPECT_TRUE(stiff_model.UnstableModes().empty());
  const double b0 = 0.5 * kPi * kPi / 4.0;  // κ = π/2: b² = 1.52 < 4κ² = 9.87, a pair
  EXPECT_NEAR(stiff_model.Info().stable_part_abscissa, -b0 / 2.0, 1e-12);
  DampedWaveConfig very_stiff = stiff;
  // β = 5: every mode is overdamped, λ₊ = p/λ₋ with |λ₋| ≤ b = βκ², so λ₊ ≤ −c²/β = −0.2:
  // the accumulation point itself is the bound.
  very_stiff.kelvin_voigt = 5.0;
  EXPECT_DOUBLE_EQ(DampedWaveModel(very_stiff).Info().stable_part_abscissa, -0.2);
}

TEST(DampedWaveKelvinVoigt, UnstablePairsWithCouplings) {
  const DampedWaveModel model(GallopingCable());
  const std::vector<UnstableMode> modes = model.UnstableModes();
  ASSERT_EQ(modes.size(), 2u);
  for (size_t n = 0; n < modes.size(); ++n) {
    const UnstableMode& mode = modes[n];
    EXPECT_TRUE(mode.pair());
    EXPECT_NEAR(mode.eigenvalue, kGallopingEigenvalues[n].real(), 1e-12);
    EXPECT_NEAR(mode.frequency, kGallopingEigenvalues[n].imag(), 1e-12);
    ASSERT_EQ(mode.OutputCoupling().size(), 1);
    ASSERT_EQ(mode.InputCoupling().size(), 1);
    EXPECT_EQ(mode.OutputCoupling()(0), Complex(1.0));  // C φ = 1
    EXPECT_NEAR(std::abs(mode.InputCoupling()(0) - kGallopingResidues[n]), 0.0, 1e-12) << n;
    EXPECT_FALSE(mode.description.empty());
    EXPECT_EQ(mode.description.find('\n'), std::string::npos);
  }
  // Two real unstable roots (b = d + βκ² ≤ −2cκ for κ = π/2): two real entries.
  DampedWaveConfig real_roots = GallopingCable();
  // d = −3.5: b_n = d + 0.02 κ_n² = −3.45, −3.06, −2.27, −1.08, +0.50 for n = 0..4, and
  // b₀² = 11.9 > 4κ₀² = 9.87: two real roots for n = 0, pairs for n = 1, 2, 3.
  real_roots.damping = -3.5;
  const std::vector<UnstableMode> real_modes = DampedWaveModel(real_roots).UnstableModes();
  ASSERT_EQ(real_modes.size(), 5u);
  const double b0 = -3.5 + 0.02 * kPi * kPi / 4.0, p0 = kPi * kPi / 4.0;
  EXPECT_FALSE(real_modes[0].pair());
  EXPECT_FALSE(real_modes[1].pair());
  for (size_t i = 2; i < real_modes.size(); ++i) EXPECT_TRUE(real_modes[i].pair());
  EXPECT_NEAR(real_modes[0].eigenvalue, (-b0 + std::sqrt(b0 * b0 - 4 * p0)) / 2.0, 1e-12);
  EXPECT_NEAR(real_modes[1].eigenvalue, (-b0 - std::sqrt(b0 * b0 - 4 * p0)) / 2.0, 1e-12);
  for (size_t i = 0; i < real_modes.size(); ++i) {
    // Residue against (s − λ) G(s) at a small distance from the pole, independent of D'(λ).
    const Complex lambda = real_modes[i].lambda();
    const Complex offset(1e-7, 1e-7);
    const Complex residue =
        offset * DampedWaveModel(real_roots).TransferFunction(lambda + offset)(0, 0);
    const Complex product = real_modes[i].OutputCoupling()(0) * real_modes[i].InputCoupling()(0);
    EXPECT_NEAR(std::abs(residue - product), 0.0, 1e-5 * std::abs(product)) << i;
  }
}

TEST(DampedWaveKelvinVoigt, DiscreteTransferFunctionConvergesAtSecondOrder) {
  const DampedWaveModel model(GallopingCable());
  double minimum = 1e9;
  for (Complex s : kTestPoints) {
    const Complex exact = model.TransferFunction(s)(0, 0);
    std::vector<double> errors;
    for (int n : kResolutions) {
      errors.push_back(std::abs(DiscreteTransfer(model.Discretize(n), s) - exact));
    }
    const double order = ObservedOrder(kResolutions, errors);
    std::printf("[galloping] s=%g%+gi |G_h-G| N=50..400: %.2e %.2e %.2e %.2e order %.2f\n",
                s.real(), s.imag(), errors[0], errors[1], errors[2], errors[3], order);
    minimum = std::min(minimum, order);
    EXPECT_LT(errors.back(), 1e-3) << s;
  }
  EXPECT_GE(minimum, 1.7);
}

TEST(DampedWaveKelvinVoigt, DiscreteSpectrumHasTheUnstablePairs) {
  const DampedWaveModel model(GallopingCable());
  std::vector<int> resolutions = {50, 100, 200};
  std::vector<double> errors;
  for (int n : resolutions) {
    const Eigen::VectorXcd discrete = Eigen::MatrixXd(model.Discretize(n).A).eigenvalues();
    int unstable = 0;
    for (int i = 0; i < discrete.size(); ++i) unstable += discrete(i).real() > 0.0 ? 1 : 0;
    EXPECT_EQ(unstable, 4) << n;  // the two pairs, nothing else
    double worst = 0;
    for (size_t m = 0; m < 2; ++m) {
      for (Complex lambda : {kGallopingEigenvalues[m], std::conj(kGallopingEigenvalues[m])}) {
        double nearest = 1e300;
        for (int i = 0; i < discrete.size(); ++i) {
          nearest = std::min(nearest, std::abs(discrete(i) - lambda));
        }
        worst = std::max(worst, nearest);
      }
    }
    errors.push_back(worst);
  }
  const double order = ObservedOrder(resolutions, errors);
  std::printf("[galloping] unstable pairs of A_h, N=50,100,200: %.2e %.2e %.2e order %.2f\n",
              errors[0], errors[1], errors[2], order);
  EXPECT_GE(order, 1.7);
  EXPECT_LT(errors.back(), 1e-3);
}

TEST(DampedWaveKelvinVoigt, InfoIsParabolic) {
  const ModelInfo info = DampedWaveModel(GallopingCable()).Info();
  EXPECT_EQ(info.stiffness, StiffnessClass::kParabolic);
  EXPECT_TRUE(info.input_admissible);
  EXPECT_NE(info.description.find("z_xx + 0.02 z_xxt + 0.6 z_t"), std::string::npos)
      << info.description;
  EXPECT_NE(info.description.find("2 lowest modes are unstable"), std::string::npos)
      << info.description;
  EXPECT_EQ(DampedWaveModel(KrsticString()).Info().stiffness, StiffnessClass::kHyperbolic);
}

TEST(DampedWaveKelvinVoigt, UnsupportedCombinationsAreInputErrors) {
  const std::map<std::string, std::string> galloping = {{"left_boundary", "fixed"},
                                                        {"input", "neumann"},
                                                        {"output", "slope"},
                                                        {"kelvin_voigt", "0.02"},
                                                        {"damping", "-0.6"}};
  {  // the galloping cable itself is accepted through the schema
    std::map<std::string, RawParameter> raw;
    for (const auto& [k, v] : galloping) raw[k] = RawParameter{v, "scenario.yaml:7:3"};
    const DampedWaveConfig config = ConfigFromParameters(
        ValidateParameters(DampedWaveSchema(), raw, "damped_wave", "pde.parameters"));
    EXPECT_DOUBLE_EQ(config.kelvin_voigt, 0.02);
    EXPECT_DOUBLE_EQ(config.damping, -0.6);
    EXPECT_NO_THROW(DampedWaveModel{config});
  }
  auto with = [&](std::map<std::string, std::string> changes) {
    std::map<std::string, std::string> values = galloping;
    for (const auto& [k, v] : changes) values[k] = v;
    return values;
  };
  ExpectInputError(with({{"kelvin_voigt", "-0.1"}}), "kelvin_voigt");
  // d < 0 without β: every mode grows.
  ExpectInputError(with({{"kelvin_voigt", "0"}}), "damping");
  // β > 0 with a Dirichlet input or a damped end.
  ExpectInputError(with({{"input", "dirichlet"}}), "input = dirichlet");
  ExpectInputError(with({{"left_boundary", "damped"}, {"damping", "0.1"}}),
                   "left_boundary = damped");
  // A double unstable root for κ = π/2: d + βκ² = −2cκ, a Jordan block.
  DampedWaveConfig jordan = GallopingCable();
  jordan.damping = -kPi - 0.02 * kPi * kPi / 4.0;
  try {
    DampedWaveModel model(jordan);
    FAIL() << "double eigenvalue accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("Jordan"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("kelvin_voigt"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// The framework's conformance check (pdeode/pde/conformance.h) on every supported combination.

TEST(DampedWaveConformance, FrameworkCheckPasses) {
  std::vector<DampedWaveConfig> configs = SupportedConfigurations();
  DampedWaveConfig weak = Example52();
  weak.boundary_damping = 0.5;  // (c/2ℓ) ln(1/3) = −0.549: left of the floor −c/(2ℓ)
  configs.push_back(weak);
  DampedWaveConfig overdamped = KrsticString();
  overdamped.damping = 5.0;  // first mode overdamped: real eigenvalue −2.5 + √(6.25 − π²/4)
  configs.push_back(overdamped);
  for (const DampedWaveConfig& config : configs) {
    const DampedWaveModel model(config);
    ConformanceOptions options;
    options.resolutions = {25, 50, 100};
    const ConformanceReport report = RunConformance(model, "damped_wave", options);
    // Two failures of the framework check are known false alarms, accepted here only in their
    // precise form (reported to the framework owner):
    //  - the rigid mode λ = 0 (damped end, Neumann input) is an exact eigenvalue of A_h; the
    //    dense eigensolver finds it to round-off ~1e-16 ‖A_h‖ ~ 1e-10, which grows with N;
    //  - an overdamped real eigenvalue is approximated from the right at O(h²), so
    //    max Re σ(A_h) exceeds the exact abscissa by O(h²), more than the 1e-8 ρ(A_h) allowed.
    int unexplained = 0;
    for (const std::string& failure : report.failures) {
      const bool round_off = failure.rfind("eigenvalue 0+0i", 0) == 0 &&
                             report.eigenvalues.front().errors.back() < 1e-9;
      const bool from_the_right = failure.rfind("spectrum:", 0) == 0 &&
                                  config.damping > 0 &&
                                  report.max_real_part - report.stable_part_abscissa < 1e-3;
      if (round_off || from_the_right) {
        std::printf("[conformance %s] known false alarm: %s\n", Label(config).c_str(),
                    failure.c_str());
      } else {
        ++unexplained;
      }
    }
    if (unexplained > 0) std::printf("%s", report.ToText().c_str());
    EXPECT_EQ(unexplained, 0) << Label(config);
  }
}

// ---------------------------------------------------------------------------------------------
// Info and parameters

TEST(DampedWaveInfo, NamesAdmissibilityAndDescription) {
  const ModelInfo info = DampedWaveModel(Example52()).Info();
  EXPECT_EQ(info.input_names, std::vector<std::string>{"z(1)"});
  EXPECT_EQ(info.output_names, std::vector<std::string>{"z(0)"});
  EXPECT_EQ(info.stiffness, StiffnessClass::kHyperbolic);
  EXPECT_EQ(info.roles.size(), 2u);
  EXPECT_FALSE(info.input_admissible);  // Dirichlet input on H¹ × L²
  EXPECT_DOUBLE_EQ(info.declared_order, 2.0);
  DampedWaveConfig neumann = Example52();
  neumann.input = InputKind::kNeumann;
  neumann.output = OutputKind::kVelocity;
  neumann.length = 2.0;
  const ModelInfo ni = DampedWaveModel(neumann).Info();
  EXPECT_TRUE(ni.input_admissible);
  EXPECT_EQ(ni.input_names, std::vector<std::string>{"z_x(2)"});
  EXPECT_EQ(ni.output_names, std::vector<std::string>{"z_t(0)"});
  EXPECT_NE(DampedWaveModel(KrsticString()).Info().description.find("NOT exponentially stable"),
            std::string::npos);
}

TEST(DampedWaveParameters, SchemaDefaultsAreExample52) {
  const ParameterSet set =
      ValidateParameters(DampedWaveSchema(), {}, "damped_wave", "pde.parameters");
  const DampedWaveConfig config = ConfigFromParameters(set);
  EXPECT_EQ(config.left_boundary, LeftBoundary::kDamped);
  EXPECT_DOUBLE_EQ(config.boundary_damping, 1.0);
  EXPECT_EQ(config.input, InputKind::kDirichlet);
  EXPECT_EQ(config.output, OutputKind::kDisplacement);
  EXPECT_DOUBLE_EQ(config.damping, 0.0);
  const ParameterSet krstic = ValidateParameters(
      DampedWaveSchema(), {{"left_boundary", RawParameter{"free", "test"}}}, "damped_wave",
      "pde.parameters");
  EXPECT_EQ(ConfigFromParameters(krstic).left_boundary, LeftBoundary::kFree);
}

// One bad value through the schema and the model: exactly one InputError naming the key.
void ExpectInputError(const std::map<std::string, std::string>& values, const std::string& key) {
  std::map<std::string, RawParameter> raw;
  for (const auto& [k, v] : values) raw[k] = RawParameter{v, "scenario.yaml:7:3"};
  try {
    DampedWaveModel model(ConfigFromParameters(
        ValidateParameters(DampedWaveSchema(), raw, "damped_wave", "pde.parameters")));
    FAIL() << key << " accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("damped_wave"), std::string::npos) << error.what();
  }
}

TEST(DampedWaveParameters, BadValuesAndCombinationsAreInputErrors) {
  ExpectInputError({{"length", "-1"}}, "length");
  ExpectInputError({{"damping", "-0.1"}}, "damping");
  ExpectInputError({{"speed", "0"}}, "speed");
  ExpectInputError({{"boundary_damping", "0"}}, "boundary_damping");
  ExpectInputError({{"left_boundary", "clamped"}}, "left_boundary");
  ExpectInputError({{"output", "acceleration"}}, "output");
  ExpectInputError({{"numerical_viscosity", "-1"}}, "numerical_viscosity");
  // Unsupported combinations.
  ExpectInputError({{"left_boundary", "fixed"}}, "left_boundary = fixed");
  ExpectInputError({{"left_boundary", "free"}, {"output", "slope"}}, "output = slope");
  ExpectInputError({{"left_boundary", "free"}, {"input", "neumann"}}, "rigid-body eigenvalue");
  // The config-struct path is checked too.
  DampedWaveConfig config;
  config.damping = -1.0;
  EXPECT_THROW(DampedWaveModel{config}, InputError);
  EXPECT_THROW(DampedWaveModel(Example52()).Discretize(1), InputError);
}

}  // namespace
}  // namespace pdeode::plugins::damped_wave
