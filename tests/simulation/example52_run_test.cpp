// Example 5.2 end to end (`pdeode run` on scenarios/natarajan_ex52.yaml): the observer of
// Theorem 4.4 for the oscillator seen through the absorbing-end string, u = sin 5t. The estimation
// error |w − ŵ| against the paper's values, recomputed to more digits (quoted at each check).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_test_util.h"

namespace pdeode::simulation::testing {
namespace {

constexpr double kDt = 0.02;  // simulation.dt_output of the scenario file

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
  const double e0 = error.row(RowAt(run, 0.0, kDt)).norm();
  const double e5 = error.row(RowAt(run, 5.0, kDt)).norm();
  const double e10 = error.row(RowAt(run, 10.0, kDt)).norm();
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

}  // namespace
}  // namespace pdeode::simulation::testing
