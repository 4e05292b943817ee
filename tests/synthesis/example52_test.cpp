// Example 5.2 of the paper (oscillator observed through an absorbing-end string) through the
// real damped_wave plugin: C1Π, L, the discrete Π_h against the closed form
// Π w = (f, g), f(x) = [cos(x−1), sin(x−1)] w, g(x) = [−sin(x−1), cos(x−1)] w, and C_h Π_h → C1Π.
// Target numbers: the paper's Example 5.2, recomputed to more digits (quoted at each check).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "synthesis_test_util.h"

namespace pdeode::synthesis::testing {
namespace {

std::string Ex52(int resolution = 200, const std::string& observer = "    poles: [-1, -2]\n") {
  return R"(
name: ex52
plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [-1, 2]
pde:
  plugin: damped_wave
  role: sensor
  resolution: )" + std::to_string(resolution) + R"(
  parameters:
    length: 1
    speed: 1
    left_boundary: damped
    boundary_damping: 1
    input: dirichlet
    output: displacement
design:
  method: sylvester
  type: observer
  observer:
)" + observer;
}

const ProfileMap& Profile(const DiscreteSystem& d, const std::string& name) {
  for (const auto& p : d.profiles) {
    if (p.name == name) return p;
  }
  ADD_FAILURE() << "no profile " << name;
  return d.profiles.front();
}

TEST(Example52, TheRealScenarioFileLoadsAndDesigns) {
  const Scenario file = LoadScenario(std::string(PDEODE_SOURCE_DIR) + "/scenarios/natarajan_ex52.yaml");
  const auto model = Registry().CreateModel(file.pde.plugin, file.pde.parameters, "pde.parameters");
  const DesignPde pde(*model, file.pde.role, file.pde.resolution);
  const auto design =
      DesignSylvester(BindProblem(file.plant, file.design, pde.inputs(), pde.outputs(), file.pde.role), pde,
                      GetLogger("pdeode.synthesis_test"));
  // Closed form C1Π = Ḡ e^{−E}; 1e-6 as for 5.1 (quadrature error estimate ~1e-15).
  EXPECT_NEAR(design.CPi(0, 0), std::cos(1.0), 1e-6);
  EXPECT_NEAR(design.CPi(0, 1), -std::sin(1.0), 1e-6);
}

TEST(Example52, ExactCPiAndL) {
  const auto design = RunDesign(Ex52());
  EXPECT_EQ(design.plant.E.rows(), 2) << "the absorbing string has no unstable mode to move";
  ASSERT_EQ(design.CPi.rows(), 1);
  ASSERT_EQ(design.CPi.cols(), 2);
  // Against the closed form itself (not a rounded seed): the Riesz–Dunford quadrature converges
  // geometrically to 1e-12 relative, so 1e-6 is very loose; the estimate is asserted too.
  EXPECT_NEAR(design.CPi(0, 0), std::cos(1.0), 1e-6);
  EXPECT_NEAR(design.CPi(0, 1), -std::sin(1.0), 1e-6);
  EXPECT_LT(design.projection.error_estimate, 1e-10);
  std::printf("[ex52] C1Pi = [%.12f, %.12f] (errors %.1e, %.1e), estimate %.1e\n", design.CPi(0, 0),
              design.CPi(0, 1), std::abs(design.CPi(0, 0) - std::cos(1.0)),
              std::abs(design.CPi(0, 1) + std::sin(1.0)), design.projection.error_estimate);
  // L: seed to 6 decimals (rounding 5e-7); a 2 × 2 observer placement with exact C1Π: 1e-5.
  ASSERT_EQ(design.L.rows(), 2);
  ASSERT_EQ(design.L.cols(), 1);
  EXPECT_NEAR(design.L(0, 0), -2.462378, 1e-5);
  EXPECT_NEAR(design.L(1, 0), 1.984111, 1e-5);
  // Independently: E + L C Π with the closed-form C Π has σ = {−1, −2} (1e-9: rounding of a 2 × 2).
  Eigen::MatrixXd e(2, 2), cpi(1, 2);
  e << 0, 1, -1, 0;
  cpi << std::cos(1.0), -std::sin(1.0);
  EXPECT_LT(SetDistance(Eigenvalues(e + design.L * cpi), Values({-1.0, -2.0})), 1e-9);
  EXPECT_LT(SetDistance(design.achieved_eigs_L, Values({-1.0, -2.0})), 1e-9);
  // The paper's rounded L = [−2.462, 1.984] lands within ~1e-3 of the targets (|δL| ≤ 5e-4).
  Eigen::MatrixXd paper_l(2, 1);
  paper_l << -2.462, 1.984;
  EXPECT_LT(SetDistance(Eigenvalues(e + paper_l * cpi), Values({-1.0, -2.0})), 2e-3);
  // Π2 L is the observer's PDE injection: N × 1, = Π_h L.
  EXPECT_LT((design.Pi2L - design.Pi_h * design.L).norm(), 1e-12);
}

TEST(Example52, DesignRecordsResolutionAndStateSize) {
  // pde.resolution: 200 gives N = 200 cells and 2N = 400 states (displacement and velocity at
  // x_0..x_{N-1}). SylvesterDesign has both fields; `pdeode design` prints "N = resolution".
  const Cascade setup = Prepare(Ex52(200), 200);
  const auto design = Design(setup);
  EXPECT_EQ(design.state_size, 400);
  EXPECT_EQ(design.resolution, 200) << "SylvesterDesign::resolution holds the state size";
}

TEST(Example52, DiscretePiConvergesToTheClosedForm) {
  // Π_h (state N × 2, states [z_0..z_{N−1}, v_0..v_{N−1}]) read through the plugin's
  // "displacement" / "velocity" profiles at the nodes x_0..x_{N−1} (the Dirichlet node x_N holds
  // the input, not a state, so its profile row is zero and it is left out), against
  // f(x) = [cos(x−1), sin(x−1)], g(x) = [−sin(x−1), cos(x−1)]. The plugin declares order 2;
  // the assertion is declared − 0.3 (pre-asymptotic N = 50 and the O(h²) Kelvin–Voigt term).
  const std::vector<int> resolutions{50, 100, 200, 400};
  std::vector<double> f_errors, g_errors, c_errors;
  double declared = 0;
  for (int n : resolutions) {
    const Cascade setup = Prepare(Ex52(n), n);
    const auto design = Design(setup);
    declared = setup.pde->info().declared_order;
    const auto& d = setup.pde->discrete();
    ASSERT_EQ(design.Pi_h.rows(), d.state_size());
    ASSERT_EQ(design.Pi_h.cols(), 2);
    EXPECT_LT(design.pi_residual, 1e-10) << "N = " << n;
    const Eigen::MatrixXd f_h = Eigen::MatrixXd(Profile(d, "displacement").map) * design.Pi_h;
    const Eigen::MatrixXd g_h = Eigen::MatrixXd(Profile(d, "velocity").map) * design.Pi_h;
    ASSERT_EQ(f_h.rows(), d.nodes.size());
    double f_err = 0, g_err = 0;
    for (Eigen::Index j = 0; j + 1 < d.nodes.size(); ++j) {
      const double x = d.nodes(j);
      f_err = std::max({f_err, std::abs(f_h(j, 0) - std::cos(x - 1)), std::abs(f_h(j, 1) - std::sin(x - 1))});
      g_err = std::max({g_err, std::abs(g_h(j, 0) + std::sin(x - 1)), std::abs(g_h(j, 1) - std::cos(x - 1))});
    }
    f_errors.push_back(f_err);
    g_errors.push_back(g_err);
    c_errors.push_back((design.PiB_h - design.CPi).norm());
    // C_h Π_h is the displacement at x_0: the first row of f_h.
    EXPECT_LT((design.PiB_h - f_h.row(0)).norm(), 1e-12);
    std::printf("[ex52] N = %3d  max|f_h - f| %.3e  max|g_h - g| %.3e  |C_h Pi_h - C1Pi| %.3e  "
                "residual %.1e\n", n, f_err, g_err, c_errors.back(), design.pi_residual);
  }
  const auto fo = Orders(f_errors), go = Orders(g_errors), co = Orders(c_errors);
  for (std::size_t i = 0; i < fo.size(); ++i) {
    std::printf("[ex52] order %d -> %d: displacement %.3f, velocity %.3f, C_h Pi_h %.3f\n",
                resolutions[i], resolutions[i + 1], fo[i], go[i], co[i]);
  }
  const double f_order = FittedOrder(resolutions, f_errors);
  const double g_order = FittedOrder(resolutions, g_errors);
  const double c_order = FittedOrder(resolutions, c_errors);
  std::printf("[ex52] fitted orders: displacement %.3f, velocity %.3f, C_h Pi_h %.3f (declared %.1f)\n",
              f_order, g_order, c_order, declared);
  EXPECT_GT(f_order, declared - 0.3);
  EXPECT_GT(c_order, declared - 0.3);
  // The velocity is checked for convergence only (max norm, a derivative-level quantity).
  EXPECT_GT(g_order, 0.8);
  EXPECT_LT(f_errors.back(), 1e-4);
  EXPECT_LT(c_errors.back(), 1e-4);
}

}  // namespace
}  // namespace pdeode::synthesis::testing
