// Example 5.1 of the paper (oscillator driven through a Neumann-Neumann heat rod) through the
// real diffusion plugin: the moved mode, ΠB1, K, L, the paper's rounded K, the discrete Π_h B_h
// with its order of convergence, and the discrete closed loop u = K_w w + K_z z_h.
// Target numbers: the paper's Example 5.1, recomputed to more digits (quoted at each check).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "synthesis_test_util.h"

namespace pdeode::synthesis::testing {
namespace {

std::string Ex51(const std::string& design, int resolution = 200) {
  return R"(
name: ex51
plant:
  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
  w0: [1, 1]
pde:
  plugin: diffusion
  role: actuator
  resolution: )" + std::to_string(resolution) + R"(
  parameters:
    length: 1
    a: 1
    input_type: flux
    free_end_bc: neumann
    output_type: value
design:
  method: sylvester
)" + design;
}

const char* kOutputPoles = R"(  type: output
  controller:
    poles: [-0.5, -1, -1.5]
  observer:
    poles: [-0.5, -1, -1.5]
)";

TEST(Example51, TheRealScenarioFileLoadsAndDesigns) {
  // The shipped scenario file itself, so that it and the inline copy below cannot drift apart.
  const Scenario file = LoadScenario(std::string(PDEODE_SOURCE_DIR) + "/scenarios/natarajan_ex51.yaml");
  const auto model = Registry().CreateModel(file.pde.plugin, file.pde.parameters, "pde.parameters");
  const DesignPde pde(*model, file.pde.role, file.pde.resolution);
  const auto design =
      DesignSylvester(BindProblem(file.plant, file.design, pde.inputs(), pde.outputs(), file.pde.role), pde,
                      GetLogger("pdeode.synthesis_test"));
  // 1e-6: the seed values are given to 8 decimals (rounding 5e-9); the contour quadrature's own
  // error estimate is ~1e-16, so anything above 1e-8 would be a real discrepancy.
  ASSERT_EQ(design.PiB.rows(), 3);
  ASSERT_EQ(design.PiB.cols(), 1);
  EXPECT_NEAR(design.PiB(0, 0), 0.01923660, 1e-6);
  EXPECT_NEAR(design.PiB(1, 0), -0.16463752, 1e-6);
  EXPECT_NEAR(design.PiB(2, 0), 0.0, 1e-6);
}

