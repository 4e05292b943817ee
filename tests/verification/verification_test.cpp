// The check after every design (analysis/verification.h) on the loops it must judge:
//  - Example 5.1 (Theorem 3.7 with the rod's eigenvalue 0 moved into the ODE): verdict ok, the
//    spectral abscissa −0.5, and along generator_scale the abscissae of an independent scipy
//    computation of the paper's controller with its PDE copy restricted to range(I − V Uᵀ)
//    (tests/simulation/example51_spectrum_reference.py);
//  - every controller state of Example 5.1 decays (the copy's component along the moved mode
//    used to integrate u and settle at a constant);
//  - the test plugin lumped_mass_rod with the correct input coupling ⟨B, ψ⟩ = 1/(ℓ + m) passes
//    silently; with the deliberately wrong 1/ℓ, `design` and `run` warn and name the coupling,
//    and --strict refuses (exit 2, no run file). Reference decay rates 0.5 and 0.2673914228
//    (tests/verification/lumped_mass_rod_reference.py, a dense scipy design).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pdeode/analysis/spectrum.h"
#include "pdeode/analysis/verification.h"
#include "pdeode/batch/summary.h"
#include "pdeode/core/logging.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/simulation/run.h"
#include "pdeode/storage/h5_file.h"
#include "tests/simulation/sim_test_util.h"

namespace pdeode::testing {
namespace {

using simulation::testing::CliResult;
using simulation::testing::RunCli;

PluginRegistry& Registry() {
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry(nullptr);
    r->ScanFolder(PDEODE_TEST_PLUGIN_DIR);
    r->ScanFolder(VERIFICATION_PLUGIN_DIR);
    return r;
  }();
  return *registry;
}

std::string Ex51() { return std::string(PDEODE_SOURCE_DIR) + "/scenarios/natarajan_ex51.yaml"; }
std::string Rod() { return std::string(PDEODE_TEST_DATA_DIR) + "/data/lumped_mass_rod.yaml"; }
std::string RodText() {
  std::ifstream in(Rod());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

simulation::PreparedDesign Prepare(const Scenario& scenario) {
  return simulation::PrepareDesign(scenario, Registry(), GetLogger("pdeode.verification_test"));
}

double Abscissa(const Scenario& scenario, const simulation::PreparedDesign& prepared) {
  const auto loop = simulation::AssembleScenarioLoop(scenario, prepared, Registry());
  return analysis::SpectralAbscissa(analysis::ClosedLoopEigenvalues(analysis::DecisiveMatrix(loop).Assembled()));
}

TEST(Verification, Example51IsOkWithAbscissaMinusOneHalf) {
  const Scenario scenario = LoadScenario(Ex51());
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification);
  const auto& verification = *prepared.verification;
  EXPECT_EQ(verification.verdict, "ok") << verification.Summary();
  EXPECT_TRUE(verification.findings.empty());
  // σ(E1 + (ΠB1 + J1) K) = σ(E + L G) = {−0.5, −1, −1.5}: six targets; the discrete loop differs
  // from the exact design by O(h²) ≈ 1e-4 at N = 200.
  EXPECT_EQ(verification.targets.size(), 6u);
  EXPECT_NEAR(verification.spectral_abscissa, -0.5, 1e-3);
  // No eigenvalue at 0: the loop has 2 + 201 + 2 + 201 states, none of them undriven.
  EXPECT_EQ(verification.eigenvalues.size(), 406);
  for (Eigen::Index i = 0; i < verification.eigenvalues.size(); ++i) {
    EXPECT_GT(std::abs(verification.eigenvalues(i)), 0.4) << "eigenvalue " << verification.eigenvalues(i);
  }
}

// The rod's own spectrum (201 states) is taken by shift-invert Arnoldi for a parabolic plugin
// (VerificationOptions::parabolic_pde_dense_limit): its stable part's abscissa is the dense
// spectrum's, the moved mode at 0 taken out.
TEST(Verification, ParabolicPdeAbscissaByArnoldiIsTheDenseOne) {
  const Scenario scenario = LoadScenario(Ex51());
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification);
  const Eigen::VectorXcd all = analysis::ClosedLoopEigenvalues(prepared.pde->discrete().A);
  ASSERT_EQ(all.size(), 201);
  Eigen::Index moved = 0;
  (all.array().abs()).minCoeff(&moved);
  EXPECT_LT(std::abs(all(moved)), 1e-8);
  double dense = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < all.size(); ++i) {
    if (i != moved) dense = std::max(dense, all(i).real());
  }
  EXPECT_NEAR(prepared.verification->pde_abscissa, dense, 1e-9 * std::abs(dense));
  EXPECT_NEAR(dense, -M_PI * M_PI, 1e-2 * M_PI * M_PI);  // the rod's second Neumann mode, -pi^2 (a = 1)
}

