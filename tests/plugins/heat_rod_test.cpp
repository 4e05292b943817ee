// Tests of the heat_rod model. For a = 1, r = 0 on (0, 1) with z_x(0) = 0, z(1) = 0 and μ² = s the
// Green's function of s z − z_xx is g(x, ξ) = cosh(μ x_<) sinh(μ(1 − x_>)) / (μ cosh μ), so an
// output interval [γ, δ] left of an input interval [α, β] sees
//   G = (sinh μδ − sinh μγ)(cosh μ(1 − α) − cosh μ(1 − β)) / (μ³ cosh μ (δ − γ)(β − α)),
// one right of it (γ > β)
//   G = (sinh μβ − sinh μα)(cosh μ(1 − γ) − cosh μ(1 − δ)) / (μ³ cosh μ (δ − γ)(β − α)),
// and the flux input z_x(0) = u (z = −sinh μ(1 − x) / (μ cosh μ))
//   G = −(cosh μ(1 − γ) − cosh μ(1 − δ)) / (μ² cosh μ (δ − γ)).
// The eigenvalues are −((k + ½) π)². Variable coefficients are checked against an independent
// Green's-function shooting in tests/python/test_heat_rod.py.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <string>

#include "pdeode/core/error.h"
#include "plugins/heat_rod/heat_rod_model.h"

namespace pdeode::plugins::heat_rod {
namespace {

const double kPi = std::acos(-1.0);

HeatRodModel Rod(const std::map<std::string, std::string>& values) {
  ParameterSet set;
  std::map<std::string, RawParameter> raw;
  for (const auto& [key, value] : values) raw[key] = {value, "test"};
  return HeatRodModel(HeatRodConfig::FromParameters(ValidateParameters(HeatRodSchema(), raw, "heat_rod", "pde.parameters")));
}

Complex LeftOfInput(Complex mu, Interval out, Interval in) {
  return (std::sinh(mu * out.to) - std::sinh(mu * out.from)) *
         (std::cosh(mu * (1.0 - in.from)) - std::cosh(mu * (1.0 - in.to))) /
         (mu * mu * mu * std::cosh(mu) * out.length() * in.length());
}

Complex RightOfInput(Complex mu, Interval out, Interval in) {
  return (std::sinh(mu * in.to) - std::sinh(mu * in.from)) *
         (std::cosh(mu * (1.0 - out.from)) - std::cosh(mu * (1.0 - out.to))) /
         (mu * mu * mu * std::cosh(mu) * out.length() * in.length());
}

TEST(HeatRod, CollocationMatchesTheGreensFunctionOfTheConstantRod) {
  const HeatRodModel rod = Rod({{"flux_input", "left"}});
  const Interval in1{0.3, 0.4}, in2{0.6, 0.7}, out1{0.1, 0.2}, out2{0.8, 0.9};
  for (const Complex s : {Complex(0, 1), Complex(2, 1), Complex(-0.3, 2.5), Complex(0, 6), Complex(50, 100)}) {
    const Complex mu = std::sqrt(s);
    const Eigen::MatrixXcd g = rod.TransferFunction(s);
    ASSERT_EQ(g.rows(), 2);
    ASSERT_EQ(g.cols(), 3);
    const Complex expected[2][3] = {
        {LeftOfInput(mu, out1, in1), LeftOfInput(mu, out1, in2),
         -(std::cosh(mu * 0.9) - std::cosh(mu * 0.8)) / (mu * mu * std::cosh(mu) * 0.1)},
        {RightOfInput(mu, out2, in1), RightOfInput(mu, out2, in2),
         -(std::cosh(mu * 0.2) - std::cosh(mu * 0.1)) / (mu * mu * std::cosh(mu) * 0.1)}};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 3; ++j) {
        // The collocation has converged (next test); what is left is the rounding of its
        // differentiation matrices, entries up to n⁴/L² ≈ 1e8 here: measured ≤ 5e-12.
        EXPECT_LE(std::abs(g(i, j) - expected[i][j]), 2e-11 * std::max(1.0, std::abs(expected[i][j])))
            << "s = " << s << " G(" << i << "," << j << ") = " << g(i, j) << " expected " << expected[i][j];
      }
    }
  }
}

