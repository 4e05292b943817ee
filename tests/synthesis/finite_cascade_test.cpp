// Finite-dimensional cascades through the test plugin synth_linear (linear_plugin.cpp), where
// the discrete view is exact and every quantity has an independent dense reference:
//  - ΠB1 / C1Π from the Kronecker-form solution of E Π = Π A + F C (resp. Π E = A Π + B G),
//    mapped to split coordinates with the design's T (t1 = rows of T⁻¹ for w1);
//  - closed forms where short (Jordan block: ΠB = G(E) F with G and G' at 1);
//  - the full closed loop [ẇ; ż] with u = K_w w + K_z z must have
//    σ(E1 + (ΠB1 + J1) K) ∪ σ(E2) ∪ σ(A_stable) (Theorem 3.4: ξ = w1 + Π z triangularises it).
// Tolerances: everything here is a dense direct solve of size ≤ 9 or a contour quadrature with
// relative tolerance 1e-12 (error estimate asserted), so 1e-10 leaves two digits for the
// conditioning of the split and of the placement.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "pdeode/simulation/run.h"
#include "synthesis_test_util.h"

namespace pdeode::synthesis::testing {
namespace {

struct Dense {
  Eigen::MatrixXd a, b, c;
};

Dense DenseOf(const Cascade& setup) {
  const auto& d = setup.pde->discrete();
  return {Eigen::MatrixXd(d.A), Eigen::MatrixXd(d.B), Eigen::MatrixXd(d.C)};
}

// The closed loop of the actuator cascade ẇ = E w + F C z + J u, ż = A z + B u,
// u = K_w w + K_z z (the scenario's plant, the plugin's full system).
Eigen::MatrixXd ActuatorLoop(const PlantSection& plant, const Dense& pde, const SylvesterDesign& design) {
  const Eigen::MatrixXd& e = plant.E.value;
  const Eigen::MatrixXd& f = plant.F.value;
  const Eigen::MatrixXd j = plant.J.given() ? plant.J.value : Eigen::MatrixXd::Zero(e.rows(), pde.b.cols());
  const Eigen::Index n = e.rows(), big_n = pde.a.rows();
  Eigen::MatrixXd loop(n + big_n, n + big_n);
  loop << e + j * design.K_w, f * pde.c + j * design.K_z, pde.b * design.K_w, pde.a + pde.b * design.K_z;
  return loop;
}

// --- 3. Jordan block plant -------------------------------------------------------------------

const char* kJordanPlant = R"(  E: [[1, 1], [0, 1]]
  F: [0, 1]
  G: [[1, 0]]
)";

TEST(FiniteCascade, JordanBlockPiBMatchesDenseSylvesterAndClosedForm) {
  const Cascade setup = Prepare(Linear("jordan", "actuator", kJordanPlant, R"(  type: output
  controller:
    poles: [-1, -4]
  observer:
    poles: [[-1, 1], [-1, -1]]
)"));
  const auto design = Design(setup);
  const Dense pde = DenseOf(setup);
  const Eigen::MatrixXd& e = setup.scenario.plant.E.value;
  const Eigen::MatrixXd& f = setup.scenario.plant.F.value;
  // E is all unstable: n1 = 2, T = I.
  ASSERT_EQ(design.split.n1, 2);
  EXPECT_LT((design.split.t - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-14);
  // Reference 1: dense Kronecker solve of E Π = Π A + F C.
  const Eigen::MatrixXd pi = DenseActuatorSylvester(e, pde.a, f * pde.c);
  EXPECT_LT((e * pi - pi * pde.a - f * pde.c).norm(), 1e-13);
  const Eigen::MatrixXd pib = pi * pde.b;
  // Reference 2: closed form ΠB = G(E) F for SISO G(s) = 1/((s+2)(s+3)), E = I + N:
  // G(E) = G(1) I + G'(1) N, G(1) = 1/12, G'(1) = −7/144, F = e2 ⇒ ΠB = [−7/144, 1/12].
  Eigen::MatrixXd closed(2, 1);
  closed << -7.0 / 144.0, 1.0 / 12.0;
  EXPECT_LT((pib - closed).norm(), 1e-14);
  ASSERT_EQ(design.PiB.rows(), 2);
  ASSERT_EQ(design.PiB.cols(), 1);
  std::printf("[jordan] PiB = [%.15f, %.15f], |PiB - dense| = %.2e, contour estimate %.1e\n",
              design.PiB(0, 0), design.PiB(1, 0), (design.PiB - pib).norm(),
              design.projection.error_estimate);
  EXPECT_LT((design.PiB - pib).norm(), 1e-10);
  // The discrete Π_h is exact for a finite-dimensional "PDE".
  EXPECT_LT((design.Pi_h - pi).norm(), 1e-10);
  EXPECT_LT((design.PiB_h - pib).norm(), 1e-10);
  EXPECT_LT(design.pi_residual, 1e-12);
  // Pole placement: achieved = requested. 1e-9: a 2 × 2 placement on a Jordan pair with
  // ‖K‖ ~ 1e3 (ΠB is small, ~0.1) loses ~3 digits to the gain's size.
  EXPECT_LT(SetDistance(design.achieved_eigs_K, Values({-1.0, -4.0})), 1e-9);
  EXPECT_LT(SetDistance(design.achieved_eigs_L, Values({{-1, 1}, {-1, -1}})), 1e-9);
  // Independently of the design's eigenvalue computation:
  EXPECT_LT(SetDistance(Eigenvalues(e + (pib) * design.K), Values({-1.0, -4.0})), 1e-8);
  // The full cascade closed loop: σ = {−1, −4} ∪ σ(A) = {−1, −4, −2, −3} (relative 1e-8: the
  // loop matrix has entries ~‖K‖).
  const Eigen::VectorXcd loop = Eigenvalues(ActuatorLoop(setup.scenario.plant, pde, design));
  const double dist = SetDistance(loop, Values({-1.0, -4.0, -2.0, -3.0}));
  std::printf("[jordan] K = [%.6f, %.6f], full-loop eigenvalue error %.2e\n", design.K(0, 0),
              design.K(0, 1), dist);
  EXPECT_LT(dist, 1e-7 * std::max(1.0, design.K.norm()));
}

TEST(FiniteCascade, JordanBlockSensorCPiMatchesDenseSylvester) {
  const Cascade setup = Prepare(Linear("jordan", "sensor", R"(  E: [[1, 1], [0, 1]]
  F: [0, 1]
  G: [[1, 0]]
)", R"(  type: observer
  observer:
    poles: [-1, -4]
)"));
  const auto design = Design(setup);
  const Dense pde = DenseOf(setup);
  const Eigen::MatrixXd& e = setup.scenario.plant.E.value;
  const Eigen::MatrixXd& g = setup.scenario.plant.G.value;
  // Π E = A Π + B G (sensor), C Π; closed form C1Π = G1 G(E) = [G(1), G'(1)] = [1/12, −7/144].
  const Eigen::MatrixXd pi = DenseSensorSylvester(e, pde.a, pde.b * g);
  const Eigen::MatrixXd cpi = pde.c * pi;
  Eigen::MatrixXd closed(1, 2);
  closed << 1.0 / 12.0, -7.0 / 144.0;
  EXPECT_LT((cpi - closed).norm(), 1e-14);
  std::printf("[jordan sensor] |CPi - dense| = %.2e\n", (design.CPi - cpi).norm());
  EXPECT_LT((design.CPi - cpi).norm(), 1e-10);
  EXPECT_LT((design.Pi_h - pi).norm(), 1e-10);
  EXPECT_LT((design.PiB_h - cpi).norm(), 1e-10);
  EXPECT_LT(SetDistance(design.achieved_eigs_L, Values({-1.0, -4.0})), 1e-9);
  EXPECT_LT(SetDistance(Eigenvalues(e + design.L * cpi), Values({-1.0, -4.0})), 1e-8);
}

// --- 4. MIMO plant ---------------------------------------------------------------------------

// E: an unstable pair 0.5 ± i-ish and one stable eigenvalue (≈ −1.4), coupled, so T ≠ I and
// the design's split coordinates matter; J ≠ 0 (Remark 3.10) on both inputs.
const char* kMimoPlant = R"(  E: [[0.5, 1, 0.2], [-1, 0.5, 0.4], [0.3, 0, -1.5]]
  F: [[1, 0], [0, 1], [0.5, 0.5]]
  J: [[0.1, 0], [0, 0], [0, 0.2]]
  G: [[1, 0, 0], [0, 0, 1]]
)";

TEST(FiniteCascade, MimoPiBMatchesDenseSylvesterAndPolesArePlaced) {
  const Cascade setup = Prepare(Linear("mimo", "actuator", kMimoPlant, R"(  type: output
  controller:
    poles: [-1, -2]
  observer:
    poles: [-3, -4]
)"));
  const auto design = Design(setup);
  const Dense pde = DenseOf(setup);
  const auto& plant = setup.scenario.plant;
  const Eigen::MatrixXd& e = plant.E.value;
  ASSERT_EQ(pde.b.cols(), 2);
  ASSERT_EQ(pde.c.rows(), 2);
  ASSERT_EQ(design.split.n1, 2);
  // The split is a similarity: T⁻¹ E T = diag(E1, E2).
  const Eigen::MatrixXd t1 = design.split.t_inv.topRows(2);
  EXPECT_LT((t1 * e - design.split.e1 * t1).norm(), 1e-12);
  for (Eigen::Index i = 0; i < design.split.eigenvalues1.size(); ++i) EXPECT_GT(design.split.eigenvalues1(i).real(), 0);
  // Dense reference: E Π = Π A + F C (3 × 3, Kronecker 9 × 9), then Π1 = t1 Π.
  const Eigen::MatrixXd pi = DenseActuatorSylvester(e, pde.a, plant.F.value * pde.c);
  EXPECT_LT((e * pi - pi * pde.a - plant.F.value * pde.c).norm(), 1e-12);
  const Eigen::MatrixXd pib = t1 * pi * pde.b;
  ASSERT_EQ(design.PiB.rows(), 2);
  ASSERT_EQ(design.PiB.cols(), 2);
  std::printf("[mimo] |PiB - dense| = %.2e (|PiB| = %.3f), contour estimate %.1e\n",
              (design.PiB - pib).norm(), pib.norm(), design.projection.error_estimate);
  EXPECT_LT((design.PiB - pib).norm(), 1e-10);
  EXPECT_LT((design.J1 - t1 * plant.J.value).norm(), 1e-12);
  EXPECT_LT((design.Pi_h - t1 * pi).norm(), 1e-10);
  // PBH margins: positive at both unstable eigenvalues, and the design's value agrees with an
  // independent σ_min([λI − E1, ΠB1 + J1]) (SVD of the same 2 × 4 matrix, 1e-10).
  ASSERT_EQ(design.margins.margins.size(), 2);
  const Eigen::MatrixXd b1 = pib + t1 * plant.J.value;
  for (Eigen::Index i = 0; i < 2; ++i) {
    const auto lambda = design.margins.eigenvalues(i);
    Eigen::MatrixXcd pbh(2, 4);
    pbh << lambda * Eigen::MatrixXcd::Identity(2, 2) - design.split.e1.cast<Complex>(), b1.cast<Complex>();
    const double smin = Eigen::JacobiSVD<Eigen::MatrixXcd>(pbh).singularValues().minCoeff();
    std::printf("[mimo] margin at %.4f%+.4fi: %.6f (independent %.6f)\n", lambda.real(), lambda.imag(),
                design.margins.margins(i), smin);
    EXPECT_GT(design.margins.margins(i), 1e-3);
    EXPECT_NEAR(design.margins.margins(i), smin, 1e-10);
  }
  EXPECT_GT(design.margins.min_margin, 0);
  // Placement (MIMO: KNV0/Schur). 1e-9 with ‖K‖ = O(10).
  EXPECT_LT(SetDistance(design.achieved_eigs_K, Values({-1.0, -2.0})), 1e-9);
  EXPECT_LT(SetDistance(Eigenvalues(design.split.e1 + b1 * design.K), Values({-1.0, -2.0})), 1e-9);
  // Observer: σ(E + L_w G) = {−3, −4} ∪ σ(E2).
  EXPECT_LT(SetDistance(design.achieved_eigs_L, Concat(Values({-3.0, -4.0}), design.split.eigenvalues2)), 1e-9);
  // Full closed loop with K_w, K_z: {−1, −2} ∪ σ(E2) ∪ σ(A).
  const Eigen::VectorXcd expected =
      Concat(Concat(Values({-1.0, -2.0}), design.split.eigenvalues2), Eigenvalues(pde.a));
  const double dist = SetDistance(Eigenvalues(ActuatorLoop(plant, pde, design)), expected);
  std::printf("[mimo] full-loop eigenvalue error %.2e\n", dist);
  EXPECT_LT(dist, 1e-9);
}

// --- An unstable "PDE" mode moved into the ODE, with exact discrete data --------------------

TEST(FiniteCascade, MovedModeOfAFiniteSystemGivesTheExactClosedLoop) {
  // A = [[0.5, 0], [1, −2]]: the mode λ = 0.5 (Cφ = 3.5, ⟨B, ψ⟩ = 0.4) is moved in; the stable
  // part is the single mode −2 with G_s(s) = 0.6/(s + 2), so ΠB1 = 0.6 (E1 + 2I)⁻¹ F1 in closed
  // form, E1 = [[E, F·3.5], [0, 0.5]], F1 = [F; 0].
  const Cascade setup = Prepare(Linear("unstable", "actuator", R"(  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
)", R"(  type: state
  controller:
    poles: [-1, -2, -3]
)"));
  const auto design = Design(setup);
  Eigen::MatrixXd e1(3, 3), f1(3, 1), j1(3, 1);
  e1 << 0, 1, 0, -1, 0, 3.5, 0, 0, 0.5;
  f1 << 0, 1, 0;
  j1 << 0, 0, 0.4;
  EXPECT_LT((design.plant.E - e1).norm(), 1e-14);
  EXPECT_LT((design.plant.J - j1).norm(), 1e-14);
  ASSERT_EQ(design.split.n1, 3);
  const Eigen::MatrixXd pib = 0.6 * (e1 + 2 * Eigen::MatrixXd::Identity(3, 3)).partialPivLu().solve(f1);
  std::printf("[moved] |PiB - closed form| = %.2e\n", (design.PiB - pib).norm());
  EXPECT_LT((design.PiB - pib).norm(), 1e-10);
  // The discrete mode vectors are exact (inverse iteration on a 2 × 2).
  EXPECT_NEAR(std::abs(setup.pde->discrete_mode_eigenvalues()(0) - 0.5), 0.0, 1e-12);
  EXPECT_LT((design.PiB_h - pib).norm(), 1e-10);
  EXPECT_LT(SetDistance(design.achieved_eigs_K, Values({-1.0, -2.0, -3.0})), 1e-9);
  // The real loop (2-state plant, 2-state "PDE" including its unstable mode): {−1, −2, −3, −2}.
  // −2 is double (placed pole and σ(A_stable)); a double eigenvalue is computed to ~√eps·‖M‖.
  const Eigen::VectorXcd loop = Eigenvalues(ActuatorLoop(setup.scenario.plant, DenseOf(setup), design));
  const double dist = SetDistance(loop, Values({-1.0, -2.0, -3.0, -2.0}));
  std::printf("[moved] full-loop eigenvalue error %.2e\n", dist);
  EXPECT_LT(dist, 1e-6) << "K_z's moved-mode share uses the unit-norm discrete mode vectors";
  // Diagnosis (as in example51_test.cpp): with V rescaled to φ = [2.5, 1] the loop is exact.
  SylvesterDesign fixed = design;
  fixed.K_z = CorrectedModeShare(*setup.pde, design);
  const double fixed_dist = SetDistance(
      Eigenvalues(ActuatorLoop(setup.scenario.plant, DenseOf(setup), fixed)), Values({-1.0, -2.0, -3.0, -2.0}));
  std::printf("[moved] with the mode rescaled to C_h V = C phi: full-loop error %.2e; "
              "K_z = [%.6f, %.6f] vs corrected [%.6f, %.6f]\n", fixed_dist, design.K_z(0, 0),
              design.K_z(0, 1), fixed.K_z(0, 0), fixed.K_z(0, 1));
  EXPECT_LT(fixed_dist, 1e-6);
}

// --- Remark 3.10 / 4.8: J makes an otherwise unreachable / invisible mode usable ---------------

TEST(FiniteCascade, ComplexPairMovedInRealFormGivesTheExactClosedLoop) {
  // The pair 0.3 ± 1.2i of the test system (linear_plugin.cpp, variant oscillating) moved into
  // the ODE in real form (UnstableMode): ξ' = [[0.3, 1.2], [−1.2, 0.3]] ξ + [2 Re β; −2 Im β] u,
  // output [Re Cφ, Im Cφ] ξ, with Cφ = (1 + i)(1 + 1/(λ + 2)), β = (1 − i)/4. The system is finite, so the
  // design is exact and the real loop's spectrum must be the placed poles ∪ σ(stable part) = {−2}.
  const Cascade setup = Prepare(Linear("oscillating", "actuator", R"(  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
)", R"(  type: state
  controller:
    poles: [-1, -1.5, -2.5, -3]
)"));
  const auto design = Design(setup);
  const std::complex<double> lambda(0.3, 1.2), c_phi = std::complex<double>(1, 1) * (1.0 + 1.0 / (lambda + 2.0));
  Eigen::MatrixXd e(4, 4), j(4, 1);
  e << 0, 1, 0, 0, -1, 0, c_phi.real(), c_phi.imag(), 0, 0, 0.3, 1.2, 0, 0, -1.2, 0.3;
  j << 0, 0, 0.5, 0.5;  // [2 Re β; −2 Im β], β = (1 − i)/4
  EXPECT_LT((design.plant.E - e).norm(), 1e-14) << design.plant.E;
  EXPECT_LT((design.plant.J - j).norm(), 1e-14) << design.plant.J;
  ASSERT_EQ(setup.pde->moved_states(), 2);
  // The discrete eigenvalues of the moved block: the pair itself (inverse iteration on a 3 × 3).
  EXPECT_LT(std::abs(setup.pde->discrete_mode_eigenvalues()(0) - lambda), 1e-12);
  EXPECT_LT(std::abs(setup.pde->discrete_mode_eigenvalues()(1) - std::conj(lambda)), 1e-12);
  // ΠB1 two ways: the contour integral of G_s(s) = G(s) − Cφβ/(s − λ) − conj/(s − λ̄) (exact
  // view) and the discrete Sylvester equation on (I − V Uᵀ) z_h (discrete view); the system is
  // finite, so they agree to round-off only if the pair was removed from both consistently.
  EXPECT_LT((design.PiB_h - design.PiB).norm(), 1e-10 * design.PiB.norm());
  const Dense pde = DenseOf(setup);
  EXPECT_LT(SetDistance(design.achieved_eigs_K, Values({-1.0, -1.5, -2.5, -3.0})), 1e-9);
  const Eigen::VectorXcd loop = Eigenvalues(ActuatorLoop(setup.scenario.plant, pde, design));
  const double distance = SetDistance(loop, Values({-1.0, -1.5, -2.5, -3.0, -2.0}));
  std::printf("[pair] full-loop eigenvalue error %.2e\n", distance);
  EXPECT_LT(distance, 1e-8);
}

TEST(FiniteCascade, ComplexPairSensorObserverErrorDecaysAtThePlacedPoles) {
  // The same system as a sensor: the estimation error of Theorem 4.4 with the pair moved into
  // the ODE. The observer is a copy of the whole discrete cascade (2 + 3 states), and its error
  // matrix, built by the host and verified (dense eigenvalues), must have σ = the placed
  // observer poles ∪ {−2} (the stable part of the PDE copy), exactly: the system is finite.
  const Cascade setup = Prepare(Linear("oscillating", "sensor", R"(  E: [[0, 1], [-1, 0]]
  F: [0, 1]
  G: [[1, 0]]
)", R"(  type: observer
  observer:
    poles: [-1, -1.5, -2.5, -3]
)"));
  const auto design = Design(setup);
  EXPECT_LT(SetDistance(design.achieved_eigs_L, Values({-1.0, -1.5, -2.5, -3.0})), 1e-9);
  // Sensor real form: E ← [[E, 0], [[2 Re β; −2 Im β] G, Λ]], J ← [J, [Re Cφ, Im Cφ]].
  const std::complex<double> lambda(0.3, 1.2), c_phi = std::complex<double>(1, 1) * (1.0 + 1.0 / (lambda + 2.0));
  ASSERT_EQ(design.plant.E.rows(), 4);
  EXPECT_NEAR(design.plant.E(2, 0), 0.5, 1e-14);
  EXPECT_NEAR(design.plant.E(3, 0), 0.5, 1e-14);
  EXPECT_NEAR(design.plant.J(0, 2), c_phi.real(), 1e-14);
  EXPECT_NEAR(design.plant.J(0, 3), c_phi.imag(), 1e-14);
  const auto prepared = simulation::PrepareDesign(setup.scenario, Registry(), GetLogger("pdeode.synthesis_test"));
  ASSERT_TRUE(prepared.verification);
  EXPECT_EQ(prepared.verification->verdict, "ok") << prepared.verification->Summary();
  const double distance = SetDistance(prepared.verification->eigenvalues, Values({-1.0, -1.5, -2.5, -3.0, -2.0}));
  std::printf("[pair sensor] observer error spectrum error %.2e\n", distance);
  EXPECT_LT(distance, 1e-8);
}

TEST(FiniteCascade, DirectInputJReachesAModeThePdeCannot) {
  // E = diag(1, 2), F = e1: the PDE cannot reach mode 2 (see refusal_test.cpp), but J = e2 can.
  const Cascade setup = Prepare(Linear("jordan", "actuator", R"(  E: [[1, 0], [0, 2]]
  F: [1, 0]
  J: [0, 1]
  G: [[1, 1]]
)", R"(  type: state
  controller:
    poles: [-1, -2]
)"));
  const auto design = Design(setup);
  const Dense pde = DenseOf(setup);
  const Eigen::MatrixXd& e = setup.scenario.plant.E.value;
  const Eigen::MatrixXd pi = DenseActuatorSylvester(e, pde.a, setup.scenario.plant.F.value * pde.c);
  EXPECT_LT((design.PiB - pi * pde.b).norm(), 1e-10);
  EXPECT_NEAR(design.PiB(1, 0), 0.0, 1e-12);
  EXPECT_LT(SetDistance(design.achieved_eigs_K, Values({-1.0, -2.0})), 1e-9);
  const Eigen::VectorXcd loop = Eigenvalues(ActuatorLoop(setup.scenario.plant, pde, design));
  // {−1, −2} ∪ σ(A) = {−2, −3}: −2 double again (√eps level).
  EXPECT_LT(SetDistance(loop, Values({-1.0, -2.0, -2.0, -3.0})), 1e-6);
}

TEST(FiniteCascade, DirectOutputJSeesAModeThePdeCannot) {
  const auto design = RunDesign(Linear("jordan", "sensor", R"(  E: [[1, 0], [0, 2]]
  F: [1, 1]
  G: [[1, 0]]
  J: [[0, 1]]
)", R"(  type: observer
  observer:
    poles: [-1, -2]
)"));
  // C1Π = [G(1), 0] (only w1 drives the PDE), J1 = [0, 1].
  EXPECT_NEAR(design.CPi(0, 0), 1.0 / 12.0, 1e-12);
  EXPECT_NEAR(design.CPi(0, 1), 0.0, 1e-12);
  EXPECT_LT(SetDistance(design.achieved_eigs_L, Values({-1.0, -2.0})), 1e-9);
}

}  // namespace
}  // namespace pdeode::synthesis::testing
