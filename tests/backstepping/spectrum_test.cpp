// Test 2: the discrete closed loops on the plugin grids. The backstepping K_w, K_z (trapezoid
// quadrature of the kernels on the plugin nodes, algebraic loop solved) closed around the
// plugin's A_h, B_h, C_h give eigenvalues near σ(E + F K) (and, for heat, near the target PDE
// spectrum −((2k+1)π/(2D))²) that converge as N grows. Errors are those of the schemes
// (second-order FD/upwind, trapezoid; docs/backstepping.md §7: heat ~1e-4–3e-3 at N = 300), so the tests check
// (a) an absolute bound at the finer grid and (b) that the error decreases by the expected
// factor between the two grids. Observed values are printed.
#include <cstdio>

#include "bs_test_util.h"

namespace pdeode::synthesis::bstest {
namespace {

using Law = BacksteppingLaw;

struct Errors {
  double ode, pde;
};

Errors ActuatorErrors(const PdeModel& model, int n_grid, const BacksteppingOptions& opt = {},
                      int pde_count = 3) {
  const Plant p = TestPlant();
  const DiscreteSystem d = model.Discretize(n_grid);
  const BacksteppingDesign bs = DesignBackstepping(model, d, p.A, p.B, MatrixXd(), Role::kActuator,
                                                   p.K, opt);
  const Eigen::VectorXcd eig = Eigs(ActuatorClosedLoop(p.A, p.B, d, bs.K_w, bs.K_z));
  Errors e{MatchError(eig, bs.target_eigenvalues), 0.0};
  if (bs.target_pde_eigenvalues.size() > 0) {
    e.pde = MatchError(eig, bs.target_pde_eigenvalues.head(pde_count), true);
  }
  return e;
}

Errors ObserverErrors(const PdeModel& model, int n_grid) {
  const Plant p = TestPlant();
  const DiscreteSystem d = model.Discretize(n_grid);
  const BacksteppingDesign bs = DesignBackstepping(model, d, p.A, p.B, p.C, Role::kSensor, p.L);
  const Eigen::VectorXcd eig = Eigs(ObserverErrorSystem(p.A, p.C, d, bs.L_w, bs.Pi2L));
  Errors e{MatchError(eig, bs.target_eigenvalues), 0.0};
  if (bs.target_pde_eigenvalues.size() > 0) {
    e.pde = MatchError(eig, bs.target_pde_eigenvalues.head(3), true);
  }
  return e;
}

TEST(Spectrum, TransportPredictorOnUpwind2Grid) {
  const auto model = Transport();
  const Errors e1 = ActuatorErrors(model, 100), e2 = ActuatorErrors(model, 200);
  std::printf("transport §1a: |eig - σ(A+BK)| = %.2e (N=100), %.2e (N=200)\n", e1.ode, e2.ode);
  // Second order (upwind2 + trapezoid): observed 1.25e-2 -> 3.0e-3, ratio 4.1.
  EXPECT_LT(e2.ode, 5e-3);
  EXPECT_LT(e2.ode, 0.35 * e1.ode);
}

TEST(Spectrum, TransportRescaledSpeed) {
  // ℓ = 2, c = 2: the same delay D = 1, so the same law in ξ = x/c.
  const auto model = Transport(2.0, 2.0);
  const Errors e = ActuatorErrors(model, 200);
  EXPECT_LT(e.ode, 5e-3);
}

TEST(Spectrum, HeatActuatorOnDiffusionGrid) {
  const plugins::diffusion::DiffusionModel model(HeatConfig());
  const Errors e1 = ActuatorErrors(model, 100), e2 = ActuatorErrors(model, 300);
  std::printf("heat §2a: ODE eig err %.2e (N=100), %.2e (N=300); PDE rel err %.2e, %.2e\n",
              e1.ode, e2.ode, e1.pde, e2.pde);
  EXPECT_LT(e2.ode, 3e-3);
  EXPECT_LT(e2.pde, 3e-3);
  EXPECT_LT(e2.ode, 0.3 * e1.ode);  // second order: ratio ≈ 9 from N = 100 to 300
  EXPECT_LT(e2.pde, 0.3 * e1.pde);
}

TEST(Spectrum, HeatActuatorRescaledDiffusivity) {
  // a = 0.25 on ℓ = 0.5: D = ℓ/√a = 1, the same target spectrum.
  const plugins::diffusion::DiffusionModel model(HeatConfig(0.5, "0.25"));
  const Errors e = ActuatorErrors(model, 300);
  EXPECT_LT(e.ode, 3e-3);
  EXPECT_LT(e.pde, 3e-3);
}

TEST(Spectrum, HeatNeumannInterconnection) {
  const plugins::diffusion::DiffusionModel model(NeumannInterconnectionConfig());
  const Errors e1 = ActuatorErrors(model, 100), e2 = ActuatorErrors(model, 300);
  std::printf("heat §4: ODE eig err %.2e (N=100), %.2e (N=300); PDE rel err %.2e, %.2e\n",
              e1.ode, e2.ode, e1.pde, e2.pde);
  EXPECT_LT(e2.ode, 3e-3);
  EXPECT_LT(e2.pde, 3e-3);
  EXPECT_LT(e2.ode, 0.5 * e1.ode);
}

TEST(Spectrum, StringActuatorLowFrequency) {
  const auto model = String();
  for (const double c : {0.5, 2.0}) {
    BacksteppingOptions opt;
    opt.string_damping = c;
    const Errors e1 = ActuatorErrors(model, 100, opt, 4), e2 = ActuatorErrors(model, 200, opt, 4);
    std::printf("string §3a c=%.1f: ODE eig err %.2e (N=100), %.2e (N=200); PDE rel err %.2e, %.2e\n",
                c, e1.ode, e2.ode, e1.pde, e2.pde);
    // Second order once the σ(0) U̇ endpoint term uses u_t(x_{N−1}) (observed ratio ≈ 4;
    // dropping it, docs/backstepping.md §7, gave O(h) errors 0.16–0.22 at N = 200). The target string
    // eigenvalues are matched relatively (the first four of the set).
    EXPECT_LT(e2.ode, 1e-2) << c;
    EXPECT_LT(e2.pde, 1e-3) << c;
    EXPECT_LT(e2.ode, 0.35 * e1.ode) << c;
  }
}

TEST(Spectrum, TransportObserver) {
  const auto model = Transport();
  const Errors e1 = ObserverErrors(model, 100), e2 = ObserverErrors(model, 200);
  std::printf("transport §1b: |eig - σ(A-LC)| = %.2e (N=100), %.2e (N=200)\n", e1.ode, e2.ode);
  // Second order (observed 8.3e-2 -> 2.0e-2, ratio 4.2); σ(A − LC) = {−2, −2.5, −3} is faster
  // than σ(A + BK), and the upwind2 phase error grows like |s|³h², hence the larger constant.
  EXPECT_LT(e2.ode, 3e-2);
  EXPECT_LT(e2.ode, 0.35 * e1.ode);
}

TEST(Spectrum, HeatObserver) {
  // σ(A − LC) = {−2, −2.5, −3}: −2.5 nearly coincides with the first target PDE eigenvalue
  // −π²/4 = −2.467; the near-double eigenvalue is ill-conditioned (error ~ sqrt of the
  // perturbation), docs/backstepping.md §7 reports ~2e-2 there. So −2.5 and −π²/4 get a 3e-2 bound, the
  // others the O(h²) bound 3e-3 of the actuator tests.
  const plugins::diffusion::DiffusionModel model(HeatConfig());
  const Plant p = TestPlant();
  for (const int n_grid : {100, 300}) {
    const DiscreteSystem d = model.Discretize(n_grid);
    const BacksteppingDesign bs = DesignBackstepping(model, d, p.A, p.B, p.C, Role::kSensor, p.L);
    const Eigen::VectorXcd eig = Eigs(ObserverErrorSystem(p.A, p.C, d, bs.L_w, bs.Pi2L));
    std::printf("heat §2b N=%d:", n_grid);
    for (Eigen::Index i = 0; i < bs.target_eigenvalues.size(); ++i) {
      const Complex t = bs.target_eigenvalues(i);
      const double err = MatchError(eig, bs.target_eigenvalues.segment(i, 1));
      std::printf(" %.3f: %.2e", t.real(), err);
      if (n_grid == 300) {
        EXPECT_LT(err, std::abs(t.real() + 2.5) < 0.1 ? 3e-2 : 3e-3) << t;
      }
    }
    for (Eigen::Index i = 0; i < 3; ++i) {
      const double err = MatchError(eig, bs.target_pde_eigenvalues.segment(i, 1), true);
      std::printf(" pde %.3f: %.2e", bs.target_pde_eigenvalues(i).real(), err);
      if (n_grid == 300) {
        EXPECT_LT(err, i == 0 ? 3e-2 : 3e-3);
      }
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace pdeode::synthesis::bstest
