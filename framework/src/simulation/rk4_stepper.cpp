/// `rk4`: the classical fourth-order Runge–Kutta method at a fixed step, for hyperbolic loops
/// whose step is set by the CFL condition (StableRk4Step, rk4_step.cpp). Four products with A a
/// step, the sparse part held row-major (a gather per row, where Eigen's column-major product
/// scatters), and no per-stage vector bookkeeping: on Example 5.2 this is 0.056 → 0.032 s of
/// simulation against ARKODE's ERKStep with a five-stage pair whose weights are RK4's.
#include <fmt/format.h>

#include <cmath>

#include "stepper.h"

namespace pdeode::simulation::detail {
namespace {

class Rk4Stepper final : public Stepper {
 public:
  Rk4Stepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0, const IntegratorOptions& options)
      : rhs_(std::move(rhs)), sparse_(rhs_.a.sparse), x_(x0), t_(t0), h_(options.fixed_step) {
    if (!(h_ > 0.0) || !std::isfinite(h_)) throw IntegrationError("rk4 needs a positive fixed step");
    const Eigen::Index n = x0.size();
    k1_.resize(n), k2_.resize(n), k3_.resize(n), k4_.resize(n), stage_.resize(n);
    d_ = Eigen::VectorXd::Zero(rhs_.b_ex.cols());
    forced_ = static_cast<bool>(rhs_.forcing) && rhs_.b_ex.cols() > 0;
  }

  /// Whole steps to t_out: the outputs are steps, not interpolants (the step divides dt_output;
  /// an interval it does not divide is split into the fewest equal steps no longer than it).
  double AdvanceTo(double t_out) override {
    const double span = t_out - t_;
    if (span <= 0.0) return t_;
    const double ratio = span / h_;
    const auto steps = static_cast<long>(std::abs(ratio - std::round(ratio)) <= 1e-9 * std::max(1.0, ratio)
                                             ? std::max(1.0, std::round(ratio))
                                             : std::ceil(ratio));
    const double h = span / static_cast<double>(steps);
    // The last step ends at t_out exactly: t_ + steps h may round past it (past t_end, where d
    // need not be defined).
    for (long k = 0; k < steps; ++k) {
      Step(t_ + static_cast<double>(k) * h, h, k + 1 == steps ? t_out : t_ + static_cast<double>(k + 1) * h);
    }
    steps_ += steps;
    if (!x_.allFinite()) {
      throw IntegrationError(fmt::format("rk4 (step {:.3g}) diverged before t = {:.6g}: the state is no longer finite",
                                         h, t_out));
    }
    t_ = t_out;
    return t_;
  }

  const double* state() const override { return x_.data(); }

  IntegratorStats Stats() const override {
    IntegratorStats stats;
    stats.steps = steps_;
    stats.rhs_evaluations = 4 * steps_;
    stats.last_step = h_;
    return stats;
  }

 private:
  /// out = A x + B_ex d(t).
  void Rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    out.noalias() = sparse_ * x;
    if (rhs_.a.rank() > 0) out.noalias() += rhs_.a.left * (rhs_.a.right * x);
    if (forced_) {
      rhs_.forcing(t, d_);
      out.noalias() += rhs_.b_ex * d_;
    }
  }

  /// One RK4 step from t by h; `end` is t + h as the grid has it.
  void Step(double t, double h, double end) {
    Rhs(t, x_, k1_);
    stage_ = x_ + (0.5 * h) * k1_;
    Rhs(t + 0.5 * h, stage_, k2_);
    stage_ = x_ + (0.5 * h) * k2_;
    Rhs(t + 0.5 * h, stage_, k3_);
    stage_ = x_ + h * k3_;
    Rhs(end, stage_, k4_);
    x_ += (h / 6.0) * (k1_ + 2.0 * (k2_ + k3_) + k4_);
  }

  LinearRhs rhs_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> sparse_;
  Eigen::VectorXd x_, k1_, k2_, k3_, k4_, stage_, d_;
  double t_;
  double h_;
  bool forced_{false};
  long steps_{0};
};

}  // namespace

std::unique_ptr<Stepper> MakeRk4Stepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                        const IntegratorOptions& options) {
  return std::make_unique<Rk4Stepper>(std::move(rhs), x0, t0, options);
}

}  // namespace pdeode::simulation::detail