/// The loop of a plate scenario at `cells`, which must keep `rank` gain terms factored.
simulation::ClosedLoop PlateLoop(const std::string& scenario_name, int cells, Eigen::Index rank) {
  const Scenario scenario = LoadScenario(std::string(PDEODE_SOURCE_DIR) + "/scenarios/" + scenario_name + ".yaml",
                                         {"pde.resolution=" + std::to_string(cells)});
  const auto prepared = Prepare(scenario);
  auto loop = simulation::AssembleScenarioLoop(scenario, prepared, Registry());
  EXPECT_EQ(loop.A.rank(), rank);
  return loop;
}

/// Every computed eigenvalue lies within `tolerance` (relative) of one of `reference`.
void ExpectAmong(const Eigen::VectorXcd& computed, const Eigen::VectorXcd& reference, double tolerance) {
  for (Eigen::Index i = 0; i < computed.size(); ++i) {
    const double nearest = (reference.array() - computed(i)).abs().minCoeff();
    EXPECT_LT(nearest, tolerance * std::max(1.0, std::abs(computed(i)))) << "eigenvalue " << computed(i);
  }
  EXPECT_NEAR(analysis::SpectralAbscissa(computed), analysis::SpectralAbscissa(reference), tolerance);
}

TEST(Verification, PlateLoopsKeepTheirGainTermsFactoredAndShiftInvertSeesTheAssembledLoop) {
  // Shift-invert Arnoldi through Woodbury is forced by a dense limit of 0.
  // RORPack's plate at 24 x 24 cells, state feedback: the input segment's 13 nodes make the feed
  // of u (13 rows as long as the state) larger than the loop's sparse part: rank 1. Its
  // eigenvalues near the shift are simple, and the dense spectrum of the assembled loop holds
  // them to rounding times their condition.
  const auto rorpack = PlateLoop("heat_plate_rorpack", 24, 1);
  std::string how;
  const Eigen::VectorXcd near = analysis::DecisiveEigenvalues(rorpack.A, 18, 0.5, 0, &how);
  // The solves by the loop's structure: the plate's 625 nodes one block, the ODE's states coupling.
  EXPECT_NE(how.find("by the loop's blocks: 1 block of 625 states (Cholesky)"), std::string::npos) << how;
  ExpectAmong(near, analysis::ClosedLoopEigenvalues(rorpack.A.Assembled()), 1e-9);
  // Example 5.1 through the plate at 48 x 24: B K, L C and the feed of u are kept (rank 3). The
  // loop holds the poles of K and of L, −0.5, −1, −1.5, twice, 1e-4 apart: such a pair moves
  // like the square root of a perturbation, so the dense QR of the assembled loop (backward
  // error ε‖A‖, ‖A‖ ≈ 1e4) places them only to about 1e-4. The reference is the same Arnoldi
  // with KLU on the assembled loop, which differs only in how the solves are done; 1e-6 ≈ √ε.
  const auto ex51 = PlateLoop("heat_plate_ex51", 48, 3);
  const Eigen::VectorXcd factored = analysis::DecisiveEigenvalues(ex51.A, 18, 0.5, 0, &how);
  // The plate and the observer's copy of it: one factorization for both.
  EXPECT_NE(how.find("by the loop's blocks: 2 blocks of 1225 states (Cholesky)"), std::string::npos) << how;
  const Eigen::VectorXcd assembled = analysis::DecisiveEigenvalues(ex51.A.Assembled(), 18, 0.5, 0, &how);
  EXPECT_EQ(how.find("Woodbury"), std::string::npos) << how;
  ExpectAmong(factored, assembled, 1e-6);
}

TEST(Verification, Example51AlongGeneratorScaleMatchesTheProjectedPaperController) {
  // scipy: the paper's Σ_c with z̃ ∈ range(P) in an orthonormal basis, its gains from the discrete
  // Π_h B_h (pdeode's from the exact ΠB1: K differs in the 6th digit, so 1e-5 on the abscissa).
  const std::vector<std::pair<double, double>> reference = {
      {-0.9, -0.0688155}, {-0.942, -0.00113872}, {-0.95, 0.0145019}, {-0.99, -0.00190838},
      {0.5, -0.276341},   {10.0, -0.224945}};
  const Scenario scenario = LoadScenario(Ex51());
  const auto prepared = Prepare(scenario);
  for (const auto& [delta, expected] : reference) {
    Scenario moved = scenario;
    moved.perturb.generator_scale = delta;
    EXPECT_NEAR(Abscissa(moved, prepared), expected, 1e-5) << "delta = " << delta;
  }
}

