// Tests of the transport model: closed-form G against independent values, the discrete
// transfer function G_h(s) → G(s) with a measured order, σ(A_h), and bad parameters.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/pde/conformance.h"
#include "plugins/transport/transport_model.h"

namespace pdeode::plugins::transport {
namespace {

using ComplexSparse = Eigen::SparseMatrix<Complex>;

const std::vector<Complex> kTestPoints = {{0, 1}, {0, -1}, {0, 2}, {0.5, 3}, {1, 0}, {-0.5, 1}};
const std::vector<int> kResolutions = {50, 100, 200, 400};

// G_h(s) = C_h (sI − A_h)^{-1} B_h + D_h by a sparse LU of sI − A_h.
Eigen::MatrixXcd DiscreteTransfer(const DiscreteSystem& sys, Complex s) {
  const int n = sys.state_size();
  ComplexSparse shifted = -sys.A.cast<Complex>();
  for (int i = 0; i < n; ++i) shifted.coeffRef(i, i) += s;
  shifted.makeCompressed();
  Eigen::SparseLU<ComplexSparse> lu;
  lu.compute(shifted);
  EXPECT_EQ(lu.info(), Eigen::Success);
  const Eigen::MatrixXcd rhs = Eigen::MatrixXd(sys.B).cast<Complex>();
  const Eigen::MatrixXcd x = lu.solve(rhs);
  return Eigen::MatrixXd(sys.C).cast<Complex>() * x + Eigen::MatrixXd(sys.D).cast<Complex>();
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

// Measures the order of G_h → G at every test point; returns the smallest one.
double MinimumObservedOrder(const TransportModel& model, const char* label) {
  std::vector<DiscreteSystem> systems;
  for (int n : kResolutions) systems.push_back(model.Discretize(n));
  double minimum = 1e9;
  for (Complex s : kTestPoints) {
    std::vector<double> errors;
    const Complex exact = model.TransferFunction(s)(0, 0);
    for (const auto& sys : systems) errors.push_back(std::abs(DiscreteTransfer(sys, s)(0, 0) - exact));
    const double order = ObservedOrder(errors);
    std::printf("[%s] s = %5.2f%+5.2fi  |G_h - G| N=50..400: %.2e %.2e %.2e %.2e  order %.2f\n",
                label, s.real(), s.imag(), errors[0], errors[1], errors[2], errors[3], order);
    minimum = std::min(minimum, order);
  }
  return minimum;
}

TEST(TransportClosedForm, UnitDelayMatchesIndependentValues) {
  const TransportModel model(TransportConfig{});
  // e^{−s} at s = ±i: cos 1 ∓ i sin 1.
  EXPECT_NEAR(std::abs(model.TransferFunction({0, 1})(0, 0) - Complex(std::cos(1.0), -std::sin(1.0))),
              0.0, 1e-15);
  EXPECT_NEAR(std::abs(model.TransferFunction({0, -1})(0, 0) - Complex(std::cos(1.0), std::sin(1.0))),
              0.0, 1e-15);
  EXPECT_NEAR(model.TransferFunction({0, 0})(0, 0).real(), 1.0, 1e-15);
}

TEST(TransportClosedForm, ReactionAndSpeedEnterAsDelayAndGain) {
  TransportConfig config;
  config.length = 2.0;
  config.speed = 4.0;  // delay ℓ/c = 0.5
  config.reaction = 0.6;
  const TransportModel model(config);
  // G(s) = e^{rℓ/c} e^{−sℓ/c}: at s = 2i, e^{0.3} (cos 1 − i sin 1).
  const Complex expected = std::exp(0.3) * Complex(std::cos(1.0), -std::sin(1.0));
  EXPECT_NEAR(std::abs(model.TransferFunction({0, 2})(0, 0) - expected), 0.0, 1e-14);
}

TEST(TransportInfo, DeclaresRolesNamesAndEmptySpectrum) {
  TransportConfig config;
  config.length = 2.5;
  const TransportModel model(config);
  const ModelInfo info = model.Info();
  ASSERT_EQ(info.input_names.size(), 1u);
  EXPECT_EQ(info.input_names[0], "z(2.5)");
  EXPECT_EQ(info.output_names, std::vector<std::string>{"z(0)"});
  EXPECT_EQ(info.roles.size(), 2u);
  EXPECT_EQ(info.stiffness, StiffnessClass::kHyperbolic);
  EXPECT_TRUE(info.input_admissible);
  EXPECT_DOUBLE_EQ(info.declared_order, 2.0);
  EXPECT_DOUBLE_EQ(info.stable_part_abscissa, -1.0 / 2.5);  // conventional −c/ℓ (σ(A) = ∅)
  EXPECT_TRUE(model.KnownEigenvalues(10).empty());
  EXPECT_TRUE(model.UnstableModes().empty());
}

TEST(TransportDiscrete, SecondOrderUpwindConvergesAtDeclaredOrder) {
  for (double r : {0.0, 0.7, -0.4}) {
    TransportConfig config;
    config.reaction = r;
    const TransportModel model(config);
    char label[32];
    std::snprintf(label, sizeof label, "upwind2 r=%g", r);
    const double order = MinimumObservedOrder(model, label);
    EXPECT_GE(order, model.Info().declared_order - 0.3) << "r = " << r;
  }
}

TEST(TransportDiscrete, FirstOrderUpwindIsFirstOrder) {
  TransportConfig config;
  config.scheme = Scheme::kUpwind1;
  const TransportModel model(config);
  EXPECT_DOUBLE_EQ(model.Info().declared_order, 1.0);
  const double order = MinimumObservedOrder(model, "upwind1");
  EXPECT_GE(order, 0.7);
  EXPECT_LE(order, 1.3);
}

TEST(TransportDiscrete, StructureNodesGramAndProfile) {
  const TransportModel model(TransportConfig{});
  const int n = 10;
  const DiscreteSystem sys = model.Discretize(n);
  EXPECT_EQ(sys.state_size(), n);
  EXPECT_EQ(sys.B.cols(), 1);
  EXPECT_EQ(sys.C.rows(), 1);
  ASSERT_EQ(sys.nodes.size(), n + 1);
  EXPECT_DOUBLE_EQ(sys.nodes(n), 1.0);
  // Gram: the trapezoid weights of the state nodes; together with h/2 for the input node they
  // integrate 1 exactly.
  EXPECT_NEAR(Eigen::MatrixXd(sys.gram).sum() + 0.5 / n, 1.0, 1e-14);
  ASSERT_EQ(sys.profiles.size(), 1u);
  EXPECT_EQ(sys.profiles[0].name, "z");
  EXPECT_EQ(sys.profiles[0].map.rows(), n + 1);
  EXPECT_EQ(Eigen::MatrixXd(sys.profiles[0].map).row(n).norm(), 0.0);
  // A constant profile with the matching input is an equilibrium for r = 0: A 1 + B 1 = 0.
  const Eigen::VectorXd residual =
      sys.A * Eigen::VectorXd::Ones(n) + sys.B * Eigen::VectorXd::Ones(1);
  EXPECT_LT(residual.norm(), 1e-12);
}

TEST(TransportDiscrete, SpectrumOfAhLiesLeftOfReaction) {
  for (double r : {0.0, 0.8}) {
    TransportConfig config;
    config.reaction = r;
    const TransportModel model(config);
    for (int n : {8, 20, 40}) {
      const double h = 1.0 / n;
      const Eigen::MatrixXd a = Eigen::MatrixXd(model.Discretize(n).A);
      // The trailing 2×2 block is exact: r + a(−3 ± i√7)/2 with a = c/(2h).
      const Eigen::Matrix2d block = a.bottomRightCorner(2, 2);
      const Eigen::Vector2cd tail = block.eigenvalues();
      for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(tail(k).real(), r - 0.75 / h, 1e-9 / h);
        EXPECT_NEAR(std::abs(tail(k).imag()), std::sqrt(7.0) / (4 * h), 1e-9 / h);
      }
      // Block upper triangular: the rest of the spectrum is the diagonal r − 3c/(2h).
      EXPECT_NEAR(a.bottomLeftCorner(1, n - 2).norm() + a.block(0, 0, n - 2, n - 2).triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 0.0, 0.0);
      for (int j = 0; j < n - 2; ++j) EXPECT_NEAR(a(j, j), r - 1.5 / h, 1e-9 / h);
      // And a numerical eigensolver (which sees the pseudospectrum of this non-normal matrix)
      // still finds everything strictly left of Re = r.
      const Eigen::VectorXcd eig = a.eigenvalues();
      EXPECT_LT(eig.real().maxCoeff(), r) << "N = " << n;
    }
  }
}

// The framework's conformance check (pdeode/pde/conformance.h).
TEST(TransportConformance, FrameworkCheckPasses) {
  for (double r : {0.0, 0.7, -0.4}) {
    for (Scheme scheme : {Scheme::kUpwind2, Scheme::kUpwind1}) {
      TransportConfig config;
      config.reaction = r;
      config.scheme = scheme;
      config.length = 1.5;
      const TransportModel model(config);
      const ConformanceReport report = RunConformance(model, "transport");
      if (!report.passed()) std::printf("%s", report.ToText().c_str());
      EXPECT_TRUE(report.passed()) << "r = " << r;
    }
  }
}

TEST(TransportParameters, SchemaDefaultsAndChoices) {
  const ParameterSet set = ValidateParameters(TransportSchema(), {}, "transport", "pde.parameters");
  const TransportConfig config = ConfigFromParameters(set);
  EXPECT_DOUBLE_EQ(config.length, 1.0);
  EXPECT_DOUBLE_EQ(config.speed, 1.0);
  EXPECT_DOUBLE_EQ(config.reaction, 0.0);
  EXPECT_EQ(config.scheme, Scheme::kUpwind2);
  const ParameterSet set1 = ValidateParameters(
      TransportSchema(), {{"scheme", RawParameter{"upwind1", "test"}}, {"reaction", {"-2", "test"}}},
      "transport", "pde.parameters");
  EXPECT_EQ(ConfigFromParameters(set1).scheme, Scheme::kUpwind1);
  EXPECT_DOUBLE_EQ(ConfigFromParameters(set1).reaction, -2.0);
}

// Each bad value gives one InputError whose message names the parameter.
void ExpectSchemaError(const std::string& key, const std::string& value) {
  try {
    ValidateParameters(TransportSchema(), {{key, RawParameter{value, "test.yaml:3:5"}}},
                       "transport", "pde.parameters");
    FAIL() << key << " = " << value << " was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
  }
}

TEST(TransportParameters, BadValuesAreInputErrors) {
  ExpectSchemaError("length", "-1");
  ExpectSchemaError("length", "0");
  ExpectSchemaError("speed", "-2");
  ExpectSchemaError("scheme", "lax_wendroff");
  ExpectSchemaError("diffusivity", "1");
  // The config-struct path is checked too.
  TransportConfig config;
  config.length = -1.0;
  EXPECT_THROW(TransportModel{config}, InputError);
  config = TransportConfig{};
  config.speed = 0.0;
  try {
    TransportModel model(config);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("'speed'"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("transport"), std::string::npos);
  }
  const TransportModel model(TransportConfig{});
  EXPECT_THROW(model.Discretize(1), InputError);
}

}  // namespace
}  // namespace pdeode::plugins::transport
