/// Characteristic stepping for loops whose PDE part is a transport line (docs/integrators.md,
/// "Transport: stepping along the characteristics").
///
/// A line is a block of the loop whose rows, but the last, read
///     ż_j = α (z_{j+1} − z_j) + r z_j,      j = 0 .. n − 2,
/// and nothing else, and whose last row (the node next to the inflow) is
///     ż_{n−1} = α (u − z_{n−1}) + r z_{n−1},   u = any linear function of the loop state and d(t)
/// (a law's weight on z_{n−1} itself included: u is read off as (row · x − (r − α) z_{n−1}) / α).
/// This is first-order upwind for z_t = c z_x + r z with α = c/h. Along the characteristics the
/// PDE is solved exactly by a shift at the step Δt = 1/α = h/c (Courant number 1):
///     z_j(t + Δt) = e^{rΔt} z_{j+1}(t),      z_{n−1}(t + Δt) = e^{rΔt} u(t),
/// so the nodes carry the exact solution for the initial profile and the inflow samples.
/// The rest of the loop (the ODE, a finite-dimensional controller or observer), x_R, solves
///     ẋ_R = A_RR x_R + A_RL x_L(t) + B_R d(t)
/// exactly over the step for x_L(t) linear between its values at the two ends (the profile
/// between nodes is linear), with the exponentials of the block matrix
///     M = [[A_RR, I, 0], [0, 0, I/Δt], [0, 0, 0]],   exp(M s) = [[e^{A s}, Φ1(s), Φ2(s)], …],
///     Φ1(s) = ∫₀ˢ e^{A(s−σ)} dσ,   Φ2(s) = ∫₀ˢ e^{A(s−σ)} σ/Δt dσ   (Van Loan 1978),
/// and d(t) by three-point Gauss–Legendre quadrature against e^{A(s−σ)} (exact for d of degree 5).
/// A jump in the inflow is carried without smearing; the ODE sees it as a ramp over one step,
/// an L¹ error of order Δt.
#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <array>
#include <cmath>
#include <utility>

#include "stepper.h"