TEST(HeatRod, CollocationHasConvergedAtThePointsItChooses) {
  // Variable diffusivity, overlapping input and output, and s up to 1e4: G at the chosen n
  // against n + 24 points.
  const HeatRodModel rod = Rod({{"a", "1+0.5*cos(5*_pi*x/2)"}, {"output1_from", "0.25"}, {"output1_to", "0.65"},
                                {"flux_input", "left"}});
  for (const Complex s : {Complex(0, 1), Complex(0, 6), Complex(50, 100), Complex(0, 1000), Complex(1e4, 0)}) {
    const int n = rod.PointsFor(s);
    const Eigen::MatrixXcd chosen = rod.CollocationTransferFunction(s, n);
    const Eigen::MatrixXcd finer = rod.CollocationTransferFunction(s, n + 24);
    EXPECT_LE((chosen - finer).cwiseAbs().maxCoeff(), 2e-11 * std::max(1.0, finer.cwiseAbs().maxCoeff()))
        << "s = " << s << " n = " << n;
  }
}

TEST(HeatRod, EigenvaluesOfTheConstantRodAreTheClosedForm) {
  const HeatRodModel rod = Rod({});
  const auto eigenvalues = rod.KnownEigenvalues(12);
  ASSERT_GE(eigenvalues.size(), 12U);
  for (int k = 0; k < 12; ++k) {
    const double expected = -std::pow((k + 0.5) * kPi, 2);
    EXPECT_NEAR(eigenvalues[static_cast<std::size_t>(k)].real(), expected, 1e-9 * std::abs(expected)) << k;
  }
  EXPECT_TRUE(rod.UnstableModes().empty());
  EXPECT_NEAR(rod.Info().stable_part_abscissa, -kPi * kPi / 4.0, 1e-10);
}

TEST(HeatRod, TheInsulatedRodMovesItsConstantMode) {
  // Neumann at both ends, r = 0.25: λ = 0.25 with φ = 1; ⟨B_j, ψ⟩ = 1 (a unit of heat per unit time
  // spread over the interval), C φ = 1 for every average, the flux input −a(0) = −1. The eigenvalue
  // is a Rayleigh quotient (error² of φ); φ carries the rounding of the collocation's
  // eigenvectors, measured ≤ 6e-12.
  const HeatRodModel rod = Rod({{"right", "neumann"}, {"r", "0.25"}, {"flux_input", "left"}});
  const auto modes = rod.UnstableModes();
  ASSERT_EQ(modes.size(), 1U);
  EXPECT_NEAR(modes[0].eigenvalue, 0.25, 1e-12);
  const double sign = modes[0].output_coupling(0) > 0 ? 1.0 : -1.0;  // φ = ±1
  EXPECT_NEAR(sign * modes[0].output_coupling(0), 1.0, 1e-10);
  EXPECT_NEAR(sign * modes[0].output_coupling(1), 1.0, 1e-10);
  EXPECT_NEAR(sign * modes[0].input_coupling(0), 1.0, 1e-10);
  EXPECT_NEAR(sign * modes[0].input_coupling(1), 1.0, 1e-10);
  EXPECT_NEAR(sign * modes[0].input_coupling(2), -1.0, 1e-10);
}

TEST(HeatRod, DiscreteInputsAndOutputsConserveHeatExactly) {
  // ∫ b_j = 1 and the average of z ≡ 1 is 1, whether or not the interval ends are nodes:
  // Σ_k W_kk (B_h)_kj = 1 and Σ_k (C_h)_ik = 1 (away from the eliminated Dirichlet node).
  const HeatRodModel rod = Rod({{"input1_from", "0.3137"}, {"input1_to", "0.4001"}, {"output2_to", "0.933"}});
  for (int n : {20, 50, 101}) {
    const DiscreteSystem system = rod.Discretize(n);
    const Eigen::MatrixXd gram = Eigen::MatrixXd(system.gram);
    const Eigen::MatrixXd b = Eigen::MatrixXd(system.B), c = Eigen::MatrixXd(system.C);
    for (int j = 0; j < 2; ++j) EXPECT_NEAR((gram * b.col(j)).sum(), 1.0, 1e-13) << n;
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(c.row(i).sum(), 1.0, 1e-13) << n;
  }
}

TEST(HeatRod, BadParametersAreRefusedByKey) {
  const auto message = [](const std::map<std::string, std::string>& values) {
    try {
      Rod(values);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({{"input1_from", "0.5"}, {"input1_to", "0.4"}}).find("pde.parameters.input1_from"),
            std::string::npos);
  EXPECT_NE(message({{"output2_to", "1.5"}}).find("within the rod"), std::string::npos);
  EXPECT_NE(message({{"flux_input", "right"}}).find("needs a neumann end"), std::string::npos);
  EXPECT_NE(message({{"inputs", "1"}, {"input2_from", "0.5"}}).find("used only with inputs: 2"), std::string::npos);
  EXPECT_NE(message({{"a", "x-0.5"}}).find("must be in (0, 1e12)"), std::string::npos);
}

}  // namespace
}  // namespace pdeode::plugins::heat_rod
