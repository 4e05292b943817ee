// The run metrics (docs/metrics.md) on signals whose answers are known in closed form: the
// edge cases that made the old figures mislead (a state that falls below the integration floor
// long before t_end, a growing signal, a 1 % level never reached).
#include <gtest/gtest.h>

#include <cmath>

#include "pdeode/simulation/metrics.h"

namespace pdeode::simulation {
namespace {

constexpr double kAtol = 1e-10;  // the scenario default: the floor is 100 atol = 1e-8

/// Feeds ‖w(t)‖ = norm(t) at t = 0, dt, ..., t_end with u = 0.
template <typename Norm>
RunMetrics Feed(Norm norm, double t_end, double dt = 0.05) {
  MetricsAccumulator metrics(kAtol);
  const long steps = std::lround(t_end / dt);
  for (long k = 0; k <= steps; ++k) metrics.Add(k * dt, norm(k * dt), Eigen::VectorXd::Zero(1));
  return metrics.Result();
}

TEST(RunMetrics, DecayFitStopsAtTheIntegrationFloor) {
  // Example 5.1's loop decays at 0.5; over t_end = 100 its state reaches 1e-8 at t* = 2 ln(1e8)
  // = 36.84, and below that the integrator's output is noise (here: a constant 1e-12, which the
  // old fit over [50, 100] turned into a decay rate near 0). The window is [t*/2, t*].
  const double t_star = 2.0 * std::log(1e8);
  const RunMetrics m = Feed([](double t) { return std::max(std::exp(-0.5 * t), 1e-12); }, 100.0);
  EXPECT_NEAR(m.decay_rate_fit, 0.5, 1e-12);
  EXPECT_NEAR(m.fit_end, t_star, 0.05);
  EXPECT_NEAR(m.fit_start, 0.5 * m.fit_end, 0.05);
  EXPECT_NEAR(m.time_to_1pct, 2.0 * std::log(100.0), 0.05);
}

TEST(RunMetrics, WholeHorizonWhenTheStateStaysAboveTheFloor) {
  const RunMetrics m = Feed([](double t) { return 2.0 * std::exp(-0.3 * t); }, 20.0);
  EXPECT_NEAR(m.decay_rate_fit, 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(m.fit_start, 10.0);
  EXPECT_DOUBLE_EQ(m.fit_end, 20.0);
}

TEST(RunMetrics, GrowingSignalHasANegativeDecayRateAndNeverSettles) {
  // A perturbed loop that grows: ‖w‖ = e^{0.035 t} (1.5 + cos t) / 2.5, about 33 by t = 100 (the
  // old fit read such a loop as decaying). The fit is the growth rate, negative.
  const RunMetrics m = Feed([](double t) { return std::exp(0.035 * t) * (1.5 + std::cos(t)) / 2.5; }, 100.0);
  EXPECT_LT(m.decay_rate_fit, 0.0);
  EXPECT_NEAR(m.decay_rate_fit, -0.035, 5e-3);  // the oscillation biases a 50-unit fit by < 5e-3
  EXPECT_TRUE(std::isnan(m.time_to_1pct));
  EXPECT_DOUBLE_EQ(m.fit_end, 100.0);
}

TEST(RunMetrics, OnePercentNotReachedIsNaNNotTEnd) {
  const RunMetrics m = Feed([](double t) { return std::exp(-0.1 * t); }, 20.0);  // 13.5 % at t_end
  EXPECT_TRUE(std::isnan(m.time_to_1pct));
  EXPECT_NEAR(m.final_norm, std::exp(-2.0), 1e-15);
}

TEST(RunMetrics, OnePercentReachedIsTheLastTimeAboveIt) {
  // ‖w‖ = e^{−t} dips below 1 % at ln 100 = 4.605; the last output time above it is 4.60.
  const RunMetrics m = Feed([](double t) { return std::exp(-t); }, 10.0);
  EXPECT_NEAR(m.time_to_1pct, 4.60, 1e-12);
}

TEST(RunMetrics, ZeroSignalHasNoFitAndNoOnePercentLevel) {
  const RunMetrics m = Feed([](double) { return 0.0; }, 5.0);
  EXPECT_TRUE(std::isnan(m.decay_rate_fit));
  EXPECT_TRUE(std::isnan(m.fit_start));
  EXPECT_TRUE(std::isnan(m.time_to_1pct));
}

TEST(RunMetrics, BlownUpRunHasNotReachedOnePercent) {
  // The norm decays below 1 % and then the integration blows up to NaN: not "reached".
  const RunMetrics m = Feed([](double t) { return t < 8.0 ? std::exp(-t) : std::nan(""); }, 10.0);
  EXPECT_TRUE(std::isnan(m.time_to_1pct));
  EXPECT_NEAR(m.decay_rate_fit, 1.0, 1e-12);  // the fit stops at the first non-finite norm
}

TEST(RunMetrics, ControlEnergyIsTheTrapezoidOfTheSquaredInput) {
  // u(t) = t on [0, 1] with dt = 0.5: trapezoid of t² = 0.25 (0 + 0.25) + 0.25 (0.25 + 1) = 0.375.
  MetricsAccumulator metrics(kAtol);
  for (const double t : {0.0, 0.5, 1.0}) metrics.Add(t, 1.0, Eigen::VectorXd::Constant(1, t));
  const RunMetrics m = metrics.Result();
  EXPECT_DOUBLE_EQ(m.control_energy, 0.375);
  EXPECT_DOUBLE_EQ(m.peak_control, 1.0);
  EXPECT_TRUE(std::isnan(m.time_to_1pct));  // constant ‖w‖: never below 1 %
}

}  // namespace
}  // namespace pdeode::simulation