TEST(Verification, Example51ControllerStatesDecay) {
  // The rod starts at z = 1 (and w = 0): the controller's copy must follow the rod down, not keep
  // a constant component along the moved mode.
  const ScratchDir scratch;
  const auto file = scratch / "ex51.h5";
  simulation::testing::RunOk(Ex51(), file, {"plant.w0=[0, 0]", "simulation.initial_profiles.z=1"});
  const H5File h5(file, H5File::Mode::kReadOnly);
  const Eigen::MatrixXd controller = h5.ReadMatrix("/trajectory/controller");
  const Eigen::VectorXd t = h5.ReadMatrix("/trajectory/t").col(0);
  ASSERT_EQ(controller.cols(), 2 + 201);
  double peak = 0.0;
  for (Eigen::Index row = 0; row < controller.rows(); ++row) peak = std::max(peak, controller.row(row).norm());
  const Eigen::Index last = controller.rows() - 1, middle = last / 2;
  const double final_norm = controller.row(last).norm(), middle_norm = controller.row(middle).norm();
  std::printf("[verification] controller state: peak %.3e, |x_c(%g)| = %.3e, |x_c(%g)| = %.3e\n", peak,
              t(middle), middle_norm, t(last), final_norm);
  ASSERT_GT(peak, 1e-2);
  // The closed-loop rate is 0.5 with double poles (t e^{−t/2} decays at about 0.39 over [10, 20]):
  // the observed slope over the second half lies between 0.3 and 0.6. A copy that kept its
  // moved-mode component would level off (rate → 0).
  const double rate = std::log(middle_norm / final_norm) / (t(last) - t(middle));
  EXPECT_GT(rate, 0.3);
  EXPECT_LT(rate, 0.6);
  EXPECT_LT(final_norm, 2e-2 * peak);
  // The copy's mean (its component along the constant mode) returns to zero with the rest.
  const Eigen::VectorXd copy = controller.row(last).tail(201).transpose();
  EXPECT_LT(std::abs(copy.mean()), 2e-2 * peak) << "mean of the controller's rod copy at t = 20";
}

TEST(Verification, CorrectUnstableModeCouplingPassesSilently) {
  const Scenario scenario = LoadScenario(Rod());
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification);
  EXPECT_EQ(prepared.verification->verdict, "ok") << prepared.verification->Summary();
  EXPECT_NEAR(prepared.verification->spectral_abscissa, -0.5, 1e-3);
}

TEST(Verification, WrongUnstableModeCouplingIsNamed) {
  const Scenario scenario = LoadScenario(Rod(), {"pde.parameters.wrong_coupling=true"});
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification);
  const auto& verification = *prepared.verification;
  EXPECT_EQ(verification.verdict, "missed");
  // scipy's dense design with c = 1: decay rate 0.2673914228 (pdeode's K uses the exact ΠB1, the
  // reference the discrete Π_h B_h: they differ by O(h²)).
  EXPECT_NEAR(verification.spectral_abscissa, -0.2673914228, 2e-4);
  std::string findings;
  for (const auto& finding : verification.findings) findings += finding + "\n";
  EXPECT_NE(findings.find("lies right of the promised spectral abscissa -0.5"), std::string::npos) << findings;
  EXPECT_NE(findings.find("input coupling <B, psi> = 1 of the mode at 0"), std::string::npos) << findings;
  EXPECT_NE(findings.find("U^T B_h = 0.666667"), std::string::npos) << findings;
}

TEST(Verification, SensorRodWithAnUnstableModeIsObservedAndSimulated) {
  // The error dynamics of Theorem 4.4 with the rod's eigenvalue 0 moved into the ODE:
  // σ(E1 + L (C1Π + J1)) = {−0.5, −1, −1.5} ∪ σ(A_s), A_s the rod's stable part (first
  // eigenvalue −π², O(h²) off at N = 100); the simulated error decays at the slowest, 0.5.
  const Scenario scenario = LoadScenario(std::string(PDEODE_TEST_DATA_DIR) + "/data/sensor_rod.yaml");
  const auto prepared = Prepare(scenario);
  ASSERT_TRUE(prepared.verification);
  EXPECT_EQ(prepared.verification->verdict, "ok") << prepared.verification->Summary();
  EXPECT_NEAR(prepared.verification->spectral_abscissa, -0.5, 1e-3);
  EXPECT_NEAR(prepared.verification->pde_abscissa, -M_PI * M_PI, 1e-2);
  const ScratchDir scratch;
  const auto file = scratch / "sensor.h5";
  simulation::testing::RunOk(std::string(PDEODE_TEST_DATA_DIR) + "/data/sensor_rod.yaml", file, {});
  const H5File h5(file, H5File::Mode::kReadOnly);
  const Eigen::MatrixXd error = h5.ReadMatrix("/trajectory/error");
  const Eigen::VectorXd t = h5.ReadMatrix("/trajectory/t").col(0);
  const Eigen::Index last = error.rows() - 1, middle = last / 2;
  const double rate = std::log(error.row(middle).norm() / error.row(last).norm()) / (t(last) - t(middle));
  std::printf("[verification] sensor rod: error decay rate over [%g, %g]: %.6f\n", t(middle), t(last), rate);
  EXPECT_NEAR(rate, 0.5, 0.05);
}

