// Characteristic stepping (framework/src/simulation/characteristic_stepper.cpp) on loops with
// closed-form solutions: a delay line alone (exact at the grid times), the oscillator behind a
// unit delay with a step input (the arriving jump: first order in h) and with a smooth input
// (second order), outputs between grid times, a line with reaction, and the loops it refuses.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pdeode/simulation/integrator.h"

namespace pdeode::simulation {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

/// The oscillator w' = [[0, 1], [−1, 0]] w + [0, 1]ᵀ z(0, t) behind the line z_t = z_x + r z on
/// (0, 1), z(1, t) = d(t), by first-order upwind on N cells (α = N): states [w1, w2, z_0 … z_{N−1}].
/// `coupled` false leaves the oscillator out of it (w' = [[0, 1], [−1, 0]] w only).
struct DelayLoop {
  Sparse a;
  Sparse b_ex;
  std::vector<StateRange> lines;
  Eigen::VectorXd x0;
};

DelayLoop OscillatorBehindDelay(int cells, double reaction = 0.0, bool coupled = true) {
  const double alpha = cells;
  const int n = cells + 2;
  std::vector<Eigen::Triplet<double>> entries{{0, 1, 1.0}, {1, 0, -1.0}};
  if (coupled) entries.emplace_back(1, 2, 1.0);
  for (int j = 0; j < cells; ++j) {
    entries.emplace_back(2 + j, 2 + j, -alpha + reaction);
    if (j + 1 < cells) entries.emplace_back(2 + j, 3 + j, alpha);
  }
  DelayLoop loop;
  loop.a.resize(n, n);
  loop.a.setFromTriplets(entries.begin(), entries.end());
  loop.b_ex.resize(n, 1);
  loop.b_ex.insert(n - 1, 0) = alpha;
  loop.lines = {{2, cells}};
  loop.x0 = Eigen::VectorXd::Zero(n);
  loop.x0(0) = 1.0;
  return loop;
}

IntegratorOptions Characteristic(const DelayLoop& loop) {
  IntegratorOptions options;
  options.method = Method::kCharacteristic;
  options.lines = loop.lines;
  return options;
}

/// w(t) for the step input d = 1 from t = 0 (zero initial line): the oscillator is free until
/// the jump arrives at t = 1, then w = e^{Et} w0 + ∫₀^{t−1} e^{Eσ} F dσ = e^{Et} w0 + [1 − cos τ, sin τ].
Eigen::Vector2d StepResponse(double t) {
  const double tau = std::max(0.0, t - 1.0);
  return {std::cos(t) + (1.0 - std::cos(tau)), -std::sin(t) + std::sin(tau)};
}

/// w(t) for d(t) = sin 3t: w = e^{Et} w0 + ∫₁ᵗ [sin(t − s), cos(t − s)] sin 3(s − 1) ds (closed form).
Eigen::Vector2d SineResponse(double t) {
  Eigen::Vector2d w(std::cos(t), -std::sin(t));
  if (t <= 1.0) return w;
  const double tau = t - 1.0;
  // ∫₀^τ sin(τ − σ) sin 3σ dσ = (3 sin τ − sin 3τ)/8, ∫₀^τ cos(τ − σ) sin 3σ dσ = 3 (cos τ − cos 3τ)/8.
  w(0) += (3.0 * std::sin(tau) - std::sin(3.0 * tau)) / 8.0;
  w(1) += 3.0 * (std::cos(tau) - std::cos(3.0 * tau)) / 8.0;
  return w;
}

/// max over the grid times k·dt_output ≤ t_end of |w − exact(t)|.
template <typename Exact>
double MaxError(int cells, Forcing forcing, Exact exact, double t_end = 4.0, double dt_output = 0.05) {
  const DelayLoop loop = OscillatorBehindDelay(cells);
  LinearOdeIntegrator integrator(loop.a, loop.b_ex, std::move(forcing), loop.x0, 0.0, Characteristic(loop));
  double worst = 0.0;
  for (int k = 1; k * dt_output <= t_end + 1e-12; ++k) {
    const double t = k * dt_output;
    integrator.AdvanceTo(t);
    worst = std::max(worst, (integrator.state().head(2) - exact(t)).norm());
  }
  return worst;
}

TEST(CharacteristicStep, IsTheCellTransitTime) {
  const DelayLoop loop = OscillatorBehindDelay(80);
  std::string obstacle;
  EXPECT_DOUBLE_EQ(CharacteristicStep(numerics::SparsePlusLowRank(loop.a), loop.b_ex, loop.lines, &obstacle), 1.0 / 80);
  EXPECT_EQ(obstacle, "");
}

// z(0, t) = d(t − 1) for t ≥ 1, and along the line z(x_j, t) = d(t − 1 + x_j): the nodes hold the
// inflow's samples, to rounding.
TEST(Characteristic, DelayLineIsExactAtTheGridTimes) {
  const DelayLoop loop = OscillatorBehindDelay(64, 0.0, /*coupled=*/false);
  const auto d = [](double t) { return std::sin(3.0 * t) + 0.5 * t; };
  LinearOdeIntegrator integrator(loop.a, loop.b_ex, [&](double t, Eigen::VectorXd& out) { out(0) = d(t); }, loop.x0,
                                 0.0, Characteristic(loop));
  for (const double t : {1.0, 1.5, 2.25, 3.0}) {
    integrator.AdvanceTo(t);
    for (int j = 0; j < 64; ++j) {
      EXPECT_NEAR(integrator.state()(2 + j), d(t - 1.0 + j / 64.0), 1e-13) << "t = " << t << ", node " << j;
    }
  }
  EXPECT_EQ(integrator.Stats().steps, 3 * 64);
}

// With reaction r the line carries e^{r τ} d(t − τ), τ the transit time from the inflow.
TEST(Characteristic, LineWithReactionIsExactAtTheGridTimes) {
  const double r = -0.7;
  const DelayLoop loop = OscillatorBehindDelay(40, r, /*coupled=*/false);
  LinearOdeIntegrator integrator(loop.a, loop.b_ex, [](double t, Eigen::VectorXd& out) { out(0) = std::cos(t); },
                                 loop.x0, 0.0, Characteristic(loop));
  integrator.AdvanceTo(2.0);
  for (int j = 0; j < 40; ++j) {
    const double tau = 1.0 - j / 40.0;
    EXPECT_NEAR(integrator.state()(2 + j), std::exp(r * tau) * std::cos(2.0 - tau), 1e-13) << j;
  }
}

// The step input's jump reaches the oscillator at t = 1. The nodes carry it unsmeared; between
// them the profile is linear, so the oscillator sees a ramp over one cell transit h: an L¹ error
// h/2 in its input, hence |w − exact| ≤ h/2 (|e^{Et}| = 1) and first order in h. (Second-order
// upwind with BDF converges at order 2/3 here: tools/bench and docs/integrators.md.)
TEST(Characteristic, ArrivingJumpConvergesAtFirstOrder) {
  const Forcing step = [](double, Eigen::VectorXd& out) { out(0) = 1.0; };
  std::vector<double> errors;
  for (const int cells : {50, 100, 200, 400}) {
    errors.push_back(MaxError(cells, step, StepResponse));
    EXPECT_LE(errors.back(), 0.5 / cells * (1.0 + 1e-6)) << cells << " cells";
  }
  for (std::size_t k = 1; k < errors.size(); ++k) {
    EXPECT_GE(std::log2(errors[k - 1] / errors[k]), 0.95) << "order between refinements " << k;
  }
}

// A smooth input (continuous at arrival, d(0) = 0): the linear profile between nodes makes the
// error second order.
TEST(Characteristic, SmoothInputConvergesAtSecondOrder) {
  const Forcing sine = [](double t, Eigen::VectorXd& out) { out(0) = std::sin(3.0 * t); };
  std::vector<double> errors;
  for (const int cells : {50, 100, 200}) errors.push_back(MaxError(cells, sine, SineResponse));
  for (std::size_t k = 1; k < errors.size(); ++k) {
    EXPECT_GE(std::log2(errors[k - 1] / errors[k]), 1.9) << "order between refinements " << k;
  }
  EXPECT_LE(errors.back(), 2e-5);
}

// Outputs between grid times (dt_output 0.037 against h = 0.01) are interpolated without
// disturbing the grid: the state at a later grid time is the one reached without them, and the
// values in between are as accurate as the grid's.
TEST(Characteristic, OutputsBetweenGridTimes) {
  const Forcing sine = [](double t, Eigen::VectorXd& out) { out(0) = std::sin(3.0 * t); };
  const DelayLoop loop = OscillatorBehindDelay(100);
  LinearOdeIntegrator plain(loop.a, loop.b_ex, sine, loop.x0, 0.0, Characteristic(loop));
  LinearOdeIntegrator between(loop.a, loop.b_ex, sine, loop.x0, 0.0, Characteristic(loop));
  for (int k = 1; k * 0.037 < 3.0; ++k) {
    between.AdvanceTo(k * 0.037);
    EXPECT_LE((between.state().head(2) - SineResponse(k * 0.037)).norm(), 2e-4) << "t = " << k * 0.037;
  }
  plain.AdvanceTo(3.0);
  between.AdvanceTo(3.0);
  EXPECT_EQ(Eigen::VectorXd(plain.state()), Eigen::VectorXd(between.state()));
}

TEST(CharacteristicStep, RefusesWhatIsNotAnUpwindLine) {
  std::string obstacle;
  // Second-order upwind reads two nodes ahead.
  DelayLoop loop = OscillatorBehindDelay(20);
  loop.a.coeffRef(3, 5) = -10.0;
  EXPECT_EQ(CharacteristicStep(numerics::SparsePlusLowRank(loop.a), loop.b_ex, loop.lines, &obstacle), 0.0);
  EXPECT_NE(obstacle.find("state 3 reads state 5"), std::string::npos) << obstacle;
  // An observer's output injection into a node inside the line.
  loop = OscillatorBehindDelay(20);
  loop.a.coeffRef(5, 0) = 0.3;
  EXPECT_EQ(CharacteristicStep(numerics::SparsePlusLowRank(loop.a), loop.b_ex, loop.lines, &obstacle), 0.0);
  EXPECT_NE(obstacle.find("state 5 reads state 0"), std::string::npos) << obstacle;
  // A non-uniform grid: another rate in one row.
  loop = OscillatorBehindDelay(20);
  loop.a.coeffRef(6, 7) = 19.0;
  EXPECT_EQ(CharacteristicStep(numerics::SparsePlusLowRank(loop.a), loop.b_ex, loop.lines, &obstacle), 0.0);
  EXPECT_NE(obstacle.find("not one uniform upwind line"), std::string::npos) << obstacle;
  // No PDE block at all, and a stepper asked for anyway.
  EXPECT_EQ(CharacteristicStep(numerics::SparsePlusLowRank(loop.a), loop.b_ex, {}, &obstacle), 0.0);
  IntegratorOptions options;
  options.method = Method::kCharacteristic;
  EXPECT_THROW(LinearOdeIntegrator(loop.a, loop.b_ex, {}, loop.x0, 0.0, options), IntegrationError);
}

}  // namespace
}  // namespace pdeode::simulation
