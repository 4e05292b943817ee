// A multi-channel cascade with a real PDE: scenarios/mimo_heat_two_port.yaml, Example 5.1's
// oscillator behind the heat_two_port rod (m = q = 2). Pi B1 (3 x 2) against an independent
// computation (tests/synthesis/heat_two_port_reference.py: eigen-decomposition of E1 and the
// closed-form G, its stable part at 0 by a contour mean), the discrete Pi_h B_h converging at
// second order, pole placement and LQR placing the loop, and the run decaying at the promised rate.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "synthesis_test_util.h"
#include "tests/simulation/sim_test_util.h"

namespace pdeode::synthesis::testing {
namespace {

std::string Scenario2x2() { return std::string(PDEODE_SOURCE_DIR) + "/scenarios/mimo_heat_two_port.yaml"; }

Cascade PrepareFile(const std::vector<std::string>& overrides = {}, int resolution = 0) {
  Cascade setup{LoadScenario(Scenario2x2(), overrides), PdeModelPtr{}, nullptr};
  setup.model = Registry().CreateModel(setup.scenario.pde.plugin, setup.scenario.pde.parameters, "pde.parameters");
  setup.pde = std::make_unique<DesignPde>(*setup.model, setup.scenario.pde.role,
                                          resolution > 0 ? resolution : setup.scenario.pde.resolution);
  return setup;
}

TEST(MimoCascade, PiBMatchesTheIndependentReference) {
  const auto design = Design(PrepareFile());
  // heat_two_port_reference.py, to 15 digits; the contour quadrature's own error estimate is
  // ~1e-16, so 1e-12 leaves room only for round-off.
  Eigen::MatrixXd expected(3, 2);
  expected << -0.3504746910157247, -0.18665024558321416,
               0.14262479673123818, 0.3120014929533178,
               0.0, 0.0;
  ASSERT_EQ(design.PiB.rows(), 3);
  ASSERT_EQ(design.PiB.cols(), 2);
  EXPECT_LT((design.PiB - expected).cwiseAbs().maxCoeff(), 1e-12) << design.PiB;
  // The moved mode enters through J1 = [0; <B, psi>] = [0, 0; 0, 0; -1, 1] (a = l = 1).
  EXPECT_LT((design.plant.J.bottomRows(1) - Eigen::RowVector2d(-1.0, 1.0)).norm(), 1e-12) << design.plant.J;
}

TEST(MimoCascade, DiscretePiBConvergesAtSecondOrder) {
  double previous = 0.0;
  for (int resolution : {50, 100, 200}) {
    const auto design = Design(PrepareFile({}, resolution));
    const double error = (design.PiB_h - design.PiB).cwiseAbs().maxCoeff();
    if (previous > 0.0) {
      const double order = std::log2(previous / error);
      EXPECT_GT(order, 1.8) << "N = " << resolution << ": error " << error;
    }
    previous = error;
  }
}

TEST(MimoCascade, PolePlacementAndLqrPlaceTheLoop) {
  const auto placed = Design(PrepareFile());
  ASSERT_EQ(placed.K.rows(), 2);
  ASSERT_EQ(placed.K.cols(), 3);
  // σ(E1 + (ΠB1 + J1) K) = {−0.5, −1, −1.5}
  Eigen::VectorXd real = placed.achieved_eigs_K.real();
  std::sort(real.data(), real.data() + real.size());
  EXPECT_NEAR(real(0), -1.5, 1e-9);
  EXPECT_NEAR(real(1), -1.0, 1e-9);
  EXPECT_NEAR(real(2), -0.5, 1e-9);
  EXPECT_LT(placed.achieved_eigs_K.imag().cwiseAbs().maxCoeff(), 1e-9);

  const auto lqr = Design(PrepareFile(
      {"design.controller={lqr: {Q: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], R: [[1, 0], [0, 1]]}}"}));
  ASSERT_EQ(lqr.K.rows(), 2);
  // The LQR gain makes E1 + (ΠB1 + J1) K Hurwitz; check it from the matrices, not the report.
  const Eigen::MatrixXd closed = lqr.plant.E + (lqr.PiB + lqr.plant.J) * lqr.K;
  const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(closed, false).eigenvalues();
  EXPECT_LT(eigenvalues.real().maxCoeff(), 0.0) << eigenvalues;
}

TEST(MimoCascade, TheRunDecaysAtThePromisedRate) {
  const simulation::testing::ScratchDir scratch;
  const auto file = (scratch / "mimo.h5").string();
  const simulation::testing::CliResult result =
      simulation::testing::RunCli({"run", Scenario2x2(), "-o", file, "--strict"});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  const auto lines = simulation::testing::LinesStartingWith(result.out, "verification");
  ASSERT_EQ(lines.size(), 1u) << result.out;
  EXPECT_NE(lines[0].find(" ok: spectral abscissa"), std::string::npos) << lines[0];
}

}  // namespace
}  // namespace pdeode::synthesis::testing