TEST(Verification, GallopingCableMovesTwoComplexPairsAndDecays) {
  // scenarios/galloping_cable.yaml: the Kelvin–Voigt cable with d < 0 has the unstable pairs
  // λ² + (d + βκ²) λ + κ² = 0, κ = π/2, 3π/2 (numpy.roots in
  // tests/plugins/galloping_cable_reference.py): 0.2753259889972766 ± 1.546478806856082i and
  // 0.07793390097548943 ± 4.711744497479655i. They are moved into the ODE (4 real states), the
  // discrete loop has the placed poles at second order, and the run decays.
  const std::string file = std::string(PDEODE_SOURCE_DIR) + "/scenarios/galloping_cable.yaml";
  const std::complex<double> exact[] = {{0.2753259889972766, 1.546478806856082},
                                        {0.07793390097548943, 4.711744497479655}};
  std::vector<double> worst;
  for (const int n : {100, 200}) {
    const Scenario scenario = LoadScenario(file, {"pde.resolution=" + std::to_string(n)});
    const auto prepared = Prepare(scenario);
    const auto& modes = prepared.pde->moved_modes();
    ASSERT_EQ(modes.size(), 2u);
    ASSERT_EQ(prepared.pde->moved_states(), 4);
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_TRUE(modes[j].pair());
      EXPECT_LT(std::abs(modes[j].lambda() - exact[j]), 1e-12) << j;
      // The discrete eigenvalue the framework projected on: O(h²) from the exact one (the
      // plugin's own test measures order 2.00; at N = 100, h² ≈ 1e-4 times an O(1) constant).
      const std::complex<double> discrete = prepared.pde->discrete_mode_eigenvalues()(prepared.pde->mode_offset(j));
      EXPECT_LT(std::abs(discrete - exact[j]), 2e-3 * (100.0 / n) * (100.0 / n)) << "N = " << n << ", mode " << j;
    }
    ASSERT_TRUE(prepared.verification);
    EXPECT_EQ(prepared.verification->verdict, "ok") << prepared.verification->Summary();
    // The slowest eigenvalue is the cable's third mode, left in place: −0.3168502750680848
    // exactly (the reference script), O(h²) off on the grid.
    EXPECT_NEAR(prepared.verification->spectral_abscissa, -0.3168502750680848, 2e-3);
    double distance = 0.0;
    for (const auto& target : prepared.verification->targets) distance = std::max(distance, target.distance);
    worst.push_back(distance);
  }
  std::printf("[verification] galloping cable: worst placed-pole distance %.2e (N=100), %.2e (N=200)\n",
              worst[0], worst[1]);
  EXPECT_LT(worst[1], 0.35 * worst[0]);  // second order: a ratio of 4 up to round-off
  const ScratchDir scratch;
  const auto run_file = scratch / "galloping.h5";
  simulation::testing::RunOk(file, run_file, {"pde.resolution=100"});
  const H5File h5(run_file, H5File::Mode::kReadOnly);
  const Eigen::MatrixXd w = h5.ReadMatrix("/trajectory/w");
  EXPECT_LT(w.row(w.rows() - 1).norm(), 1e-3 * w.row(0).norm());
}