TEST(Example51, MovedModeGivesThePapersAugmentedPlant) {
  const Cascade setup = Prepare(Ex51(kOutputPoles));
  ASSERT_EQ(setup.pde->moved_modes().size(), 1u);
  EXPECT_EQ(setup.pde->moved_modes()[0].eigenvalue, 0.0);
  const auto design = Design(setup);
  Eigen::MatrixXd e(3, 3), f(3, 1), j(3, 1), g(1, 3);
  e << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  f << 0, 1, 0;
  j << 0, 0, 1;
  g << 1, 0, 0;
  // Exact: the couplings φ0(0) = 1 and ψ0(1) = 1 of the constant mode are known in closed form;
  // 1e-12 only allows for the plugin computing them in floating point.
  EXPECT_EQ(design.plant.original_states, 2);
  EXPECT_TRUE(design.plant.E.isApprox(e, 1e-12)) << design.plant.E;
  EXPECT_LT((design.plant.F - f).norm(), 1e-12) << design.plant.F;
  EXPECT_LT((design.plant.J - j).norm(), 1e-12) << design.plant.J;
  EXPECT_LT((design.plant.G - g).norm(), 1e-12) << design.plant.G;
  // σ(E) = {±i, 0} is all in the closed right half plane: n1 = 3, and T = I (E comes back as is).
  EXPECT_EQ(design.split.n1, 3);
  EXPECT_LT((design.split.t - Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-14);
  // The discrete constant mode: A_h has the eigenvalue 0 exactly (conservative scheme).
  ASSERT_EQ(setup.pde->discrete_mode_eigenvalues().size(), 1);
  EXPECT_NEAR(std::abs(setup.pde->discrete_mode_eigenvalues()(0)), 0.0, 1e-10);
}

TEST(Example51, ExactPiBKandL) {
  const auto design = RunDesign(Ex51(kOutputPoles));
  // ΠB1: see above (seed to 8 decimals, quadrature ~1e-16).
  EXPECT_NEAR(design.PiB(0, 0), 0.01923660, 1e-6);
  EXPECT_NEAR(design.PiB(1, 0), -0.16463752, 1e-6);
  EXPECT_NEAR(design.PiB(2, 0), 0.0, 1e-6);
  EXPECT_LT(design.projection.error_estimate, 1e-10);
  std::printf("[ex51] PiB1 = [%.10f, %.10f, %.3g], contour error estimate %.2e, margins min %.4f\n",
              design.PiB(0, 0), design.PiB(1, 0), design.PiB(2, 0),
              design.projection.error_estimate, design.margins.min_margin);
  // K: the seed is given to 6 decimals (rounding 5e-7); K depends smoothly on ΠB1 (whose
  // error is < 1e-12 here) through a well-conditioned 3 × 3 placement, so 1e-5 is 20× the rounding.
  ASSERT_EQ(design.K.rows(), 1);
  ASSERT_EQ(design.K.cols(), 3);
  EXPECT_NEAR(design.K(0, 0), 2.522576, 1e-5);
  EXPECT_NEAR(design.K(0, 1), -1.360868, 1e-5);
  EXPECT_NEAR(design.K(0, 2), -3.272576, 1e-5);
  // Achieved eigenvalues: the placement is checked by the design itself; 1e-9 is a
  // conditioning-level bound for a 3 × 3 companion-like placement with ‖K‖ ≈ 5.
  const Eigen::VectorXcd poles = Values({-0.5, -1.0, -1.5});
  EXPECT_LT(SetDistance(design.achieved_eigs_K, poles), 1e-9);
  // L: exact rationals [-3, -1.75, -0.75] (E + L G with G = e1ᵀ is in observer companion form:
  // the characteristic polynomial's coefficients are linear in L), so only rounding: 1e-9.
  ASSERT_EQ(design.L.rows(), 3);
  ASSERT_EQ(design.L.cols(), 1);
  EXPECT_NEAR(design.L(0, 0), -3.0, 1e-9);
  EXPECT_NEAR(design.L(1, 0), -1.75, 1e-9);
  EXPECT_NEAR(design.L(2, 0), -0.75, 1e-9);
  EXPECT_LT(SetDistance(design.achieved_eigs_L, poles), 1e-9);
  // Solvability margins are comfortably positive (the printed 0.45 / 0.98).
  for (Eigen::Index i = 0; i < design.margins.margins.size(); ++i) EXPECT_GT(design.margins.margins(i), 0.1);
}

TEST(Example51, PapersRoundedGainPlacesNearTheTargets) {
  // The paper's explicit K = [2.522, −1.361, −3.273] is the exact gain rounded to 3 decimals
  // (δK = [−5.8e-4, −1.3e-4, −4.2e-4]). The eigenvalues of this placement are sensitive: the
  // first-order shift δλ_i = y_iᴴ (ΠB1 + J1) δK x_i / (y_iᴴ x_i) is computed below and reaches
  // 5.5e-3 at λ = −0.5 — so the "within 2e-3" of the brief is NOT attainable by the paper's
  // rounded K whatever the implementation (an independent eigenvalue computation from the seed
  // ΠB1 gives the same 5.5e-3). Asserted instead: (a) the achieved eigenvalues agree with the
  // first-order prediction to O(|δK|²) (≤ 1e-4), (b) they are within 1e-2 of the targets.
  const auto design = RunDesign(Ex51(R"(  type: output
  controller:
    gain: [[2.522, -1.361, -3.273]]
  observer:
    gain: [[-3], [-1.75], [-0.75]]
)"));
  EXPECT_EQ(design.gain_method_K, "explicit");
  const Eigen::VectorXcd poles = Values({-0.5, -1.0, -1.5});
  const double distance = SetDistance(design.achieved_eigs_K, poles);
  const auto sorted = Sorted(design.achieved_eigs_K);
  std::printf("[ex51] paper's K: sigma = {%.6f, %.6f, %.6f}, distance to targets %.2e\n",
              sorted[0].real(), sorted[1].real(), sorted[2].real(), distance);
  EXPECT_LT(distance, 1e-2);
  // Independently of the design's own eigenvalue computation: E1 + (ΠB1 + J1) K from the seed ΠB1.
  Eigen::MatrixXd e1(3, 3), b(3, 1), k(1, 3), k_exact(1, 3);
  e1 << 0, 1, 0, -1, 0, 1, 0, 0, 0;
  b << 0.01923660, -0.16463752, 1.0;
  k << 2.522, -1.361, -3.273;
  k_exact << 2.522576, -1.360868, -3.272576;
  const Eigen::VectorXcd independent = Eigenvalues(e1 + b * k);
  EXPECT_LT(SetDistance(independent, design.achieved_eigs_K), 1e-6);
  // First-order prediction around the exact placement (eigen-decomposition of E1 + b K_exact).
  Eigen::EigenSolver<Eigen::MatrixXd> exact(e1 + b * k_exact);
  const Eigen::MatrixXcd x = exact.eigenvectors();
  const Eigen::MatrixXcd y = x.inverse();  // rows: left eigenvectors with y_i x_i = 1
  const Eigen::MatrixXcd perturbation = (b * (k - k_exact)).cast<Complex>();
  Eigen::VectorXcd predicted(3);
  for (Eigen::Index i = 0; i < 3; ++i) {
    predicted(i) = exact.eigenvalues()(i) + (y.row(i) * perturbation * x.col(i))(0, 0);
  }
  const double first_order_gap = SetDistance(design.achieved_eigs_K, predicted);
  std::printf("[ex51] paper's K: first-order prediction {%.6f, %.6f, %.6f}, gap %.2e\n",
              Sorted(predicted)[0].real(), Sorted(predicted)[1].real(), Sorted(predicted)[2].real(),
              first_order_gap);
  EXPECT_LT(first_order_gap, 1e-4);
  // The paper's L is exact.
  EXPECT_LT(SetDistance(design.achieved_eigs_L, poles), 1e-12);
}

TEST(Example51, DiscretePiBConvergesAtSecondOrder) {
  // Π_h B_h → ΠB1: the diffusion plugin declares order 2 for G_h → G; ΠB1 is a combination of
  // G_s(±i) values (Lemma 3.3), so the same order is expected. Assert ≥ 1.7 (declared − 0.3)
  // to allow for pre-asymptotic effects at N = 50.
  const std::vector<int> resolutions{50, 100, 200, 400};
  std::vector<double> errors;
  Eigen::MatrixXd exact;
  for (int n : resolutions) {
    const auto design = RunDesign(Ex51(kOutputPoles, n), n);
    if (exact.size() == 0) exact = design.PiB;
    EXPECT_LT((design.PiB - exact).norm(), 1e-13) << "the exact view must not depend on N";
    ASSERT_EQ(design.PiB_h.rows(), 3);
    ASSERT_EQ(design.PiB_h.cols(), 1);
    errors.push_back((design.PiB_h - exact).norm());
    // The discrete equation is solved to rounding: a direct sparse LU per eigenvalue of E1.
    EXPECT_LT(design.pi_residual, 1e-10) << "N = " << n;
    // The moved mode's direction is excluded: Π_h V = 0.
    EXPECT_LT((design.Pi_h * Eigen::MatrixXd::Ones(design.Pi_h.cols(), 1)).norm(), 1e-9);
    // The third entry (the moved mode's row of Π) is zero on the stable part.
    EXPECT_LT(std::abs(design.PiB_h(2, 0)), 1e-12);
    std::printf("[ex51] N = %3d  Pi_h B_h = [%.10f, %.10f]  error %.3e  residual %.1e\n", n,
                design.PiB_h(0, 0), design.PiB_h(1, 0), errors.back(), design.pi_residual);
  }
  const auto orders = Orders(errors);
  for (std::size_t i = 0; i < orders.size(); ++i) {
    std::printf("[ex51] order %d -> %d: %.3f\n", resolutions[i], resolutions[i + 1], orders[i]);
    EXPECT_GE(orders[i], 1.7);
  }
  std::printf("[ex51] fitted order %.3f\n", FittedOrder(resolutions, errors));
  EXPECT_LT(errors.back(), 1e-5);
}

TEST(Example51, DiscreteClosedLoopHasThePlacedEigenvalues) {
  // The simulation's closed loop: ẇ = E w + F C_h z, ż = A_h z + B_h u, u = K_w w + K_z z
  // (original 2-state plant, the full discrete rod with its constant mode). Theorem 3.4: with
  // ξ = w1 + Π z the loop is triangular, so σ = σ(E1 + (Π_h B_h + J1_h) K) ∪ σ(A_h stable part);
  // the discrete J1_h, λ_h and Π_h B_h differ from the exact view by O(h²) (≈ 1e-5 at N = 200),
  // so the placed eigenvalues are matched to 1e-3, and nothing may lie right of −0.5 + 1e-3.
  const Cascade setup = Prepare(Ex51(kOutputPoles));
  const auto design = Design(setup);
  const auto& d = setup.pde->discrete();
  const Eigen::Index n = 2, big_n = d.state_size();
  ASSERT_EQ(design.K_w.rows(), 1);
  ASSERT_EQ(design.K_w.cols(), n);
  ASSERT_EQ(design.K_z.cols(), big_n);
  Eigen::MatrixXd e(2, 2), f(2, 1);
  e << 0, 1, -1, 0;
  f << 0, 1;
  const Eigen::MatrixXd a = Eigen::MatrixXd(d.A), b = Eigen::MatrixXd(d.B), c = Eigen::MatrixXd(d.C);
  Eigen::MatrixXd loop(n + big_n, n + big_n);
  loop << e, f * c, b * design.K_w, a + b * design.K_z;
  const Eigen::VectorXcd eigs = Eigenvalues(loop);
  const auto sorted = Sorted(eigs);
  const Eigen::VectorXcd rightmost = Values({sorted.back(), sorted[sorted.size() - 2], sorted[sorted.size() - 3]});
  const double distance = SetDistance(rightmost, Values({-0.5, -1.0, -1.5}));
  std::printf("[ex51] discrete closed loop (N = %lld states): rightmost eigenvalues distance to "
              "{-0.5,-1,-1.5}: %.2e; max Re = %.6f\n",
              static_cast<long long>(big_n), distance, sorted.back().real());
  EXPECT_LT(distance, 1e-3) << "K_z's moved-mode share uses the unit-norm discrete mode vectors "
                               "(see CorrectedModeShare)";
  EXPECT_LT(sorted.back().real(), -0.5 + 1e-3);
  // Diagnosis: with the discrete mode rescaled to the exact one (C_h V s = Cφ, U/s), the same
  // loop has the placed eigenvalues: the defect is the normalisation of mode_right/mode_left.
  const Eigen::MatrixXd k_z = CorrectedModeShare(*setup.pde, design);
  loop << e, f * c, b * design.K_w, a + b * k_z;
  const auto fixed = Sorted(Eigenvalues(loop));
  const double fixed_distance = SetDistance(
      Values({fixed.back(), fixed[fixed.size() - 2], fixed[fixed.size() - 3]}), Values({-0.5, -1.0, -1.5}));
  std::printf("[ex51] with the mode rescaled to C_h V = C phi: distance %.2e, max Re %.6f\n",
              fixed_distance, fixed.back().real());
  EXPECT_LT(fixed_distance, 1e-3);
}

}  // namespace
}  // namespace pdeode::synthesis::testing
