// Designs that must be refused, with messages that name what is wrong:
//  - an unstable plant mode the PDE cannot reach (actuator) or that the sensor cannot see
//    (Propositions 3.5 / 4.5): DesignError naming the eigenvalue, the margin and the tolerance;
//  - malformed design sections: InputError at the key path (wrong sizes, unstable or too few
//    poles, wrong gain sizes, wrong LQR weights, the wrong design type for the role, a role the
//    plugin does not declare), DesignError for an explicit gain that does not stabilise.

#include <gtest/gtest.h>

#include <string>

#include "pdeode/core/error.h"
#include "synthesis_test_util.h"

namespace pdeode::synthesis::testing {
namespace {

// Example 5.1 with a replaceable plant / design (diffusion, actuator, N = 50: the refusals happen
// before or independently of the discrete solve, and N only costs time here).
std::string Ex51(const std::string& plant, const std::string& design) {
  return "plant:\n" + plant + R"(pde:
  plugin: diffusion
  role: actuator
  resolution: 50
  parameters:
    input_type: flux
    free_end_bc: neumann
    output_type: value
design:
  method: sylvester
)" + design;
}
const char* kEx51Plant = "  E: [[0, 1], [-1, 0]]\n  F: [0, 1]\n  G: [[1, 0]]\n";
const char* kEx51Observer = "  observer:\n    poles: [-0.5, -1, -1.5]\n";

std::string Ex52(const std::string& plant, const std::string& design) {
  return "plant:\n" + plant + R"(pde:
  plugin: damped_wave
  role: sensor
  resolution: 50
  parameters:
    left_boundary: damped
    boundary_damping: 1
    input: dirichlet
    output: displacement
design:
  method: sylvester
)" + design;
}
const char* kEx52Plant = "  E: [[0, 1], [-1, 0]]\n  F: [0, 1]\n  G: [[1, 0]]\n";

// --- 5. Unreachable unstable mode (actuator) ------------------------------------------------

TEST(Refusal, UnreachableUnstableModeIsNamed) {
  // E = diag(1, 2), F = e1: vᵀ F1 G(2) = 0 for v = e2, J = 0: mode 2 is unreachable, the PBH
  // margin there is exactly 0 (rounding), far below the default tolerance 1e-8.
  const std::string yaml = Linear("jordan", "actuator", "  E: [[1, 0], [0, 2]]\n  F: [1, 0]\n  G: [[1, 1]]\n",
                                  "  type: state\n  controller:\n    poles: [-1, -2]\n");
  const std::string message = ExpectThrowWith<DesignError>(
      [&] { RunDesign(yaml); },
      {"lambda = 2", "cannot reach", "PBH margin", "below the tolerance 1.0e-08",
       "design.margin_tolerance"});
  std::printf("[refusal] %s\n", message.c_str());
  // The reachable mode 1 is not blamed.
  EXPECT_EQ(message.find("lambda = 1 "), std::string::npos) << message;
}

TEST(Refusal, NearlyUnreachableModeWarnsButDesigns) {
  // F = [1, 1e-5]: mode 2 is reachable with relative margin ~1e-6: between the tolerance (1e-8)
  // and the warning threshold (1e-3): the design proceeds with a warning naming lambda = 2.
  const auto design = RunDesign(Linear("jordan", "actuator", "  E: [[1, 0], [0, 2]]\n  F: [1, 1e-5]\n  G: [[1, 1]]\n",
                                       "  type: state\n  controller:\n    poles: [-1, -2]\n"));
  ASSERT_FALSE(design.warnings.empty());
  bool named = false;
  for (const auto& w : design.warnings) named = named || w.find("lambda = 2") != std::string::npos;
  EXPECT_TRUE(named) << design.warnings.front();
  EXPECT_LT(SetDistance(design.achieved_eigs_K, Values({-1.0, -2.0})), 1e-6);
}

