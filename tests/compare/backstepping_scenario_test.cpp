// Backstepping designs asked for in scenario files (synthesis/design.h): output feedback by the
// separation principle, the heat observer, and the refusals — checked on the discretised closed
// loop the simulation integrates (simulation::AssembleScenarioLoop).

#include <gtest/gtest.h>

#include <regex>

#include "compare_test_util.h"
#include "pdeode/analysis/spectrum.h"
#include "pdeode/core/error.h"
#include "pdeode/simulation/run.h"

namespace pdeode::analysis::testing {
namespace {

const char* kHeatOutputFeedback = R"(
name: heat_output_feedback
plant:
  E: [[0, 1], [-1, 0.2]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 0]
pde:
  plugin: diffusion
  role: actuator
  resolution: 60
  parameters: {input_type: value, free_end_bc: neumann, output_type: value}
design:
  method: backstepping
  type: output
  controller: {poles: [-1, -1.5]}
  observer: {poles: [-2, -2.5]}
)";

const char* kHeatObserver = R"(
name: heat_observer
plant:
  E: [[0, 1], [-1, 0.2]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 0]
pde:
  plugin: diffusion
  role: sensor
  resolution: 60
  parameters: {input_type: value, free_end_bc: neumann, output_type: value}
design:
  method: backstepping
  type: observer
  observer: {poles: [-2, -2.5]}
simulation: {input: ["0"]}
)";

/// Distance from `target` to the nearest eigenvalue.
double Nearest(const Eigen::VectorXcd& eigenvalues, Complex target) {
  double best = 1e300;
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) best = std::min(best, std::abs(eigenvalues(i) - target));
  return best;
}

Eigen::VectorXcd LoopEigenvalues(const Scenario& scenario, PluginRegistry& registry,
                                 simulation::PreparedDesign* prepared_out = nullptr) {
  auto prepared = simulation::PrepareDesign(scenario, registry, QuietLogger());
  const auto loop = simulation::AssembleScenarioLoop(scenario, prepared, registry);
  const Eigen::VectorXcd eigenvalues = ClosedLoopEigenvalues(loop.A.Assembled());
  if (prepared_out != nullptr) *prepared_out = std::move(prepared);
  return eigenvalues;
}

TEST(BacksteppingScenario, OutputFeedbackSeparatesIntoLawAndObserverSpectra) {
  // Separation principle: σ = σ(E + F K) ∪ σ(E + L G) ∪ target rod ∪ σ(A_h) (the PDE copy's
  // error), the first up to the O(h²) quadrature of the kernel, the second exactly.
  auto registry = BuiltPlugins();
  const Scenario scenario = LoadScenarioText(kHeatOutputFeedback, "heat_output_feedback.yaml");
  simulation::PreparedDesign prepared;
  const Eigen::VectorXcd eigenvalues = LoopEigenvalues(scenario, *registry, &prepared);
  ASSERT_TRUE(prepared.design);
  EXPECT_EQ(prepared.design->method, "backstepping");
  EXPECT_FALSE(prepared.pde->filtered());  // backstepping acts on the Dirichlet input itself
  for (double pole : {-1.0, -1.5}) EXPECT_LT(Nearest(eigenvalues, pole), 2e-3) << pole;
  // Exact up to the eigenvalue conditioning of the 120-state loop (observed 5e-8).
  for (double pole : {-2.0, -2.5}) EXPECT_LT(Nearest(eigenvalues, pole), 1e-6) << pole;
  EXPECT_LT(SpectralAbscissa(eigenvalues), -0.99);
}

/// The observer block of the sensor loop: rows / columns from w_hat on (e' = O e, see compare.cpp).
Eigen::VectorXcd ObserverEigenvalues(const Scenario& scenario, PluginRegistry& registry) {
  const auto prepared = simulation::PrepareDesign(scenario, registry, QuietLogger());
  const auto loop = simulation::AssembleScenarioLoop(scenario, prepared, registry);
  const Eigen::Index offset = loop.Block("w_hat").offset, size = loop.A.rows() - offset;
  return ClosedLoopEigenvalues(loop.A.DiagonalBlock(offset, size).Assembled());
}