namespace pdeode::simulation {

namespace detail {
namespace {

using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// The largest loop part outside the lines that is integrated densely (its exponential is of a
/// 3·R × 3·R matrix, computed once).
constexpr Eigen::Index kMaxRestStates = 200;

bool Same(double a, double b, double scale) { return std::abs(a - b) <= 1e-12 * scale; }

struct LinePlan {
  double alpha{0.0};     ///< c/h: the step is 1/α
  double diagonal{0.0};  ///< r − α, the lines' diagonal entry
  double decay{1.0};     ///< e^{r Δt}: the reaction over one step
  std::vector<StateRange> lines;
  std::vector<Eigen::Index> rest;  ///< states outside every line
  std::string obstacle;            ///< why the loop has no such lines ("" when it has)
};

/// Checks one candidate block: its shift rows and its inflow row. Returns "" or what is not so.
std::string CheckLine(const RowSparse& a, const RowSparse& b_ex, const StateRange& line, double* alpha,
                      double* diagonal) {
  if (line.size < 2) return fmt::format("the block at state {} has fewer than two states", line.offset);
  const Eigen::Index head = line.offset + line.size - 1;
  for (Eigen::Index i = line.offset; i < head; ++i) {
    double on = 0.0, next = 0.0;
    for (RowSparse::InnerIterator it(a, i); it; ++it) {
      if (it.value() == 0.0) continue;
      if (it.col() == i) {
        on = it.value();
      } else if (it.col() == i + 1) {
        next = it.value();
      } else {
        return fmt::format("state {} reads state {} (a shift row reads only itself and the next node)", i,
                           it.col());
      }
    }
    if (!(next > 0.0)) return fmt::format("state {} does not move toward the outflow (no positive shift entry)", i);
    if (*alpha == 0.0) *alpha = next, *diagonal = on;
    if (!Same(next, *alpha, *alpha) || !Same(on, *diagonal, *alpha)) {
      return fmt::format("state {} has the rates ({:.17g}, {:.17g}), another node ({:.17g}, {:.17g}): not one "
                         "uniform upwind line", i, on, next, *diagonal, *alpha);
    }
    for (RowSparse::InnerIterator it(b_ex, i); it; ++it) {
      if (it.value() != 0.0) return fmt::format("the exogenous input enters state {} inside the line", i);
    }
  }
  return {};
}

LinePlan PlanLines(const RowSparse& a, const RowSparse& b_ex, const std::vector<StateRange>& candidates) {
  LinePlan plan;
  if (candidates.empty()) {
    plan.obstacle = "the loop has no PDE block";
    return plan;
  }
  std::vector<bool> in_line(static_cast<std::size_t>(a.rows()), false);
  for (const StateRange& line : candidates) {
    if (line.offset < 0 || line.size < 0 || line.offset + line.size > a.rows()) {
      plan.obstacle = "a PDE block lies outside the loop";
      return plan;
    }
    plan.obstacle = CheckLine(a, b_ex, line, &plan.alpha, &plan.diagonal);
    if (!plan.obstacle.empty()) return plan;
    plan.lines.push_back(line);
    for (Eigen::Index i = line.offset; i < line.offset + line.size; ++i) in_line[static_cast<std::size_t>(i)] = true;
  }
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    if (!in_line[static_cast<std::size_t>(i)]) plan.rest.push_back(i);
  }
  if (static_cast<Eigen::Index>(plan.rest.size()) > kMaxRestStates) {
    plan.obstacle = fmt::format("{} states outside the lines, more than the {} integrated densely", plan.rest.size(),
                                kMaxRestStates);
    return plan;
  }
  const double r = plan.diagonal + plan.alpha;
  plan.decay = std::exp(r / plan.alpha);
  return plan;
}

/// The exponentials of one step length s (full steps share one set).
struct StepMatrices {
  Eigen::MatrixXd e0, e1, e2;              ///< e^{A s}, Φ1(s), Φ2(s)
  std::array<Eigen::MatrixXd, 3> gauss;    ///< e^{A (s − σ_k)} w_k s, the forcing's quadrature
  std::array<double, 3> nodes{};           ///< σ_k
};

StepMatrices MatricesFor(const Eigen::MatrixXd& a_rr, double s, double dt, bool forcing) {
  const Eigen::Index r = a_rr.rows();
  StepMatrices out;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3 * r, 3 * r);
  m.topLeftCorner(r, r) = a_rr * s;
  m.block(0, r, r, r).setIdentity();
  m.block(0, r, r, r) *= s;
  m.block(r, 2 * r, r, r).setIdentity();
  m.block(r, 2 * r, r, r) *= s / dt;
  const Eigen::MatrixXd p = m.exp();
  out.e0 = p.topLeftCorner(r, r);
  out.e1 = p.block(0, r, r, r);
  out.e2 = p.block(0, 2 * r, r, r);
  if (forcing) {
    // Gauss–Legendre on [0, s]: nodes s (1 ∓ √(3/5))/2 and s/2, weights 5/18, 5/18, 8/18.
    const double q = std::sqrt(0.6);
    const std::array<double, 3> unit_nodes{(1.0 - q) / 2.0, 0.5, (1.0 + q) / 2.0};
    const std::array<double, 3> weights{5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    for (std::size_t k = 0; k < 3; ++k) {
      out.nodes[k] = unit_nodes[k] * s;
      out.gauss[k] = (a_rr * (s - out.nodes[k])).exp() * (weights[k] * s);
    }
  }
  return out;
}

class CharacteristicStepper final : public Stepper {
 public:
  CharacteristicStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0, const IntegratorOptions& options)
      : rhs_(std::move(rhs)), x_(x0), out_(x0), t0_(t0) {
    const RowSparse a = rhs_.a.Assembled();
    b_ex_ = rhs_.b_ex;
    plan_ = PlanLines(a, b_ex_, options.lines);
    if (!plan_.obstacle.empty()) throw IntegrationError("characteristic stepping: " + plan_.obstacle);
    dt_ = 1.0 / plan_.alpha;
    const auto r = static_cast<Eigen::Index>(plan_.rest.size());
    // The rest's rows of A, split into A_RR (dense, its own columns) and A_RL (the line columns).
    std::vector<Eigen::Triplet<double>> rows;
    a_rr_ = Eigen::MatrixXd::Zero(r, r);
    std::vector<Eigen::Index> rest_index(static_cast<std::size_t>(a.cols()), -1);
    for (Eigen::Index k = 0; k < r; ++k) rest_index[static_cast<std::size_t>(plan_.rest[static_cast<std::size_t>(k)])] = k;
    for (Eigen::Index k = 0; k < r; ++k) {
      for (RowSparse::InnerIterator it(a, plan_.rest[static_cast<std::size_t>(k)]); it; ++it) {
        const Eigen::Index in_rest = rest_index[static_cast<std::size_t>(it.col())];
        if (in_rest >= 0) {
          a_rr_(k, in_rest) += it.value();
        } else {
          rows.emplace_back(k, it.col(), it.value());
        }
      }
    }
    a_rl_.resize(r, a.cols());
    a_rl_.setFromTriplets(rows.begin(), rows.end());
    b_r_ = Eigen::MatrixXd::Zero(r, b_ex_.cols());
    for (Eigen::Index k = 0; k < r; ++k) {
      for (RowSparse::InnerIterator it(b_ex_, plan_.rest[static_cast<std::size_t>(k)]); it; ++it) b_r_(k, it.col()) = it.value();
    }
    // The inflow rows: u_line = (A_head · x − diagonal · x_head + B_head d) / α.
    for (const StateRange& line : plan_.lines) {
      const Eigen::Index head = line.offset + line.size - 1;
      inflow_rows_.push_back(a.row(head));
      inflow_forcing_.push_back(b_ex_.row(head));
    }
    forced_ = static_cast<bool>(rhs_.forcing) && b_ex_.cols() > 0;
    full_ = MatricesFor(a_rr_, dt_, dt_, forced_);
    d_ = Eigen::VectorXd::Zero(b_ex_.cols());
  }