TEST(Refusal, RaisedMarginToleranceRefusesAWeakMode) {
  // The same plant with margin_tolerance 1e-3: the weak mode is now refused, naming the tolerance.
  const std::string yaml = Linear("jordan", "actuator", "  E: [[1, 0], [0, 2]]\n  F: [1, 1e-5]\n  G: [[1, 1]]\n",
                                  "  type: state\n  margin_tolerance: 1e-3\n  controller:\n    poles: [-1, -2]\n");
  ExpectThrowWith<DesignError>([&] { RunDesign(yaml); }, {"lambda = 2", "below the tolerance 1.0e-03"});
}

// --- 7. Invisible unstable mode (sensor, the dual of 5) ---------------------------------------

TEST(Refusal, InvisibleUnstableModeIsNamed) {
  // Only w1 drives the sensor PDE (G = e1ᵀ), J = 0: C1Π e2 = G(2) G e2 = 0.
  const std::string yaml = Linear("jordan", "sensor", "  E: [[1, 0], [0, 2]]\n  F: [1, 1]\n  G: [[1, 0]]\n",
                                  "  type: observer\n  observer:\n    poles: [-1, -2]\n");
  const std::string message = ExpectThrowWith<DesignError>(
      [&] { RunDesign(yaml); },
      {"lambda = 2", "does not see", "PBH margin", "below the tolerance 1.0e-08"});
  std::printf("[refusal] %s\n", message.c_str());
}

TEST(Refusal, InvisibleOscillatorModeThroughTheString) {
  // Example 5.2's string driven by nothing of the plant's second (unstable, E = diag(0.5, 1))
  // mode: G = [1, 0] sees only λ = 0.5; λ = 1 is invisible.
  const std::string yaml = Ex52("  E: [[0.5, 0], [0, 1]]\n  F: [0, 1]\n  G: [[1, 0]]\n",
                                "  type: observer\n  observer:\n    poles: [-1, -2]\n");
  ExpectThrowWith<DesignError>([&] { RunDesign(yaml); }, {"lambda = 1", "does not see"});
}

// --- 6. Malformed design sections ------------------------------------------------------------

