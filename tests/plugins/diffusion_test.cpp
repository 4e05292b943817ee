// Tests of the diffusion model: closed forms against values computed here independently, the
// shooting solve against closed forms and a Liouville (Euler) case, G_h(s) → G(s) with measured
// orders for every boundary/input/output combination, σ(A_h) → known eigenvalues, unstable
// modes and residues, and bad parameters.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>

#include <cmath>
#include <algorithm>
#include <complex>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "diffusion/diffusion_model.h"
#include "pdeode/core/error.h"

namespace pdeode::plugins::diffusion {
namespace {

using ComplexSparse = Eigen::SparseMatrix<Complex>;

const double kPi = std::acos(-1.0);
const std::vector<Complex> kTestPoints = {{0, 1}, {0, -1}, {0.3, 2}, {5, 0}, {-3, 1}};
const std::vector<int> kResolutions = {50, 100, 200, 400};

// G_h(s) = C_h (sI − A_h)^{-1} B_h + D_h by a sparse LU of sI − A_h.
Complex DiscreteTransfer(const DiscreteSystem& sys, Complex s) {
  const int n = sys.state_size();
  ComplexSparse shifted = -sys.A.cast<Complex>();
  for (int i = 0; i < n; ++i) shifted.coeffRef(i, i) += s;
  shifted.makeCompressed();
  Eigen::SparseLU<ComplexSparse> lu;
  lu.compute(shifted);
  EXPECT_EQ(lu.info(), Eigen::Success);
  const Eigen::VectorXcd rhs = Eigen::MatrixXd(sys.B).cast<Complex>().col(0);
  const Eigen::VectorXcd x = lu.solve(rhs);
  return (Eigen::MatrixXd(sys.C).cast<Complex>() * x)(0) + Eigen::MatrixXd(sys.D)(0, 0);
}

// Least-squares slope of −log(error) against log(N).
double ObservedOrder(const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int m = static_cast<int>(errors.size());
  for (int i = 0; i < m; ++i) {
    const double x = std::log(static_cast<double>(kResolutions[i]));
    const double y = -std::log(errors[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

// The smallest observed order of |G_h(s) − G(s)| over the test points (1e9 when G_h is exact).
double MinimumObservedOrder(const DiffusionModel& model, double* largest_error = nullptr) {
  std::vector<DiscreteSystem> systems;
  for (int n : kResolutions) systems.push_back(model.Discretize(n));
  double minimum = 1e9;
  if (largest_error) *largest_error = 0.0;
  for (Complex s : kTestPoints) {
    std::vector<double> errors;
    const Complex exact = model.TransferFunction(s)(0, 0);
    for (const auto& sys : systems) errors.push_back(std::abs(DiscreteTransfer(sys, s) - exact));
    if (largest_error) *largest_error = std::max(*largest_error, errors.front());
    if (errors.front() < 1e-11 * std::max(1.0, std::abs(exact))) continue;  // exact scheme
    minimum = std::min(minimum, ObservedOrder(errors));
  }
  return minimum;
}

std::map<std::string, RawParameter> Raw(const std::map<std::string, std::string>& values) {
  std::map<std::string, RawParameter> raw;
  for (const auto& [key, text] : values) raw[key] = RawParameter{text, "test"};
  return raw;
}

DiffusionModel FromRaw(const std::map<std::string, std::string>& values) {
  const ParameterSet set =
      ValidateParameters(DiffusionSchema(), Raw(values), "diffusion", "pde.parameters");
  return DiffusionModel(DiffusionConfig::FromParameters(set));
}

std::string Label(const DiffusionConfig& c) {
  const char* bc[] = {"dirichlet", "neumann", "robin"};
  const char* loc[] = {"free_end", "input_end", "point"};
  return std::string("free=") + bc[static_cast<int>(c.free_end_bc)] +
         " alpha=" + std::to_string(c.robin_coefficient) +
         " in=" + (c.input_end == End::kRight ? "right" : "left") + "/" +
         (c.input_type == InputType::kValue ? "value" : "flux") +
         " out=" + (c.output_type == OutputType::kValue ? "value" : "flux") + "@" +
         loc[static_cast<int>(c.output_location)] + " a=" + c.a + " r=" + c.r;
}

// Every combination of free-end condition, input end and type, output type and location, with
// the degenerate outputs (z at a Dirichlet free end, z_x at a Neumann free end) left out.
std::vector<DiffusionConfig> AllConfigurations(double length, const std::string& a,
                                               const std::string& r) {
  std::vector<DiffusionConfig> configs;
  const std::vector<std::pair<BoundaryType, double>> frees = {{BoundaryType::kDirichlet, 0.0},
                                                              {BoundaryType::kNeumann, 0.0},
                                                              {BoundaryType::kRobin, 0.7},
                                                              {BoundaryType::kRobin, -0.4}};
  for (const auto& [free, alpha] : frees) {
    for (End end : {End::kRight, End::kLeft}) {
      for (InputType input : {InputType::kValue, InputType::kFlux}) {
        for (OutputType output : {OutputType::kValue, OutputType::kFlux}) {
          for (OutputLocation location :
               {OutputLocation::kFreeEnd, OutputLocation::kInputEnd, OutputLocation::kPoint}) {
            if (location == OutputLocation::kFreeEnd &&
                ((free == BoundaryType::kDirichlet && output == OutputType::kValue) ||
                 (free == BoundaryType::kNeumann && output == OutputType::kFlux))) {
              continue;
            }
            DiffusionConfig c;
            c.length = length;
            c.a = a;
            c.r = r;
            c.free_end_bc = free;
            c.robin_coefficient = alpha;
            c.input_end = end;
            c.input_type = input;
            c.output_type = output;
            c.output_location = location;
            c.output_point = length / 3.0;  // never a grid node for N = 50..400
            configs.push_back(c);
          }
        }
      }
    }
  }
  return configs;
}

// ---------------------------------------------------------------------------------------------
// Closed forms against independent values
// ---------------------------------------------------------------------------------------------

TEST(DiffusionClosedForm, Example51DefaultsGiveOneOverSqrtSSinhSqrtS) {
  const DiffusionModel model{DiffusionConfig{}};
  ASSERT_TRUE(model.HasConstantCoefficients());
  EXPECT_NEAR(model.TransferFunction(1.0)(0, 0).real(), 1.0 / std::sinh(1.0), 1e-14);
  EXPECT_NEAR(model.TransferFunction(1.0)(0, 0).imag(), 0.0, 1e-14);
  for (Complex s : {Complex(0, 1), Complex(0.3, 2), Complex(-3, 1), Complex(40, -7),
                    Complex(1e-7, 1e-7), Complex(2000, 30)}) {
    const Complex root = std::sqrt(s);
    const Complex expected = 1.0 / (root * std::sinh(root));
    EXPECT_LT(std::abs(model.TransferFunction(s)(0, 0) - expected), 1e-12 * std::abs(expected))
        << "s = " << s;
  }
  const ModelInfo info = model.Info();
  EXPECT_EQ(info.input_names, std::vector<std::string>{"z_x(1)"});
  EXPECT_EQ(info.output_names, std::vector<std::string>{"z(0)"});
  EXPECT_TRUE(info.input_admissible);
  EXPECT_EQ(info.stiffness, StiffnessClass::kParabolic);
  EXPECT_NEAR(info.stable_part_abscissa, -kPi * kPi, 1e-12);
  EXPECT_EQ(info.roles.size(), 2u);
}

TEST(DiffusionClosedForm, SchemaDefaultsAreExample51) {
  const DiffusionModel model = FromRaw({});
  EXPECT_NEAR(std::abs(model.TransferFunction(1.0)(0, 0) - 1.0 / std::sinh(1.0)), 0.0, 1e-14);
}

TEST(DiffusionClosedForm, KrsticHeatActuatorIsOneOverCoshSqrtS) {
  // z_x(0) = 0, z(1) = u, y = z(0).
  const DiffusionModel model = FromRaw({{"input_type", "value"}});
  const Complex i(0, 1);
  const Complex expected = 1.0 / std::cosh(std::sqrt(i));
  EXPECT_LT(std::abs(model.TransferFunction(i)(0, 0) - expected), 1e-14);
  for (Complex s : {Complex(5, 0), Complex(-3, 1), Complex(0, 0)}) {
    EXPECT_LT(std::abs(model.TransferFunction(s)(0, 0) - 1.0 / std::cosh(std::sqrt(s))), 1e-13);
  }
  EXPECT_FALSE(model.Info().input_admissible);
  EXPECT_EQ(model.Info().input_names, std::vector<std::string>{"z(1)"});
  EXPECT_TRUE(model.UnstableModes().empty());
  EXPECT_NEAR(model.Info().stable_part_abscissa, -kPi * kPi / 4.0, 1e-12);
}

TEST(DiffusionClosedForm, SustoKrsticNeumannInterconnectionIsSqrtSOverSinhSqrtS) {
  // z(0) = 0, z(1) = u, y = z_x(0): ẑ = u sinh(√s x)/sinh(√s), so G = √s / sinh √s.
  const DiffusionModel model = FromRaw(
      {{"input_type", "value"}, {"free_end_bc", "dirichlet"}, {"output_type", "flux"}});
  for (Complex s : {Complex(0, 1), Complex(0.3, 2), Complex(5, 0), Complex(-3, 1)}) {
    const Complex root = std::sqrt(s);
    EXPECT_LT(std::abs(model.TransferFunction(s)(0, 0) - root / std::sinh(root)), 1e-13);
  }
  // The s → 0 limit is 1 (series branch).
  EXPECT_NEAR(std::abs(model.TransferFunction(Complex(1e-12, 0))(0, 0) - 1.0), 0.0, 1e-11);
  EXPECT_EQ(model.Info().output_names, std::vector<std::string>{"z_x(0)"});
}

TEST(DiffusionClosedForm, LeftInputRobinAndScaledRod) {
  // Mirror of Krstic's rod with a, r and ℓ: z_x(ℓ) + α z(ℓ) = 0 at the free right end,
  // z(0) = u, y = z(ℓ). With μ = √((s − r)/a), ẑ(ξ) = κ (cosh μξ + α sinh(μξ)/μ), ξ = ℓ − x:
  // G = 1/(cosh μℓ + α sinh(μℓ)/μ).
  DiffusionConfig c;
  c.length = 2.0;
  c.a = "0.5";
  c.r = "0.25";
  c.input_end = End::kLeft;
  c.input_type = InputType::kValue;
  c.free_end_bc = BoundaryType::kRobin;
  c.robin_coefficient = 0.8;
  const DiffusionModel model(c);
  for (Complex s : {Complex(0, 1), Complex(5, 0), Complex(-3, 1)}) {
    const Complex mu = std::sqrt((s - 0.25) / 0.5);
    const Complex expected = 1.0 / (std::cosh(2.0 * mu) + 0.8 * std::sinh(2.0 * mu) / mu);
    EXPECT_LT(std::abs(model.TransferFunction(s)(0, 0) - expected), 1e-13) << s;
  }
  EXPECT_EQ(model.Info().input_names, std::vector<std::string>{"z(0)"});
  EXPECT_EQ(model.Info().output_names, std::vector<std::string>{"z(2)"});
}

TEST(DiffusionClosedForm, LargeSDoesNotOverflow) {
  const DiffusionModel model{DiffusionConfig{}};
  const Complex g = model.TransferFunction(Complex(1e7, 1e6))(0, 0);
  EXPECT_TRUE(std::isfinite(g.real()) && std::isfinite(g.imag()));
  EXPECT_LT(std::abs(g), 1e-300);
  DiffusionConfig c;
  c.output_location = OutputLocation::kInputEnd;  // y = z(1): G ≈ 1/√s for large s
  const DiffusionModel collocated(c);
  const Complex s(1e8, 3e7);
  EXPECT_LT(std::abs(collocated.TransferFunction(s)(0, 0) * std::sqrt(s) - 1.0), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Variable coefficients: the shooting solve
// ---------------------------------------------------------------------------------------------

TEST(DiffusionShooting, MatchesClosedFormsForEveryConfiguration) {
  double worst = 0.0;
  for (const DiffusionConfig& c : AllConfigurations(1.3, "0.7", "0.4")) {
    const DiffusionModel model(c);
    for (Complex s : kTestPoints) {
      const Complex exact = model.ClosedFormTransferFunction(s);
      double estimate = 0.0;
      const Complex shot = model.ShootingTransferFunction(s, &estimate);
      const double error = std::abs(shot - exact) / std::max(1e-3, std::abs(exact));
      worst = std::max(worst, error);
      EXPECT_LT(error, 1e-11) << Label(c) << " s = " << s;
    }
  }
  std::printf("shooting vs closed form, constant coefficients: worst relative error %.2e\n", worst);
}

TEST(DiffusionShooting, ConstantWrittenAsExpressionTakesTheNumericalPath) {
  DiffusionConfig c;
  c.a = "1 + 0*x";
  const DiffusionModel model(c);
  EXPECT_FALSE(model.HasConstantCoefficients());
  for (Complex s : {Complex(1, 0), Complex(0, 1), Complex(-3, 1), Complex(200, 50)}) {
    const Complex root = std::sqrt(s);
    const Complex expected = 1.0 / (root * std::sinh(root));
    EXPECT_LT(std::abs(model.TransferFunction(s)(0, 0) - expected), 1e-11 * std::abs(expected))
        << s;
  }
  // The variable-coefficient eigenvalue path reproduces −n²π² and the unstable mode.
  const std::vector<Complex> eigenvalues = model.KnownEigenvalues(5);
  ASSERT_EQ(eigenvalues.size(), 5u);
  for (int n = 0; n < 5; ++n) EXPECT_NEAR(eigenvalues[n].real(), -n * n * kPi * kPi, 1e-9) << n;
  const std::vector<UnstableMode> modes = model.UnstableModes();
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_NEAR(modes[0].eigenvalue, 0.0, 1e-9);
  EXPECT_NEAR(modes[0].output_coupling(0), 1.0, 1e-9);
  EXPECT_NEAR(modes[0].input_coupling(0), 1.0, 1e-9);
}

// a = (1 + x)², r = 0 on (0, 1), z_x(0) = 0, z_x(1) = u, y = z(0). With t = 1 + x,
// (t² w')' = s w is an Euler equation: w = t^β, β² + β − s = 0. Neumann at t = 1 gives
// w = β₂ t^{β₁} − β₁ t^{β₂}, so G = w(1)/w'(2) = (β₂ − β₁)/(β₁β₂(2^{β₁−1} − 2^{β₂−1})).
Complex EulerTransfer(Complex s) {
  const Complex root = std::sqrt(1.0 + 4.0 * s);
  const Complex b1 = (-1.0 + root) / 2.0, b2 = (-1.0 - root) / 2.0;
  return (b2 - b1) / (b1 * b2 * (std::pow(2.0, b1 - 1.0) - std::pow(2.0, b2 - 1.0)));
}

TEST(DiffusionShooting, EulerEquationCaseMatchesExactSolution) {
  DiffusionConfig c;
  c.a = "(1 + x)^2";
  const DiffusionModel model(c);
  ASSERT_FALSE(model.HasConstantCoefficients());
  for (Complex s : {Complex(0, 1), Complex(0.3, 2), Complex(5, 0), Complex(-3, 1),
                    Complex(100, 300), Complex(-20, 1)}) {
    const Complex exact = EulerTransfer(s);
    EXPECT_LT(std::abs(model.TransferFunction(s)(0, 0) - exact), 1e-10 * std::abs(exact)) << s;
  }
  // The discrete scheme with variable a converges to it at second order.
  double largest = 0.0;
  const double order = MinimumObservedOrder(model, &largest);
  std::printf("Euler case a = (1+x)^2: observed order %.3f\n", order);
  EXPECT_GE(order, 1.8);
}

TEST(DiffusionShooting, VariableAandRAgreeWithRefinedDiscreteModel) {
  // No closed form: compare with Richardson-extrapolated G_h at N = 800, 1600 (error O(h⁴)).
  for (const DiffusionConfig& base :
       {DiffusionConfig{}, [] {
          DiffusionConfig c;
          c.input_type = InputType::kValue;
          c.free_end_bc = BoundaryType::kRobin;
          c.robin_coefficient = 1.5;
          c.input_end = End::kLeft;
          c.output_type = OutputType::kFlux;
          c.output_location = OutputLocation::kPoint;
          c.output_point = 0.4;
          return c;
        }()}) {
    DiffusionConfig c = base;
    c.a = "1 + 0.5*sin(2*x)";
    c.r = "2*x*(1 - x)";
    const DiffusionModel model(c);
    const DiscreteSystem coarse = model.Discretize(800), fine = model.Discretize(1600);
    for (Complex s : {Complex(0, 1), Complex(5, 0), Complex(-3, 1)}) {
      const Complex extrapolated =
          (4.0 * DiscreteTransfer(fine, s) - DiscreteTransfer(coarse, s)) / 3.0;
      const Complex shot = model.TransferFunction(s)(0, 0);
      EXPECT_LT(std::abs(shot - extrapolated), 1e-8 * std::abs(shot)) << Label(c) << " " << s;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Discrete view: convergence orders
// ---------------------------------------------------------------------------------------------

TEST(DiffusionDiscrete, SecondOrderForEveryConfigurationConstantCoefficients) {
  double overall = 1e9;
  for (const DiffusionConfig& c : AllConfigurations(1.5, "0.8", "0.2")) {
    const DiffusionModel model(c);
    const double order = MinimumObservedOrder(model);
    overall = std::min(overall, order);
    EXPECT_GE(order, 1.8) << Label(c);
  }
  std::printf("constant coefficients, all configurations: minimum observed order %.3f\n",
              overall);
}

TEST(DiffusionDiscrete, SecondOrderForEveryConfigurationVariableCoefficients) {
  double overall = 1e9;
  for (const DiffusionConfig& c : AllConfigurations(1.0, "1 + 0.5*x", "0.5*cos(3*x)")) {
    const DiffusionModel model(c);
    const double order = MinimumObservedOrder(model);
    overall = std::min(overall, order);
    EXPECT_GE(order, 1.8) << Label(c);
  }
  std::printf("variable coefficients, all configurations: minimum observed order %.3f\n",
              overall);
}

TEST(DiffusionDiscrete, ShapesGramAndProfiles) {
  DiffusionConfig krstic;
  krstic.input_type = InputType::kValue;  // z_x(0) = 0, z(1) = u: node N eliminated
  const DiscreteSystem sys = DiffusionModel(krstic).Discretize(10);
  EXPECT_EQ(sys.state_size(), 10);
  EXPECT_EQ(sys.nodes.size(), 11);
  EXPECT_DOUBLE_EQ(sys.nodes(10), 1.0);
  ASSERT_EQ(sys.profiles.size(), 1u);
  EXPECT_EQ(sys.profiles[0].name, "z");
  EXPECT_EQ(sys.profiles[0].map.rows(), 11);
  EXPECT_EQ(Eigen::MatrixXd(sys.profiles[0].map).row(10).norm(), 0.0);  // the input node
  EXPECT_DOUBLE_EQ(sys.gram.coeff(0, 0), 0.05);
  EXPECT_DOUBLE_EQ(sys.gram.coeff(5, 5), 0.1);
  EXPECT_EQ(Eigen::MatrixXd(sys.D)(0, 0), 0.0);

  // W A_h is symmetric (constant and variable a).
  for (const char* a : {"1", "1 + x*x"}) {
    DiffusionConfig c;
    c.a = a;
    c.free_end_bc = BoundaryType::kRobin;
    c.robin_coefficient = 0.3;
    const DiscreteSystem s = DiffusionModel(c).Discretize(20);
    const Eigen::MatrixXd wa = Eigen::MatrixXd(s.gram) * Eigen::MatrixXd(s.A);
    EXPECT_LT((wa - wa.transpose()).norm(), 1e-12 * wa.norm()) << a;
  }

  // Dirichlet input and output at the same end: D_h carries the direct term.
  DiffusionConfig collocated = krstic;
  collocated.output_location = OutputLocation::kInputEnd;
  EXPECT_EQ(Eigen::MatrixXd(DiffusionModel(collocated).Discretize(10).D)(0, 0), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Eigenvalues
// ---------------------------------------------------------------------------------------------

std::vector<double> DiscreteEigenvalues(const DiscreteSystem& sys) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(Eigen::MatrixXd(sys.A));
  std::vector<double> values;
  for (int i = 0; i < solver.eigenvalues().size(); ++i) {
    values.push_back(solver.eigenvalues()(i).real());
  }
  std::sort(values.rbegin(), values.rend());
  return values;
}

TEST(DiffusionEigenvalues, ClosedFormsAndSecondOrderConvergence) {
  struct Case {
    BoundaryType free;
    InputType input;
    double shift;  // k_n = (n + shift) π / ℓ
  };
  const double length = 1.5, a = 0.8, r = 0.2;
  for (const Case& test : {Case{BoundaryType::kNeumann, InputType::kFlux, 0.0},
                           Case{BoundaryType::kNeumann, InputType::kValue, 0.5},
                           Case{BoundaryType::kDirichlet, InputType::kFlux, 0.5},
                           Case{BoundaryType::kDirichlet, InputType::kValue, 1.0}}) {
    DiffusionConfig c;
    c.length = length, c.a = "0.8", c.r = "0.2";
    c.free_end_bc = test.free;
    c.input_type = test.input;
    if (test.free == BoundaryType::kDirichlet) c.output_type = OutputType::kFlux;
    const DiffusionModel model(c);
    const std::vector<Complex> known = model.KnownEigenvalues(4);
    ASSERT_EQ(known.size(), 4u);
    for (int n = 0; n < 4; ++n) {
      const double k = (n + test.shift) * kPi / length;
      EXPECT_NEAR(known[n].real(), r - a * k * k, 1e-12);
    }
    // σ(A_h) → σ(A) at second order (first three eigenvalues).
    const std::vector<double> e100 = DiscreteEigenvalues(model.Discretize(100));
    const std::vector<double> e200 = DiscreteEigenvalues(model.Discretize(200));
    for (int n = 0; n < 3; ++n) {
      const double err100 = std::abs(e100[n] - known[n].real());
      const double err200 = std::abs(e200[n] - known[n].real());
      if (err100 < 1e-11) continue;  // λ = r exactly (constant mode)
      EXPECT_GT(std::log2(err100 / err200), 1.8) << n;
    }
  }
}

TEST(DiffusionEigenvalues, RobinRootsSolveTheirCharacteristicEquations) {
  for (double alpha : {0.7, -0.4, -2.5, 1e-6}) {
    for (InputType input : {InputType::kFlux, InputType::kValue}) {
      DiffusionConfig c;
      c.free_end_bc = BoundaryType::kRobin;
      c.robin_coefficient = alpha;
      c.input_type = input;
      const DiffusionModel model(c);
      const std::vector<Complex> known = model.KnownEigenvalues(6);
      ASSERT_EQ(known.size(), 6u);
      for (int n = 0; n < 6; ++n) {
        const double m = known[n].real();  // a = 1, r = 0, ℓ = 1
        // Independent: w = cosh(μ) + α sinh(μ)/μ (value input) or μ sinh μ + α cosh μ (flux).
        const Complex mu = std::sqrt(Complex(m, 0));
        const Complex sinhc = std::abs(mu) < 1e-8 ? Complex(1.0) : std::sinh(mu) / mu;
        const Complex f = input == InputType::kValue
                              ? std::cosh(mu) + alpha * sinhc
                              : m * sinhc + alpha * std::cosh(mu);
        EXPECT_LT(std::abs(f), 1e-9 * (1.0 + std::abs(m))) << alpha << " n = " << n;
        if (n > 0) {
          EXPECT_LT(known[n].real(), known[n - 1].real());
        }
      }
      // Against σ(A_h) at N = 200 (no missing or spurious root).
      const std::vector<double> discrete = DiscreteEigenvalues(model.Discretize(200));
      for (int n = 0; n < 6; ++n) {
        EXPECT_NEAR(discrete[n], known[n].real(), 2e-3 * (1.0 + std::abs(known[n].real())))
            << alpha << " n = " << n;
      }
    }
  }
}

TEST(DiffusionEigenvalues, VariableCoefficientsAgreeWithFineDiscreteSpectrum) {
  DiffusionConfig c;
  c.a = "1 + 0.5*sin(2*x)";
  c.r = "3*x";
  c.free_end_bc = BoundaryType::kRobin;
  c.robin_coefficient = 0.5;
  const DiffusionModel model(c);
  const std::vector<Complex> known = model.KnownEigenvalues(4);
  ASSERT_EQ(known.size(), 4u);
  const std::vector<double> e200 = DiscreteEigenvalues(model.Discretize(200));
  const std::vector<double> e400 = DiscreteEigenvalues(model.Discretize(400));
  for (int n = 0; n < 4; ++n) {
    const double extrapolated = (4.0 * e400[n] - e200[n]) / 3.0;
    EXPECT_NEAR(known[n].real(), extrapolated, 1e-6 * (1.0 + std::abs(extrapolated))) << n;
  }
}

// ---------------------------------------------------------------------------------------------
// Unstable modes
// ---------------------------------------------------------------------------------------------

TEST(DiffusionUnstableModes, Example51HasTheConstantMode) {
  const DiffusionModel model{DiffusionConfig{}};
  const std::vector<UnstableMode> modes = model.UnstableModes();
  ASSERT_EQ(modes.size(), 1u);
  EXPECT_EQ(modes[0].eigenvalue, 0.0);
  ASSERT_EQ(modes[0].output_coupling.size(), 1);
  ASSERT_EQ(modes[0].input_coupling.size(), 1);
  EXPECT_NEAR(modes[0].output_coupling(0), 1.0, 1e-12);
  EXPECT_NEAR(modes[0].input_coupling(0), 1.0, 1e-12);
  // The stable part G(s) − 1/s is analytic at 0: 1/(μ sinh μ) − 1/μ² → −1/6.
  const Complex s(1e-5, 0);
  EXPECT_NEAR((model.TransferFunction(s)(0, 0) - 1.0 / s).real(), -1.0 / 6.0, 1e-5);
}

// Residues: near an eigenvalue λ, (s − λ) G(s) → C φ ⟨B, ψ⟩.
TEST(DiffusionUnstableModes, CouplingsAreTheResiduesOfG) {
  for (const DiffusionConfig& c : AllConfigurations(1.2, "0.6", "7")) {
    const DiffusionModel model(c);
    const std::vector<UnstableMode> modes = model.UnstableModes();
    ASSERT_FALSE(modes.empty()) << Label(c);
    for (const UnstableMode& mode : modes) {
      EXPECT_GE(mode.eigenvalue, 0.0);
      const double eps = 1e-6;
      const Complex s = mode.eigenvalue + Complex(0, eps);
      const Complex residue = Complex(0, eps) * model.TransferFunction(s)(0, 0);
      const double expected = mode.output_coupling(0) * mode.input_coupling(0);
      EXPECT_LT(std::abs(residue - expected), 1e-4 * (1.0 + std::abs(expected)))
          << Label(c) << " lambda = " << mode.eigenvalue;
    }
    EXPECT_LT(model.Info().stable_part_abscissa, 0.0);
  }
  // Variable coefficients (shooting eigenfunctions).
  for (const DiffusionConfig& base : AllConfigurations(1.0, "1 + 0.3*x", "6 + x")) {
    if (base.free_end_bc != BoundaryType::kRobin ||
        base.output_location != OutputLocation::kPoint) {
      continue;
    }
    const DiffusionModel model(base);
    for (const UnstableMode& mode : model.UnstableModes()) {
      const double eps = 1e-6;
      const Complex residue =
          Complex(0, eps) * model.TransferFunction(mode.eigenvalue + Complex(0, eps))(0, 0);
      const double expected = mode.output_coupling(0) * mode.input_coupling(0);
      EXPECT_LT(std::abs(residue - expected), 1e-4 * (1.0 + std::abs(expected))) << Label(base);
    }
  }
}

TEST(DiffusionUnstableModes, ReactionGivesSeveralModes) {
  // Neumann–Neumann, r = 15: λ_n = 15 − n²π², two with λ ≥ 0; φ_1 = √2 cos(πx).
  DiffusionConfig c;
  c.r = "15";
  const DiffusionModel model(c);
  const std::vector<UnstableMode> modes = model.UnstableModes();
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_NEAR(modes[0].eigenvalue, 15.0, 1e-12);
  EXPECT_NEAR(modes[1].eigenvalue, 15.0 - kPi * kPi, 1e-12);
  // C φ_1 = φ_1(0) = √2, ⟨B, ψ_1⟩ = ψ_1(1) = −√2.
  EXPECT_NEAR(modes[1].output_coupling(0), std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(modes[1].input_coupling(0), -std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(model.Info().stable_part_abscissa, 15.0 - 4.0 * kPi * kPi, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Bad parameters: one clear InputError each
// ---------------------------------------------------------------------------------------------

void ExpectInputError(const std::function<void()>& action, const std::string& fragment) {
  try {
    action();
    ADD_FAILURE() << "expected an InputError mentioning '" << fragment << "'";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_NE(message.find("diffusion"), std::string::npos) << message;
  }
}

TEST(DiffusionBadParameters, EachGivesOneClearInputError) {
  ExpectInputError([] { FromRaw({{"length", "-1"}}); }, "length");
  ExpectInputError(
      [] {
        DiffusionConfig c;
        c.length = -1.0;
        DiffusionModel model(c);
      },
      "length");
  ExpectInputError([] { FromRaw({{"free_end_bc", "periodic"}}); }, "free_end_bc");
  ExpectInputError([] { FromRaw({{"a", "1 + * x"}}); }, "pde.parameters.a");
  ExpectInputError(
      [] {
        DiffusionConfig c;
        c.r = "sin(";
        DiffusionModel model(c);
      },
      "pde.parameters.r");
  ExpectInputError([] { FromRaw({{"a", "x - 0.5"}}); }, "must be > 0");
  ExpectInputError([] { FromRaw({{"a", "0"}}); }, "must be > 0");
  ExpectInputError([] { FromRaw({{"robin_coefficient", "2"}}); }, "robin_coefficient");
  ExpectInputError([] { FromRaw({{"output_point", "0.5"}}); }, "output_point");
  ExpectInputError([] { FromRaw({{"output_location", "point"}}); }, "output_point");
  ExpectInputError([] { FromRaw({{"output_location", "point"}, {"output_point", "2"}}); },
                   "output_point");
  ExpectInputError([] { FromRaw({{"output_type", "flux"}}); }, "identically zero");
  ExpectInputError([] { FromRaw({{"free_end_bc", "dirichlet"}}); }, "identically zero");
  ExpectInputError([] { DiffusionModel(DiffusionConfig{}).Discretize(1); }, "resolution");
}

}  // namespace
}  // namespace pdeode::plugins::diffusion