std::vector<std::string> RodArgs(const std::string& command, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"--plugin-path", VERIFICATION_PLUGIN_DIR, command, Rod()};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(VerificationCli, DesignAndRunWarnAndStrictRefuses) {
  const ScratchDir scratch;
  const std::string wrong = "pde.parameters.wrong_coupling=true";
  const CliResult good = RunCli(RodArgs("design", {"--strict"}));
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_NE(good.out.find("verification: ok"), std::string::npos) << good.out;
  EXPECT_EQ(good.err.find("warning"), std::string::npos) << good.err;

  const CliResult design = RunCli(RodArgs("design", {"--set", wrong}));
  EXPECT_EQ(design.exit_code, 0) << design.err;
  EXPECT_NE(design.err.find("warning: verification: likely cause: the plugin's unstable-mode input coupling"),
            std::string::npos) << design.err;

  const CliResult strict = RunCli(RodArgs("design", {"--set", wrong, "--strict"}));
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_NE(strict.err.find("verification (--strict)"), std::string::npos) << strict.err;

  const auto run_file = scratch / "run.h5";
  const CliResult run = RunCli(RodArgs("run", {"--set", wrong, "--set", "simulation.t_end=2", "-o", run_file.string()}));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("warning: verification"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("verification"), std::string::npos) << run.out;
  EXPECT_EQ(simulation::testing::ReadStringAttribute(run_file, "/verification", "verdict"), "missed");

  const auto strict_file = scratch / "strict.h5";
  const CliResult strict_run = RunCli(RodArgs("run", {"--set", wrong, "--strict", "-o", strict_file.string()}));
  EXPECT_EQ(strict_run.exit_code, 2) << strict_run.err;
  EXPECT_FALSE(std::filesystem::exists(strict_file)) << "a refused run leaves nothing behind";
}

TEST(VerificationCli, BatchSummaryCarriesTheVerdictAndStrictFailsTheMiss) {
  // The rod scenario swept over the correct and the wrong coupling: without --strict both runs
  // complete and the summary's verification column tells them apart; with --strict the kept run
  // that missed is redone and fails, naming the verification.
  const ScratchDir scratch;
  const auto scenario = scratch / "rod_sweep.yaml";
  std::ofstream(scenario) << RodText() << "sweep:\n  values:\n    pde.parameters.wrong_coupling: [false, true]\n";
  const auto dir = scratch / "batch";
  const std::vector<std::string> args = {"--plugin-path", VERIFICATION_PLUGIN_DIR, "batch", scenario.string(),
                                         "-o", dir.string(), "--set", "simulation.t_end=1"};
  const CliResult lenient = RunCli(args);
  ASSERT_EQ(lenient.exit_code, 0) << lenient.err;
  EXPECT_NE(lenient.out.find("1 run(s) missed"), std::string::npos) << lenient.out;
  const auto verdicts = [&] {
    std::map<std::string, std::pair<std::string, std::string>> by_value;  // value -> (status, verdict)
    for (const auto& row : batch::ReadSummaryCsv(dir / "summary.csv").rows) {
      by_value[row.values.at(0)] = {row.status, row.verification};
    }
    return by_value;
  };
  auto rows = verdicts();
  EXPECT_EQ(rows["false"], (std::pair<std::string, std::string>{"complete", "ok"}));
  EXPECT_EQ(rows["true"], (std::pair<std::string, std::string>{"complete", "missed"}));

  std::vector<std::string> strict_args = args;
  strict_args.push_back("--strict");
  const CliResult strict = RunCli(strict_args);
  EXPECT_EQ(strict.exit_code, 1) << strict.err;  // a batch with a failed run
  EXPECT_NE(strict.out.find("verification (--strict)"), std::string::npos) << strict.out;
  rows = verdicts();
  EXPECT_EQ(rows["false"], (std::pair<std::string, std::string>{"complete", "ok"}));
  EXPECT_EQ(rows["true"].first, "failed");
}

// A scenario's own pde.plugin_path serves a batch as it serves run and design (the batch's plan
// looked the plugin up before loading it: "unknown plugin").
TEST(VerificationCli, ABatchLoadsTheScenariosPluginPath) {
  const ScratchDir scratch;
  const auto scenario = scratch / "rod_sweep.yaml";
  {
    std::string yaml = RodText();
    const std::string role = "  role: actuator\n";
    ASSERT_NE(yaml.find(role), std::string::npos);
    yaml.replace(yaml.find(role), role.size(), role + "  plugin_path: [" + std::string(VERIFICATION_PLUGIN_DIR) + "]\n");
    std::ofstream(scenario) << yaml << "sweep:\n  values:\n    pde.parameters.mass: [0.5, 1]\n";
  }
  const auto dir = scratch / "batch";
  const CliResult batch =
      RunCli({"batch", scenario.string(), "-o", dir.string(), "-j", "2", "--set", "simulation.t_end=1"});
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  const auto rows = batch::ReadSummaryCsv(dir / "summary.csv").rows;
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) EXPECT_EQ(row.status, "complete") << row.message;
}

}  // namespace
}  // namespace pdeode::testing