TEST(Refusal, WrongNumberOfRowsInF) {
  // F must be n x q = 2 x 1; three rows.
  const std::string yaml = Ex51("  E: [[0, 1], [-1, 0]]\n  F: [0, 1, 0]\n  G: [[1, 0]]\n",
                                "  type: state\n  controller:\n    poles: [-1, -2, -3]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(yaml); }, {"plant.F", "F must be 2 x 1", "got 3 x 1"});
}

TEST(Refusal, WrongNumberOfColumnsInF) {
  // The rod has one output (q = 1): F with two columns.
  const std::string yaml = Ex51("  E: [[0, 1], [-1, 0]]\n  F: [[0, 1], [1, 0]]\n  G: [[1, 0]]\n",
                                "  type: state\n  controller:\n    poles: [-1, -2, -3]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(yaml); }, {"plant.F", "F must be 2 x 1", "output"});
}

TEST(Refusal, WrongSizeOfG) {
  const std::string yaml = Ex51("  E: [[0, 1], [-1, 0]]\n  F: [0, 1]\n  G: [[1, 0, 0]]\n",
                                "  type: state\n  controller:\n    poles: [-1, -2, -3]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(yaml); }, {"plant.G", "G must be 1 x 2"});
}

TEST(Refusal, WrongSizeOfJ) {
  const std::string yaml = Ex51("  E: [[0, 1], [-1, 0]]\n  F: [0, 1]\n  J: [[1, 0], [0, 1]]\n  G: [[1, 0]]\n",
                                "  type: state\n  controller:\n    poles: [-1, -2, -3]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(yaml); }, {"plant.J", "J must be 2 x 1"});
}

TEST(Refusal, WrongSizeOfSensorG) {
  // Sensor: G is (PDE inputs) x n = 1 x 2; two rows.
  const std::string yaml = Ex52("  E: [[0, 1], [-1, 0]]\n  F: [0, 1]\n  G: [[1, 0], [0, 1]]\n",
                                "  type: observer\n  observer:\n    poles: [-1, -2]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(yaml); }, {"plant.G", "G must be 1 x 2"});
}

TEST(Refusal, UnstablePoleIsRefusedByTheLoader) {
  const std::string yaml = Ex51(kEx51Plant, "  type: state\n  controller:\n    poles: [-1, 0.5, -3]\n");
  ExpectThrowWith<InputError>([&] { LoadScenarioText(yaml, "bad.yaml"); },
                              {"bad.yaml:", "design.controller.poles", "negative real part"});
  const std::string on_axis = Ex52(kEx52Plant, "  type: observer\n  observer:\n    poles: [[0, 1], [0, -1]]\n");
  ExpectThrowWith<InputError>([&] { LoadScenarioText(on_axis, "bad.yaml"); },
                              {"design.observer.poles", "negative real part"});
}

TEST(Refusal, HugePolesAreRefusedByTheLoader) {
  const std::string yaml = Ex51(kEx51Plant, "  type: state\n  controller:\n    poles: [-1, -1e155, -3]\n");
  ExpectThrowWith<InputError>([&] { LoadScenarioText(yaml, "bad.yaml"); },
                              {"bad.yaml:", "design.controller.poles", "|pole| = 1e+155 is beyond 1e+12"});
  const std::string observer = Ex52(kEx52Plant, "  type: observer\n  observer:\n    poles: [[-1, 1e13], [-1, -1e13]]\n");
  ExpectThrowWith<InputError>([&] { LoadScenarioText(observer, "bad.yaml"); }, {"design.observer.poles", "beyond"});
}

TEST(Refusal, AScenarioNameIsOneFileName) {
  // The name names the default output (out/<name>.h5): nothing may lead outside out/.
  for (const std::string name : {"../escaped", "/tmp/absolute", "sub/dir", "..", "back\\slash"}) {
    const std::string yaml = "name: '" + name + "'\n" + Ex51(kEx51Plant, "  type: state\n  controller:\n    poles: [-1, -2, -3]\n");
    ExpectThrowWith<InputError>([&] { LoadScenarioText(yaml, "bad.yaml"); }, {"bad.yaml:1:", "name", "one file name"});
  }
  const std::string good = "name: run-1.2_a\n" + Ex51(kEx51Plant, "  type: state\n  controller:\n    poles: [-1, -2, -3]\n");
  EXPECT_EQ(LoadScenarioText(good, "good.yaml").name, "run-1.2_a");
}

TEST(Refusal, WrongNumberOfPoles) {
  // n1 = 3 (the moved mode included): two poles.
  const std::string yaml = Ex51(kEx51Plant, "  type: state\n  controller:\n    poles: [-1, -2]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(yaml); },
                              {"design.controller.poles", "has 2 poles, expected 3"});
  const std::string observer = Ex52(kEx52Plant, "  type: observer\n  observer:\n    poles: [-1, -2, -3]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(observer); },
                              {"design.observer.poles", "has 3 poles, expected 2"});
}

TEST(Refusal, ExplicitGainOfTheWrongSize) {
  ExpectThrowWith<InputError>(
      [&] { RunDesign(Ex51(kEx51Plant, "  type: state\n  controller:\n    gain: [[1, 2]]\n")); },
      {"design.controller.gain", "K must be 1 x 3", "got 1 x 2"});
  ExpectThrowWith<InputError>(
      [&] {
        RunDesign(Ex51(kEx51Plant, "  type: output\n  controller:\n    poles: [-0.5, -1, -1.5]\n"
                                   "  observer:\n    gain: [[-3, -1.75, -0.75]]\n"));
      },
      {"design.observer.gain", "L must be 3 x 1", "got 1 x 3"});
  ExpectThrowWith<InputError>(
      [&] { RunDesign(Ex52(kEx52Plant, "  type: observer\n  observer:\n    gain: [[1, 2]]\n")); },
      {"design.observer.gain", "L must be 2 x 1"});
}

TEST(Refusal, LqrWeightsOfTheWrongSize) {
  ExpectThrowWith<InputError>(
      [&] {
        RunDesign(Ex51(kEx51Plant, "  type: state\n  controller:\n    lqr: {Q: [[1, 0], [0, 1]], R: [[1]]}\n"));
      },
      {"design.controller.lqr.Q", "Q must be 3 x 3"});
  ExpectThrowWith<InputError>(
      [&] {
        RunDesign(Ex51(kEx51Plant,
                       "  type: state\n  controller:\n    lqr: {Q: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], R: [[1, 0], [0, 1]]}\n"));
      },
      {"design.controller.lqr.R", "R must be 1 x 1"});
}

TEST(Refusal, ObserverTypeForAnActuatorIsRefusedByTheLoader) {
  const std::string yaml = Ex51(kEx51Plant, std::string("  type: observer\n") + kEx51Observer);
  ExpectThrowWith<InputError>([&] { LoadScenarioText(yaml, "bad.yaml"); },
                              {"design.type", "'observer' is for pde.role: sensor"});
  const std::string sensor = Ex52(kEx52Plant, "  type: state\n  controller:\n    poles: [-1, -2]\n");
  ExpectThrowWith<InputError>([&] { LoadScenarioText(sensor, "bad.yaml"); },
                              {"design.type", "a sensor cascade takes design type 'observer'"});
}

TEST(Refusal, RoleThePluginDoesNotDeclare) {
  // synth_linear's `actuator_only` declares Info().roles = {actuator}; used as a sensor the
  // design must be refused (InputError naming the role), not carried out.
  const std::string yaml = Linear("actuator_only", "sensor", "  E: [[1, 1], [0, 1]]\n  F: [0, 1]\n  G: [[1, 0]]\n",
                                  "  type: observer\n  observer:\n    poles: [-1, -2]\n");
  ExpectThrowWith<InputError>([&] { RunDesign(yaml); }, {"sensor"});
  // ... and as an actuator it works.
  const auto design = RunDesign(Linear("actuator_only", "actuator", "  E: [[1, 1], [0, 1]]\n  F: [0, 1]\n  G: [[1, 0]]\n",
                                       "  type: state\n  controller:\n    poles: [-1, -2]\n"));
  EXPECT_LT(SetDistance(design.achieved_eigs_K, Values({-1.0, -2.0})), 1e-9);
}

TEST(Refusal, ExplicitGainThatDoesNotStabilise) {
  // K = 0 leaves σ(E1) = {±i, 0}: not Hurwitz.
  ExpectThrowWith<DesignError>(
      [&] { RunDesign(Ex51(kEx51Plant, "  type: state\n  controller:\n    gain: [[0, 0, 0]]\n")); },
      {"E1 + (PiB1 + J1) K is not Hurwitz", "Re >= 0"});
  // The paper's K with the wrong sign.
  ExpectThrowWith<DesignError>(
      [&] { RunDesign(Ex51(kEx51Plant, "  type: state\n  controller:\n    gain: [[-2.522, 1.361, 3.273]]\n")); },
      {"is not Hurwitz"});
  // Output feedback: a good K, an L that does not stabilise E + L G.
  ExpectThrowWith<DesignError>(
      [&] {
        RunDesign(Ex51(kEx51Plant, "  type: output\n  controller:\n    poles: [-0.5, -1, -1.5]\n"
                                   "  observer:\n    gain: [[3], [1.75], [0.75]]\n"));
      },
      {"E + L G is not Hurwitz"});
  // Sensor: L = 0.
  ExpectThrowWith<DesignError>(
      [&] { RunDesign(Ex52(kEx52Plant, "  type: observer\n  observer:\n    gain: [[0], [0]]\n")); },
      {"E1 + L (C1Pi + J1) is not Hurwitz"});
}

TEST(Refusal, MissingGainSectionsAreRefusedByTheLoader) {
  ExpectThrowWith<InputError>([&] { LoadScenarioText(Ex51(kEx51Plant, "  type: output\n  controller:\n    poles: [-1, -2, -3]\n"), "bad.yaml"); },
                              {"needs an 'observer' section"});
  ExpectThrowWith<InputError>(
      [&] { LoadScenarioText(Ex51(kEx51Plant, "  type: state\n  controller:\n    poles: [-1, -2, -3]\n    gain: [[1, 2, 3]]\n"), "bad.yaml"); },
      {"design.controller", "exactly one of"});
}

}  // namespace
}  // namespace pdeode::synthesis::testing