  double AdvanceTo(double t_out) override {
    const double slack = 1e-9 * dt_;
    while (t0_ + static_cast<double>(steps_ + 1) * dt_ <= t_out + slack) {
      Step(dt_, full_, x_);
      ++steps_;
    }
    // An output between grid times: the same step, partial, on a copy (the grid stays).
    out_ = x_;
    const double partial = t_out - (t0_ + static_cast<double>(steps_) * dt_);
    if (partial > slack) Step(partial, MatricesFor(a_rr_, partial, dt_, forced_), out_);
    if (!out_.allFinite()) {
      throw IntegrationError(fmt::format("characteristic stepping (step {:.3g}) diverged before t = {:.6g}: the "
                                         "state is no longer finite", dt_, t_out));
    }
    return t_out;
  }

  const double* state() const override { return out_.data(); }

  IntegratorStats Stats() const override {
    IntegratorStats stats;
    stats.steps = steps_;
    stats.rhs_evaluations = 0;  // no A x products: shifts, and small dense products for the rest
    stats.last_step = dt_;
    return stats;
  }

 private:
  Eigen::VectorXd Forcing(double t) {
    if (!forced_) return d_;
    rhs_.forcing(t, d_);
    return d_;
  }

  /// x ← the state s ≤ Δt after the grid time of x (s < Δt: an output between grid times).
  void Step(double s, const StepMatrices& m, Eigen::VectorXd& x) {
    const double t_n = t0_ + static_cast<double>(steps_) * dt_;
    const Eigen::VectorXd d_n = Forcing(t_n);
    // The lines at the end of the full step, and their change over it (zero outside the lines).
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(x.size());
    for (std::size_t k = 0; k < plan_.lines.size(); ++k) {
      const StateRange& line = plan_.lines[k];
      const Eigen::Index head = line.offset + line.size - 1;
      double inflow = inflow_rows_[k].dot(x) - plan_.diagonal * x(head);
      if (forced_) inflow += inflow_forcing_[k].dot(d_n);
      inflow /= plan_.alpha;
      for (Eigen::Index i = line.offset; i < head; ++i) delta(i) = plan_.decay * x(i + 1) - x(i);
      delta(head) = plan_.decay * inflow - x(head);
    }
    // The rest: exact for lines linear in time over the step, quadrature for d(t).
    const auto r = static_cast<Eigen::Index>(plan_.rest.size());
    Eigen::VectorXd x_r(r);
    for (Eigen::Index k = 0; k < r; ++k) x_r(k) = x(plan_.rest[static_cast<std::size_t>(k)]);
    Eigen::VectorXd next = m.e0 * x_r + m.e1 * (a_rl_ * x) + m.e2 * (a_rl_ * delta);
    if (forced_) {
      for (std::size_t k = 0; k < 3; ++k) next += m.gauss[k] * (b_r_ * Forcing(t_n + m.nodes[k]));
    }
    const double theta = s / dt_;
    for (const StateRange& line : plan_.lines) {
      x.segment(line.offset, line.size) += theta * delta.segment(line.offset, line.size);
    }
    for (Eigen::Index k = 0; k < r; ++k) x(plan_.rest[static_cast<std::size_t>(k)]) = next(k);
  }

  LinearRhs rhs_;
  RowSparse b_ex_;
  LinePlan plan_;
  Eigen::MatrixXd a_rr_;
  RowSparse a_rl_;  ///< the rest's rows, the line columns only
  Eigen::MatrixXd b_r_;
  std::vector<Eigen::SparseVector<double>> inflow_rows_;
  std::vector<Eigen::SparseVector<double>> inflow_forcing_;
  bool forced_{false};
  StepMatrices full_;
  Eigen::VectorXd x_;    ///< the state at the last grid time t0 + steps·Δt
  Eigen::VectorXd out_;  ///< the state at the last output time
  Eigen::VectorXd d_;
  double t0_;
  double dt_{0.0};
  long steps_{0};
};

}  // namespace

std::unique_ptr<Stepper> MakeCharacteristicStepper(LinearRhs rhs, const Eigen::VectorXd& x0, double t0,
                                                   const IntegratorOptions& options) {
  return std::make_unique<CharacteristicStepper>(std::move(rhs), x0, t0, options);
}

}  // namespace detail

double CharacteristicStep(const numerics::SparsePlusLowRank& a, const Eigen::SparseMatrix<double>& b_ex,
                          const std::vector<StateRange>& lines, std::string* obstacle) {
  const detail::RowSparse rows = a.Assembled();
  const detail::RowSparse b_rows = b_ex;
  const detail::LinePlan plan = detail::PlanLines(rows, b_rows, lines);
  if (obstacle != nullptr) *obstacle = plan.obstacle;
  return plan.obstacle.empty() ? 1.0 / plan.alpha : 0.0;
}

}  // namespace pdeode::simulation