TEST(BacksteppingScenario, HeatObserverErrorConvergesToTheObserverPoles) {
  // docs/backstepping.md §2b: the error system's spectrum → σ(E − L_bs G) ∪ the target rod as h → 0, at the
  // order of the plugin's second-order finite differences (observed: 1.61 from N = 40 to 80,
  // 1.84 from 80 to 160, above 1.8 from 160 to 320 — pre-asymptotic below N = 80).
  auto registry = BuiltPlugins();
  double error[2];
  const int resolutions[2] = {80, 160};
  for (int k = 0; k < 2; ++k) {
    const Scenario scenario = LoadScenarioText(kHeatObserver, "heat_observer.yaml",
                                               {"pde.resolution=" + std::to_string(resolutions[k])});
    const Eigen::VectorXcd eigenvalues = ObserverEigenvalues(scenario, *registry);
    EXPECT_LT(SpectralAbscissa(eigenvalues), -1.9);
    error[k] = std::max(Nearest(eigenvalues, -2.0), Nearest(eigenvalues, -2.5));
  }
  EXPECT_LT(error[1], 3e-3);  // observed 1.5e-3 at N = 160
  const double order = std::log2(error[0] / error[1]);
  EXPECT_GT(order, 1.7) << "errors " << error[0] << ", " << error[1];
}

TEST(BacksteppingScenario, SylvesterOnTheSameRodUsesTheFilter) {
  auto registry = BuiltPlugins();
  const Scenario scenario =
      LoadScenarioText(kHeatOutputFeedback, "heat_output_feedback.yaml", {"design.method=sylvester"});
  const auto prepared = simulation::PrepareDesign(scenario, *registry, QuietLogger());
  EXPECT_TRUE(prepared.pde->filtered());
  EXPECT_EQ(prepared.design->method, "sylvester");
}

void ExpectDesignError(const Scenario& scenario, PluginRegistry& registry, const std::string& fragment) {
  try {
    simulation::PrepareDesign(scenario, registry, QuietLogger());
    ADD_FAILURE() << "expected a refusal containing '" << fragment << "'";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(BacksteppingScenario, RefusesWhatNoLawCovers) {
  auto registry = BuiltPlugins();
  // A Robin end: G(s) is none of docs/backstepping.md's transfer functions.
  ExpectDesignError(LoadScenarioText(kHeatOutputFeedback, "a.yaml",
                                     {"pde.parameters.free_end_bc=robin", "pde.parameters.robin_coefficient=1"}),
                    *registry, "backstepping");
  // The law asked for does not match the PDE.
  ExpectDesignError(LoadScenarioText(kHeatOutputFeedback, "b.yaml", {"design.backstepping.law=transport"}),
                    *registry, "transport");
  // J ≠ 0 (the control also enters the ODE) is outside docs/backstepping.md, reported at plant.J.
  ExpectDesignError(LoadScenarioText(kHeatOutputFeedback, "c.yaml", {"plant.J=[1, 0]"}), *registry, "plant.J");
  // The paper's Example 5.1 rod has the eigenvalue 0.
  ExpectDesignError(LoadScenario(ScenarioFile("natarajan_ex51.yaml"), {"design.method=backstepping"}), *registry,
                    "not the setting of §2a");
  // The string observer of docs/backstepping.md §3b is not offered (it needs dY/dt).
  ExpectDesignError(LoadScenario(ScenarioFile("natarajan_ex52.yaml"), {"design.method=backstepping"}), *registry,
                    "backstepping");
}

TEST(BacksteppingScenario, ScenarioOptionsAreChecked) {
  EXPECT_THROW(LoadScenarioText(kHeatOutputFeedback, "d.yaml", {"design.backstepping.law=wave"}), InputError);
  EXPECT_THROW(LoadScenarioText(kHeatOutputFeedback, "e.yaml", {"design.backstepping.string_damping=0"}), InputError);
  EXPECT_THROW(LoadScenarioText(kHeatOutputFeedback, "f.yaml", {"compare.designs=[sylvester, sylvester]"}), InputError);
}

TEST(BacksteppingScenario, AnUnknownMethodIsRefusedAtItsKeyNamingTheRegisteredOnes) {
  auto registry = BuiltPlugins();
  const std::string text = std::string(kHeatOutputFeedback);
  const std::string misspelt = std::regex_replace(text, std::regex("method: backstepping"), "method: backsteping");
  ASSERT_NE(misspelt, text);
  const Scenario scenario = LoadScenarioText(misspelt, "g.yaml");
  try {
    simulation::PrepareDesign(scenario, *registry, QuietLogger());
    ADD_FAILURE() << "a misspelt method was accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("g.yaml:"), std::string::npos) << message;
    EXPECT_NE(message.find("design.method: unknown design method 'backsteping'; expected one of: sylvester, "
                           "backstepping"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace pdeode::analysis::testing
