// Output regulation: the internal model's structure, the scenario's refusals, the non-resonance
// refusal, and the regulation transfer T(i omega_k) on nominal, detuned and perturbed loops.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <Eigen/Eigenvalues>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pdeode/analysis/regulation_check.h"
#include "pdeode/core/error.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/run.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/synthesis/regulation.h"

namespace pdeode {
namespace {

using ::testing::HasSubstr;

std::shared_ptr<spdlog::logger> Quiet() {
  return std::make_shared<spdlog::logger>("regulation-test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

PluginRegistry& Plugins() {
  static PluginRegistry* registry = [] {
    auto* built = new PluginRegistry(Quiet());  // lives as long as the test process: plugins stay loaded
    built->ScanFolder(PDEODE_TEST_PLUGIN_DIR);
    return built;
  }();
  return *registry;
}

std::string ShippedScenario() {
  std::ifstream in(std::string(PDEODE_SOURCE_DIR) + "/scenarios/regulation_ex51.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The shipped scenario with `from` replaced by `to` (which must occur).
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = ShippedScenario();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// A folder of its own under the temporary directory, removed with everything in it.
struct ScratchFolder {
  explicit ScratchFolder(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("pdeode_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  std::filesystem::path path;
};

simulation::PreparedDesign Prepare(const Scenario& scenario) {
  return simulation::PrepareDesign(scenario, Plugins(), Quiet());
}

TEST(InternalModel, HasTheExosystemsEigenvaluesAndIsControllable) {
  const auto model = synthesis::BuildInternalModel({0.0, 2.0}, 2);
  ASSERT_EQ(model.states(), 6);
  ASSERT_EQ(model.G2.cols(), 2);
  Eigen::VectorXcd eigenvalues = model.G1.eigenvalues();
  std::vector<double> imaginary;
  for (const auto& lambda : eigenvalues) {
    EXPECT_NEAR(lambda.real(), 0.0, 1e-14);
    imaginary.push_back(lambda.imag());
  }
  std::sort(imaginary.begin(), imaginary.end());
  const std::vector<double> expected{-2, -2, 0, 0, 2, 2};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(imaginary[i], expected[i], 1e-12);
  // (G1, G2) controllable: [G2, G1 G2, ..., G1^5 G2] has rank 6 (a p-copy of the exosystem).
  Eigen::MatrixXd controllability(6, 12);
  Eigen::MatrixXd power = model.G2;
  for (int k = 0; k < 6; ++k) {
    controllability.middleCols(2 * k, 2) = power;
    power = model.G1 * power;
  }
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(controllability).rank(), 6);
}

TEST(Regulation, TheShippedScenarioRegulatesAtBothFrequencies) {
  const Scenario scenario = LoadScenarioText(ShippedScenario(), "regulation_ex51.yaml");
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification.has_value());
  EXPECT_TRUE(prepared.verification->ok()) << prepared.verification->Summary();
  // The promise: the slowest placed pole −0.5 (the rod's stable part is faster, −π²).
  EXPECT_NEAR(prepared.verification->spectral_abscissa, -0.5, 0.5 * 2e-2);
  ASSERT_EQ(prepared.verification->regulation.size(), 2u);
  for (const auto& transfer : prepared.verification->regulation) {
    EXPECT_LT(transfer.relative, 1e-10) << "omega = " << transfer.omega;
  }
  // The augmented ODE the design saw: 2 plant states, 3 internal-model states (0 and 0.5).
  EXPECT_EQ(prepared.problem.plant.states(), 5);
  EXPECT_EQ(prepared.problem.plant.G.rows(), 4);  // y and the internal model's state
}

TEST(Regulation, TheCheckReachesRoundingOnAFineGrid) {
  // At N = 2000 the loop's gains are folded into S (no low-rank part) and its only coupling is
  // the boundary node: solved by the blocks, the Woodbury capacitance would be singular to
  // rounding (rcond 6e-15) at every shift, so the check takes the whole loop (a rank-0 loop is
  // not given to the blocks; refinement stalls there and GMRES finishes).
  const Scenario scenario = LoadScenarioText(Edited("  resolution: 200", "  resolution: 2000"), "fine.yaml");
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification.has_value());
  ASSERT_EQ(prepared.verification->regulation.size(), 2u);
  for (const auto& transfer : prepared.verification->regulation) {
    EXPECT_LT(transfer.relative, 1e-10) << "omega = " << transfer.omega;
  }
}

TEST(Regulation, TheCheckHasTeethAtAFrequencyTheModelDoesNotHold) {
  const Scenario scenario = LoadScenarioText(ShippedScenario(), "regulation_ex51.yaml");
  const auto prepared = Prepare(scenario);
  simulation::ClosedLoop loop = simulation::AssembleScenarioLoop(scenario, prepared, Plugins());
  ASSERT_TRUE(loop.regulation.has_value());
  loop.regulation->frequencies = {0.6, 2.0};
  // The same transfer E (i ω − A)⁻¹ B_ex + E_ex by a dense complex LU of the assembled loop
  // (they agree to 2e-13 here; 1e-10 leaves the loop's conditioning room).
  const Eigen::MatrixXcd a = Eigen::MatrixXd(loop.A.Assembled()).cast<std::complex<double>>();
  const Eigen::MatrixXcd b = Eigen::MatrixXd(loop.B_ex).cast<std::complex<double>>();
  const Eigen::MatrixXd e = Eigen::MatrixXd(loop.regulation->error);
  const Eigen::MatrixXd e_ex = Eigen::MatrixXd(loop.regulation->error_ex);
  for (const auto& transfer : analysis::RegulationTransfers(loop)) {
    EXPECT_GT(transfer.relative, 1e-3) << "omega = " << transfer.omega;
    const Eigen::MatrixXcd shifted =
        std::complex<double>(0.0, transfer.omega) * Eigen::MatrixXcd::Identity(a.rows(), a.cols()) - a;
    const Eigen::MatrixXcd dense = e * shifted.partialPivLu().solve(b) + e_ex;
    EXPECT_NEAR(transfer.norm, dense.norm(), 1e-10 * dense.norm()) << "omega = " << transfer.omega;
  }
}

TEST(Regulation, HoldsOnEveryStablePerturbedLoop) {
  const Scenario nominal = LoadScenarioText(ShippedScenario(), "regulation_ex51.yaml");
  const auto prepared = Prepare(nominal);
  int stable = 0;
  for (const double delta : {-0.5, -0.2, 0.5, 1.0, 2.0}) {
    Scenario perturbed = nominal;
    perturbed.perturb.generator_scale = delta;
    const simulation::ClosedLoop loop = simulation::AssembleScenarioLoop(perturbed, prepared, Plugins());
    const double abscissa = analysis::LoopAbscissaLike(loop, *prepared.verification);
    if (!(abscissa < 0.0)) continue;
    ++stable;
    for (const auto& transfer : analysis::RegulationTransfers(loop)) {
      EXPECT_LT(transfer.relative, 1e-10) << "delta = " << delta << ", omega = " << transfer.omega;
    }
  }
  EXPECT_GE(stable, 3);  // the robustness claim is exercised, not vacuous
}

TEST(Regulation, RejectsAPlantDisturbanceThroughBd) {
  const Scenario scenario = LoadScenarioText(
      Edited("  reference: [\"1 + sin(0.5*t)\"]", "  reference: [\"1 + sin(0.5*t)\"]\n  disturbance: [\"0.3\"]\n  Bd: [0, 1]"),
      "bd.yaml");
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification->ok()) << prepared.verification->Summary();
  simulation::ClosedLoop loop = simulation::AssembleScenarioLoop(scenario, prepared, Plugins());
  ASSERT_EQ(loop.B_ex.cols(), 3);  // d_u, r, d_p
  for (const auto& transfer : analysis::RegulationTransfers(loop)) EXPECT_LT(transfer.relative, 1e-10);
}

TEST(Regulation, RefusesAFrequencyAtATransmissionZero) {
  // A damped string whose output is the velocity z_t(0): G(s) = s N(s)/D(s) vanishes at s = 0, so
  // no constant reference can be tracked; at omega = 2 it can.
  const std::string text = R"(
plant: {E: [[0, 1], [-1, 0]], F: [0, 1], G: [[1, 0]], w0: [1, 0]}
pde:
  plugin: damped_wave
  role: actuator
  resolution: 100
  parameters: {length: 1, speed: 1, damping: 0.5, left_boundary: damped, input: dirichlet, output: velocity}
regulation: {frequencies: [FREQUENCY], reference: ["1"]}
design: {method: sylvester, type: state, controller: {poles: [POLES]}}
)";
  const auto with = [&](const std::string& frequency, const std::string& poles) {
    std::string scenario = text;
    scenario.replace(scenario.find("FREQUENCY"), 9, frequency);
    scenario.replace(scenario.find("POLES"), 5, poles);
    return LoadScenarioText(scenario, "string.yaml");
  };
  try {
    Prepare(with("0", "-1, -1.5, -2"));
    FAIL() << "a reference at the transmission zero s = 0 was accepted";
  } catch (const DesignError& error) {
    EXPECT_THAT(error.what(), HasSubstr("cannot be regulated at the frequency omega = 0"));
    EXPECT_THAT(error.what(), HasSubstr("PBH margin"));
  }
  const auto regulated = Prepare(with("2", "-1, -1.5, -2, -2.5"));
  EXPECT_TRUE(regulated.verification->ok()) << regulated.verification->Summary();
}

TEST(Regulation, AReferenceNotFiniteAtTheStartIsRefusedBeforeAnythingIsWritten) {
  const Scenario scenario = LoadScenarioText(Edited("[\"1 + sin(0.5*t)\"]", "[\"1/t\"]"), "inf.yaml");
  const std::filesystem::path output =
      std::filesystem::temp_directory_path() / ("pdeode_regulation_" + std::to_string(::getpid()) + ".h5");
  std::filesystem::remove(output);
  simulation::RunOptions options;
  options.output = output;
  try {
    simulation::RunScenario(scenario, Plugins(), options, Quiet());
    ADD_FAILURE() << "a reference 1/t was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("regulation.reference[0]"));
    EXPECT_THAT(error.what(), HasSubstr("not finite at t = 0"));
  }
  EXPECT_FALSE(std::filesystem::exists(output));
  std::filesystem::remove(output);
}

std::string PlateAlone() {
  std::ifstream in(std::string(PDEODE_SOURCE_DIR) + "/scenarios/regulation_plate_alone.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RegulationOfAPdeAlone, ThePlateTracksItsReferencesFromRest) {
  // RORPack's heat_2d_1 reaches ||e(16)|| = 2.75e-3 on its 961-state modal model; at 40 x 40
  // cells (the shipped scenario has 100 x 100) the loop's decay -0.714 leaves far less.
  const Scenario scenario = LoadScenarioText(PlateAlone(), "regulation_plate_alone.yaml", {"pde.resolution=40"});
  ASSERT_FALSE(scenario.plant.given);
  const auto prepared = Prepare(scenario);
  EXPECT_EQ(prepared.problem.plant.states(), 6);  // the internal model alone: 2 outputs x (1 + 2)
  ASSERT_TRUE(prepared.verification.has_value());
  EXPECT_TRUE(prepared.verification->ok()) << prepared.verification->Summary();
  for (const auto& transfer : prepared.verification->regulation) EXPECT_LT(transfer.relative, 1e-10);
  const std::filesystem::path output =
      std::filesystem::temp_directory_path() / ("pdeode_plate_alone_" + std::to_string(::getpid()) + ".h5");
  simulation::RunOptions options;
  options.output = output;
  options.force = true;
  options.prepared = &prepared;
  const auto result = simulation::RunScenario(scenario, Plugins(), options, Quiet());
  std::filesystem::remove(output);
  ASSERT_TRUE(result.regulation.has_value());
  EXPECT_NEAR(result.metrics.initial_norm, std::sqrt(2.0), 1e-12);  // e(0) = -r(0) = (1, -1)
  EXPECT_LT(result.metrics.final_norm, 2.7e-3);
  EXPECT_LT(result.regulation->peak_error, 1.5);
}

TEST(RegulationOfAPdeAlone, AVerificationBesideTheSimulationWritesTheSameFile) {
  // `pdeode run` verifies on a second thread while it simulates; the file, verdict and all,
  // must be the one a verification first would have written.
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: nothing runs alongside";
  const Scenario scenario =
      LoadScenarioText(PlateAlone(), "regulation_plate_alone.yaml", {"pde.resolution=40", "simulation.t_end=4"});
  const ScratchFolder scratch("alongside");
  const std::filesystem::path& folder = scratch.path;
  std::vector<std::filesystem::path> files;
  std::vector<std::string> verdicts;
  for (const bool alongside : {false, true, true}) {
    simulation::RunOptions options;
    options.output = folder / (std::to_string(files.size()) + ".h5");
    options.force = true;
    options.verify_alongside = alongside;
    const auto result = simulation::RunScenario(scenario, Plugins(), options, Quiet());
    ASSERT_TRUE(result.verification.has_value());
    verdicts.push_back(result.verification->Summary());
    files.push_back(options.output);
  }
  const H5File first(files[0], H5File::Mode::kReadOnly);
  for (std::size_t k = 1; k < files.size(); ++k) {
    EXPECT_EQ(verdicts[k], verdicts[0]);
    const H5File other(files[k], H5File::Mode::kReadOnly);
    for (const std::string name : {"/trajectory/controller", "/trajectory/internal_model", "/trajectory/u", "/trajectory/regulation_error",
                                   "/verification/eigenvalues", "/verification/distance", "/verification/regulation_transfer"}) {
      const Eigen::MatrixXd x = first.ReadMatrix(name);
      const Eigen::MatrixXd y = other.ReadMatrix(name);
      ASSERT_EQ(x.rows(), y.rows()) << name;
      ASSERT_EQ(x.cols(), y.cols()) << name;
      EXPECT_TRUE((x.array() == y.array()).all()) << name << ": not bit for bit";
    }
  }
}

TEST(RegulationOfAPdeAlone, ARunThatFailsBesideItsVerificationStillStoresTheVerdict) {
  // The verdict may be what explains a failed run: a run stopped during its simulation (here by
  // its progress callback, as Python's Ctrl-C does) waits for the verification and writes it.
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one core: nothing runs alongside";
  const Scenario scenario = LoadScenarioText(PlateAlone(), "regulation_plate_alone.yaml", {"pde.resolution=40"});
  const ScratchFolder scratch("stopped");
  simulation::RunOptions options;
  options.output = scratch.path / "stopped.h5";
  options.verify_alongside = true;
  options.progress = [](double t, double) {
    if (t > 2.0) throw std::runtime_error("stopped at t = 2");
  };
  EXPECT_THROW(simulation::RunScenario(scenario, Plugins(), options, Quiet()), std::runtime_error);
  const H5File file(options.output, H5File::Mode::kReadOnly);
  EXPECT_GT(file.ReadMatrix("/verification/eigenvalues").size(), 0);
  const RunRecord record = ReadRunRecord(options.output);
  EXPECT_EQ(record.state, RunRecord::State::kFailed);
  EXPECT_THAT(record.message, HasSubstr("stopped at t = 2"));
}

TEST(RegulationOfAPdeAlone, RefusesWhatNeedsAPlant) {
  const auto refused = [](const std::string& text, const std::string& message) {
    SCOPED_TRACE(message);
    try {
      const Scenario scenario = LoadScenarioText(text, "alone.yaml");
      Prepare(scenario);
      ADD_FAILURE() << "accepted";
    } catch (const Error& error) {  // InputError at a key, or DesignError for backstepping
      EXPECT_THAT(error.what(), HasSubstr(message));
    }
  };
  std::string text = PlateAlone();
  refused(text.replace(text.find("method: sylvester"), 17, "method: backstepping"), "backstepping compensates a PDE");
  text = PlateAlone();
  refused(text.replace(text.find("  reference:"), 0, "  output: {G: [[1]]}\n"), "there is no plant");
  text = PlateAlone();
  refused(text.replace(text.find("  reference:"), 0, "  disturbance: [\"1\"]\n  Bd: [1]\n"), "there is no plant");
  text = PlateAlone();
  refused(text.replace(text.find("regulation:"), 11, "unregulated:"), "unknown key");
  // Without a regulation section a plant is required, as before.
  text = ShippedScenario();
  const auto plant = text.find("plant:");
  text.erase(plant, text.find("pde:") - plant);
  const auto regulation = text.find("regulation:");
  text.erase(regulation, text.find("design:") - regulation);
  refused(text, "missing required key 'plant'");
}

TEST(Regulation, AMimoOutputFeedbackRegulates) {
  // Two inputs, two regulated outputs (the rod as a two-port), output feedback: the observer's
  // rank-36 update makes the shifted Woodbury capacitance singular at the first shift.
  const std::string text = R"yaml(
plant: {E: [[-1, 0], [0, -2]], F: [[1, 0], [0, 1]], G: [[1, 0], [0, 1]]}
pde: {plugin: heat_two_port, role: actuator, resolution: 60}
regulation: {frequencies: [0, 1], reference: ["1", "sin(t)"]}
design:
  method: sylvester
  type: output
  controller: {poles: [-0.5, -0.6, -0.7, -0.8, -0.9, -1, -1.1]}
  observer: {poles: [-1, -1.1, -1.2, -1.3, -1.4, -1.5, -1.6]}
)yaml";
  const auto prepared = Prepare(LoadScenarioText(text, "two_port.yaml"));
  ASSERT_TRUE(prepared.verification.has_value());
  EXPECT_TRUE(prepared.verification->ok()) << prepared.verification->Summary();
  ASSERT_EQ(prepared.verification->regulation.size(), 2u);
  for (const auto& transfer : prepared.verification->regulation) EXPECT_LT(transfer.relative, 1e-10);
}

TEST(Regulation, APlacementThatLandsElsewhereIsRefusedAtThePoles) {
  // Five frequencies and one input: E1 has nine eigenvalues on the imaginary axis and twelve
  // closely spaced poles are asked for; the placement reaches others (up to 0.08 away), which
  // must not be promised as the requested poles.
  const Scenario scenario = LoadScenarioText(
      ShippedScenario(), "many.yaml",
      {"regulation.frequencies=[0, 0.5, 1, 1.5, 2]",
       "design.controller.poles=[-0.5,-0.51,-0.52,-0.53,-0.54,-0.55,-0.56,-0.57,-0.58,-0.59,-0.6,-0.61]",
       "design.observer.poles=[-1,-1.1,-1.2,-1.3,-1.4,-1.5,-1.6,-1.7,-1.8,-1.9,-2,-2.1]"});
  try {
    Prepare(scenario);
    FAIL() << "a placement far from the requested poles was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("design.controller.poles"));
    EXPECT_THAT(error.what(), HasSubstr("instead of the requested poles"));
  }
}

std::string RodScenario() {
  std::ifstream in(std::string(PDEODE_SOURCE_DIR) + "/scenarios/regulation_rod_rorpack.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RegulationAtAnUndrivenInput, TheDesignSeesTheDrivenInputsAndTheLoopTheRest) {
  const auto prepared = Prepare(LoadScenarioText(RodScenario(), "rod.yaml"));
  // The plugin has three inputs (two intervals, the flux at x = 0); the design sees two.
  ASSERT_TRUE(prepared.inputs.has_value());
  EXPECT_EQ(prepared.plugin_model->Info().input_names.size(), 3u);
  EXPECT_EQ(prepared.pde->inputs(), 2);
  EXPECT_EQ(prepared.model->TransferFunction({0, 1}).cols(), 2);
  const Eigen::MatrixXcd full = prepared.plugin_model->TransferFunction({0, 1});
  EXPECT_EQ((prepared.model->TransferFunction({0, 1}) - full.leftCols(2)).norm(), 0.0);
  // The loop: q = [d_u (2); r (2); d_z (1)], d_z entering the PDE's rows through B_h's third column.
  ASSERT_TRUE(prepared.verification.has_value());
  EXPECT_TRUE(prepared.verification->ok()) << prepared.verification->Summary();
  ASSERT_EQ(prepared.verification->regulation.size(), 5u);
  for (const auto& transfer : prepared.verification->regulation) EXPECT_LT(transfer.relative, 1e-10);
  DiscreteSystem simulated;
  const auto loop = simulation::AssembleScenarioLoop(LoadScenarioText(RodScenario(), "rod.yaml"), prepared, Plugins(),
                                                     &simulated);
  ASSERT_TRUE(loop.regulation.has_value());
  EXPECT_EQ(loop.regulation->pde_disturbances, 1);
  ASSERT_EQ(loop.B_ex.cols(), 5);
  const Eigen::VectorXd expected = Eigen::MatrixXd(prepared.plugin_model->Discretize(100).B).col(2);
  const auto& z = loop.Block("z");
  const Eigen::VectorXd column = Eigen::MatrixXd(loop.B_ex).col(4);
  EXPECT_EQ((column.segment(z.offset, expected.size()) - expected).norm(), 0.0);
  EXPECT_EQ(column.norm(), expected.norm());  // nowhere else: the controller does not see d_z
}

TEST(RegulationAtAnUndrivenInput, TheFluxIsRejectedOnlyWithItsFrequency) {
  // Over 24 s (the closed loop decays at 1.5): with the frequency 1 of the flux 6 cos t in the
  // internal model the error's last period is below 1e-5 (measured 5.5e-7); without it the loop
  // is as stable but the error stays of the disturbance's size (measured 12.9).
  const auto steady_state_error = [](const std::vector<std::string>& overrides) {
    const Scenario scenario = LoadScenarioText(RodScenario(), "rod.yaml", overrides);
    const auto dir = std::filesystem::temp_directory_path() / ("pdeode_rod_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    simulation::RunOptions options;
    options.output = dir / "rod.h5";
    options.force = true;
    const auto result = simulation::RunScenario(scenario, Plugins(), options, Quiet());
    std::filesystem::remove_all(dir);
    EXPECT_TRUE(result.verification.has_value() && result.verification->ok());
    return result.regulation ? result.regulation->steady_state_error : -1.0;
  };
  EXPECT_LT(steady_state_error({"simulation.t_end=24"}), 1e-5);
  EXPECT_GT(steady_state_error(
                {"simulation.t_end=24", "regulation.frequencies=[0, 2, 3, 6]",
                 "design.controller.poles=[-1.5, -1.6, [-1.5, 2], [-1.5, -2], [-1.6, 2], [-1.6, -2], [-1.5, 3], "
                 "[-1.5, -3], [-1.6, 3], [-1.6, -3], [-1.5, 6], [-1.5, -6], [-1.6, 6], [-1.6, -6]]",
                 "design.observer.poles=[-3, -3.2, [-3, 2], [-3, -2], [-3.2, 2], [-3.2, -2], [-3, 3], [-3, -3], "
                 "[-3.2, 3], [-3.2, -3], [-3, 6], [-3, -6], [-3.2, 6], [-3.2, -6]]"}),
            1.0);
}

TEST(RegulationAtAnUndrivenInput, BadListsAreRefusedAtTheirKey) {
  const auto refused_at_read = [](const std::string& from, const std::string& to, const std::string& message) {
    std::string text = RodScenario();
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      LoadScenarioText(text, "bad.yaml");
      ADD_FAILURE() << to << ": accepted";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(message)) << to;
      EXPECT_THAT(error.what(), HasSubstr("bad.yaml:")) << to;
    }
  };
  refused_at_read("inputs: [3]", "inputs: [3, 3]", "listed twice");
  refused_at_read("inputs: [3]", "inputs: [0]", "expected the number of a PDE input");
  refused_at_read("inputs: [3]", "inputs: [2, 3]", "1 signal(s) for 2 input(s)");
  refused_at_read("inputs: [3]", "input: [3]", "unknown key");
  const auto refused_at_design = [](const std::vector<std::string>& overrides, const std::string& message) {
    const Scenario scenario = LoadScenarioText(RodScenario(), "bad.yaml", overrides);
    try {
      Prepare(scenario);
      ADD_FAILURE() << message << ": accepted";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(message));
      EXPECT_THAT(error.what(), HasSubstr("regulation.pde_disturbance.inputs"));
    }
  };
  refused_at_design({"regulation.pde_disturbance.inputs=[4]"}, "there is no input 4");
  refused_at_design({"regulation.pde_disturbance.inputs=[1, 2, 3]", "regulation.pde_disturbance.signals=[\"0\", \"0\", \"0\"]"},
                    "the controller needs one to drive");
}

TEST(Regulation, AnLqrWeightGivenAsANumberIsThatMultipleOfTheIdentity) {
  const std::string identity7 = "[[1,0,0,0,0,0,0],[0,1,0,0,0,0,0],[0,0,1,0,0,0,0],[0,0,0,1,0,0,0],[0,0,0,0,1,0,0],"
                                "[0,0,0,0,0,1,0],[0,0,0,0,0,0,1]]";
  const auto gain = [&](const std::string& q) {
    const Scenario scenario = LoadScenarioText(
        R"yaml(
plant: {E: [[-1, 0], [0, -2]], F: [[1, 0], [0, 1]], G: [[1, 0], [0, 1]]}
pde: {plugin: heat_two_port, role: actuator, resolution: 40}
regulation: {frequencies: [0, 1], reference: ["1", "sin(t)"]}
design: {method: sylvester, type: state, controller: {lqr: {Q: )yaml" + q + R"yaml(, R: 2}}}
)yaml",
        "lqr.yaml");
    const auto prepared = Prepare(scenario);
    // State feedback: u = D x with x = [w; η; z_h], the gain's image in the cascade's coordinates.
    return Eigen::MatrixXd(prepared.design->realization.Input(synthesis::Signal::kCascadeState)->D);
  };
  const std::string scaled = "[[3,0,0,0,0,0,0],[0,3,0,0,0,0,0],[0,0,3,0,0,0,0],[0,0,0,3,0,0,0],[0,0,0,0,3,0,0],"
                             "[0,0,0,0,0,3,0],[0,0,0,0,0,0,3]]";
  const Eigen::MatrixXd from_number = gain("3");
  ASSERT_EQ(from_number.rows(), 2);
  EXPECT_EQ((from_number - gain(scaled)).norm(), 0.0);
  EXPECT_GT((from_number - gain(identity7)).norm(), 1e-3);  // and the number is not ignored
  try {
    gain("-1");
    ADD_FAILURE() << "a negative weight was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("must be >= 0"));
  }
}

struct Refusal {
  std::string from, to, message;
};

TEST(Regulation, BadSectionsAreRefusedAtTheirKey) {
  const std::vector<Refusal> read_time = {
      {"frequencies: [0, 0.5]", "frequencies: [0, 0.5, 0.5]", "listed twice"},
      {"frequencies: [0, 0.5]", "frequencies: [-1]", "expected a frequency omega >= 0"},
      {"frequencies: [0, 0.5]", "frequencies: []", "at least one frequency"},
      {"frequencies: [0, 0.5]", "frequencies: 0", "expected a list of frequencies"},
      {"frequencies: [0, 0.5]", "frequencies: [0, 0.5, 0.5000000001]", "closer than 1e-6"},
      {"frequencies: [0, 0.5]", "frequencies: [0, 1e-12]", "closer than 1e-6"},
      {"frequencies: [0, 0.5]", "frequencies: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24]",
       "at most 24"},
      {"frequencies: [0, 0.5]", "frequencies: [.inf]", "frequencies[0]"},
      {"reference: [\"1 + sin(0.5*t)\"]", "reference: [\"1 + \"]", "regulation.reference"},
      {"reference: [\"1 + sin(0.5*t)\"]", "disturbance: [\"1\"]", "need 'Bd'"},
      {"reference: [\"1 + sin(0.5*t)\"]", "Bd: [0, 1]", "Bd without 'disturbance'"},
      {"reference: [\"1 + sin(0.5*t)\"]", "gain: 2", "unknown key"},
      {"role: actuator", "role: sensor", "regulation is for actuator cascades"},
  };
  for (const auto& refusal : read_time) {
    SCOPED_TRACE(refusal.to);
    try {
      LoadScenarioText(Edited(refusal.from, refusal.to), "bad.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(refusal.message));
      EXPECT_THAT(error.what(), HasSubstr("bad.yaml:"));
    }
  }
  const std::vector<Refusal> bind_time = {
      {"reference: [\"1 + sin(0.5*t)\"]", "reference: [\"1\", \"2\"]", "2 references for 1 regulated output"},
      {"reference: [\"1 + sin(0.5*t)\"]", "output: {G: [[1, 0], [0, 1]]}", "2 regulated outputs but the PDE has 1 input"},
      {"reference: [\"1 + sin(0.5*t)\"]", "output: {G: [[1, 0, 0]]}", "regulation.output.G must be p_r x n = 1 x 2"},
      {"reference: [\"1 + sin(0.5*t)\"]", "disturbance: [\"1\"]\n  Bd: [[0, 1], [1, 0]]", "regulation.Bd must be"},
  };
  for (const auto& refusal : bind_time) {
    SCOPED_TRACE(refusal.to);
    const Scenario scenario = LoadScenarioText(Edited(refusal.from, refusal.to), "bad.yaml");
    try {
      Prepare(scenario);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(refusal.message));
      EXPECT_THAT(error.what(), HasSubstr("bad.yaml:"));
    }
  }
}

}  // namespace
}  // namespace pdeode
