// Example 5.2 end to end (`pdeode run` on scenarios/natarajan_ex52.yaml): the observer of
// Theorem 4.4 for the oscillator seen through the absorbing-end string, u = sin 5t. The estimation
// error |w − ŵ| against the paper's values, recomputed to more digits (quoted at each check).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <cstdio>

#include "sim_test_util.h"

namespace pdeode::simulation::testing {
namespace {

constexpr double kDt52 = 0.02;  // simulation.dt_output of the scenario file

TEST(Example52Run, ObserverErrorMatchesTheReference) {
  const ScratchDir scratch;
  const auto file = scratch / "ex52.h5";
  // The file's N = 200; t_end 10 instead of 15 (the last checked time) for speed.
  RunOk(Ex52(), file, {"simulation.t_end=10"});
  const H5File h5(file, H5File::Mode::kReadOnly);
  ASSERT_EQ(ReadStringAttribute(file, "/", "status"), "complete");
  const Eigen::MatrixXd error = h5.ReadMatrix("/trajectory/error");
  const Eigen::MatrixXd w = h5.ReadMatrix("/trajectory/w"), w_hat = h5.ReadMatrix("/trajectory/w_hat");
  const RunFile run = ReadRun(file);
  ASSERT_EQ(error.cols(), 2);
  ASSERT_EQ(error.rows(), run.t.size());
  // /trajectory/error is w − ŵ, as documented.
  EXPECT_LT((error - (w - w_hat)).cwiseAbs().maxCoeff(), 1e-12);
  const double e0 = error.row(RowAt(run, 0.0, kDt52)).norm();
  const double e5 = error.row(RowAt(run, 5.0, kDt52)).norm();
  const double e10 = error.row(RowAt(run, 10.0, kDt52)).norm();
  std::printf("ex52: |w - w_hat| = %.6g (t=0), %.6g (t=5), %.6g (t=10)\n", e0, e5, e10);
  // t = 0: ŵ(0) = 0, so the error is |w(0)| = |[−1, 2]| = √5 exactly.
  EXPECT_NEAR(e0, std::sqrt(5.0), 1e-12);
  // t = 5: ≈ 0.12 in the reference, given to 2 digits; ±10% covers that rounding (±4%) and the
  // discretization of the string (N = 200, the wave's delay e^{−s} resolved to O(h)).
  // Measured: 0.12107.
  EXPECT_NEAR(e5, 0.12, 0.012);
  // t = 10: "about 1e-3"; the error decays like e^{−t} (slowest observer pole −1) modulated by
  // the oscillation, so the reference only fixes the order of magnitude: [3e-4, 3e-3].
  // Measured: 8.28e-4.
  EXPECT_GT(e10, 3e-4);
  EXPECT_LT(e10, 3e-3);
}

/// Mean and max of |y(t) − w₁(t − 1)| over t ∈ [1.2, t_end]: the absorbing-end string is an exact
/// unit delay (G(s) = e^{−s}), so the measured output is the plant's first state one time unit
/// late (w₁ between output times by linear interpolation, error O(dt²) ≈ 4e-4 · |w₁''| / 8).
std::pair<double, double> DelayError(const RunFile& run, const Eigen::MatrixXd& w, const Eigen::MatrixXd& y) {
  double sum = 0.0, worst = 0.0;
  int count = 0;
  for (Eigen::Index i = 0; i < run.t.size(); ++i) {
    const double t = run.t(i);
    if (t < 1.2) continue;
    const double s = (t - 1.0) / kDt52;
    const auto k = static_cast<Eigen::Index>(std::floor(s));
    const double delayed = w(k, 0) + (s - k) * (w(std::min(k + 1, w.rows() - 1), 0) - w(k, 0));
    const double e = std::abs(y(i, 0) - delayed);
    sum += e;
    worst = std::max(worst, e);
    ++count;
  }
  return {sum / count, worst};
}

TEST(Example52Run, Rk4AtItsStableStepKeepsTheErrorHistoryAndTheDelay) {
  // The default for a hyperbolic loop (RK4 at 90 % of its stability limit) against CVODE's BDF
  // at rtol 1e-8, which resolves every discrete mode in time. N = 100, t_end = 10.
  const ScratchDir scratch;
  const auto rk4 = scratch / "rk4.h5", bdf = scratch / "bdf.h5";
  RunOk(Ex52(), rk4, {"pde.resolution=100", "simulation.t_end=10"});
  RunOk(Ex52(), bdf, {"pde.resolution=100", "simulation.t_end=10", "simulation.integrator=bdf"});
  ASSERT_EQ(ReadStringAttribute(rk4, "/", "integrator"), "rk4");
  const H5File a(rk4, H5File::Mode::kReadOnly), b(bdf, H5File::Mode::kReadOnly);
  // The fastest discrete mode of the string at N = 100 is |λ| ≈ 2 c N = 200 (both copies):
  // h |λ| stays below 0.9 · 2.6156 and, rounded to divide dt_output, above half of it.
  const double step = a.GetRealAttribute("/", "integrator_step");
  EXPECT_LE(step * 200.0, 0.9 * 2.6156 * 1.01);
  EXPECT_GE(step * 200.0, 0.45 * 2.6156);
  const RunFile run = ReadRun(rk4);
  const Eigen::MatrixXd ea = a.ReadMatrix("/trajectory/error"), eb = b.ReadMatrix("/trajectory/error");
  for (const double t : {5.0, 10.0}) {
    const double x = ea.row(RowAt(run, t, kDt52)).norm(), reference = eb.row(RowAt(run, t, kDt52)).norm();
    // Measured: relative differences 1.1e-5 (t = 5) and 1.3e-5 (t = 10); the issue asks 2 digits.
    EXPECT_NEAR(x / reference, 1.0, 1e-3) << "t = " << t;
  }
  // Against the exact delay, RK4's damping of the unresolved fastest modes (|R(i h ω)| < 1 near
  // the CFL limit) removes the dispersive ringing behind the fronts that BDF at tight tolerance
  // keeps: measured mean 3.0e-4 vs 1.5e-3 and max 0.027 vs 0.056.
  const auto [mean_rk4, max_rk4] = DelayError(run, a.ReadMatrix("/trajectory/w"), a.ReadMatrix("/trajectory/y"));
  const auto [mean_bdf, max_bdf] = DelayError(run, b.ReadMatrix("/trajectory/w"), b.ReadMatrix("/trajectory/y"));
  std::printf("ex52 delay error: rk4 mean %.3g max %.3g; bdf mean %.3g max %.3g\n", mean_rk4, max_rk4, mean_bdf,
              max_bdf);
  EXPECT_LT(mean_rk4, 0.5 * mean_bdf);
  EXPECT_LE(max_rk4, max_bdf);
}

}  // namespace
}  // namespace pdeode::simulation::testing
