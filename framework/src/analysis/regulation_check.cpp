#include "pdeode/analysis/regulation_check.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "pdeode/core/error.h"
#include "pdeode/numerics/block_shifted_solver.h"
#include "pdeode/numerics/shifted_low_rank_solver.h"
#include "pdeode/synthesis/discrete_cascade.h"

namespace pdeode::analysis {

namespace {

/// [[M, ω I], [−ω I, M]] for M = S + P Q, kept sparse plus low rank (P and Q twice,
/// block-diagonal); M itself at ω = 0, where the solution is real.
numerics::SparsePlusLowRank RealForm(const numerics::SparsePlusLowRank& m, double omega) {
  using synthesis::BlockBuilder;
  if (omega == 0.0) return m;
  const Eigen::Index n = m.rows();
  const Eigen::Index r = m.rank();
  SparseMatrix identity(n, n);
  identity.setIdentity();
  BlockBuilder s(2 * n, 2 * n), p(2 * n, 2 * r), q(2 * r, 2 * n);
  s.Add(0, 0, m.sparse);
  s.Add(n, n, m.sparse);
  s.Add(0, n, identity, omega);
  s.Add(n, 0, identity, -omega);
  numerics::SparsePlusLowRank real_form(s.Build());
  if (r > 0) {
    p.Add(0, 0, m.left);
    p.Add(n, r, m.left);
    q.Add(0, 0, m.right);
    q.Add(r, n, m.right);
    real_form.left = p.Build();
    real_form.right = q.Build();
  }
  return real_form;
}

/// α I + β M factored by the loop's blocks where it has them (numerics/block_shifted_solver.h:
/// the real form's blocks are a grid's real and imaginary parts, which ω links, and one
/// factorization serves the plate and its copy in the controller), else as a whole by KLU.
class ShiftedSolver {
 public:
  explicit ShiftedSolver(const numerics::SparsePlusLowRank& m) : blocks_(numerics::BlockShiftedSolver::Create(m)) {
    if (!blocks_) whole_ = std::make_unique<numerics::ShiftedLowRankSolver>(m);
  }
  void Factor(double alpha, double beta) {
    if (blocks_) {
      blocks_->Factor(alpha, beta);
    } else {
      whole_->Factor(alpha, beta);
    }
  }
  void Solve(double* x) const {
    if (blocks_) {
      blocks_->Solve(x);
    } else {
      whole_->Solve(x);
    }
  }

 private:
  std::unique_ptr<numerics::BlockShiftedSolver> blocks_;
  std::unique_ptr<numerics::ShiftedLowRankSolver> whole_;
};

double MaxAbsRowSum(const SparseMatrix& m) {
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(m.rows());
  for (int k = 0; k < m.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(m, k); it; ++it) sums(it.row()) += std::abs(it.value());
  }
  return sums.size() > 0 ? sums.maxCoeff() : 0.0;
}

/// Refinement steps of the shifted solve; at a contraction of 1e-3 five reach rounding.
constexpr int kRefinements = 12;

/// x = (−M)⁻¹ b column by column, refined against M with the factored shifted solver; false
/// when a column's residual does not fall to 1e-12 (‖b‖ + ‖M‖ ‖x‖), a backward error that rounding
/// reaches (`norm` bounds ‖S‖, which dominates ‖M‖ for a discretized PDE).
bool SolveRefined(const ShiftedSolver& solver, const numerics::SparsePlusLowRank& m, double norm,
                  const Eigen::MatrixXd& b, Eigen::MatrixXd* x_re, Eigen::MatrixXd* x_im) {
  const Eigen::Index n = b.rows(), size = m.rows();  // 2 n for a real form, n at ω = 0
  Eigen::VectorXd rhs(size), x(size), residual(size), step(size);
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    rhs.head(n) = b.col(j);
    rhs.tail(size - n).setZero();
    x = rhs;
    solver.Solve(x.data());
    double last = std::numeric_limits<double>::infinity();
    for (int refinement = 0; refinement <= kRefinements; ++refinement) {
      m.Apply(x.data(), residual.data());  // r = rhs − (−M x)
      residual += rhs;
      const double now = residual.norm();
      // Refined to rounding, or no longer gaining (a step that does not halve the residual).
      const bool stalled = now > 0.5 * last;
      last = std::min(last, now);
      if (!(now > 1e-15 * rhs.norm()) || stalled || refinement == kRefinements) break;
      step = residual;
      solver.Solve(step.data());
      x += step;
    }
    if (!(last <= 1e-12 * (rhs.norm() + norm * x.norm()))) return false;
    x_re->col(j) = x.head(n);
    x_im->col(j) = size > n ? Eigen::VectorXd(x.tail(n)) : Eigen::VectorXd::Zero(n);
  }
  return true;
}

/// The same solve by GMRES right-preconditioned with the shifted solver, where the stationary
/// refinement stalls: the loop's gain terms (B_h K, with ‖B_h‖ ∝ 1/h) make the Woodbury solve of
/// M − σ I lose digits as N grows (a contraction above 1/2 at N = 2000), which a Krylov method
/// on the preconditioned operator −M P still resolves. Restarted every 40 steps, at most 400.
bool SolveGmres(const ShiftedSolver& solver, const numerics::SparsePlusLowRank& m, double norm,
                const Eigen::MatrixXd& b, Eigen::MatrixXd* x_re, Eigen::MatrixXd* x_im) {
  const Eigen::Index n = b.rows(), size = m.rows();
  constexpr int kRestart = 40, kMaxSteps = 400;
  // y ↦ −M P y
  const auto op = [&](const Eigen::VectorXd& y, Eigen::VectorXd* out) {
    Eigen::VectorXd p = y;
    solver.Solve(p.data());
    out->resize(size);
    m.Apply(p.data(), out->data());
    *out = -*out;
  };
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
    rhs.head(n) = b.col(j);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(size), x = Eigen::VectorXd::Zero(size);
    bool converged = false;
    for (int steps = 0; steps < kMaxSteps && !converged;) {
      Eigen::VectorXd r(size), ay(size);
      op(y, &ay);
      r = rhs - ay;
      const double beta = r.norm();
      x = y;
      solver.Solve(x.data());
      if (!(beta > 1e-13 * (rhs.norm() + norm * x.norm()))) {
        converged = true;
        break;
      }
      Eigen::MatrixXd basis(size, kRestart + 1);
      Eigen::MatrixXd hessenberg = Eigen::MatrixXd::Zero(kRestart + 1, kRestart);
      basis.col(0) = r / beta;
      int k = 0;
      for (; k < kRestart && steps < kMaxSteps; ++k, ++steps) {
        Eigen::VectorXd w(size);
        op(basis.col(k), &w);
        for (int i = 0; i <= k; ++i) {  // modified Gram–Schmidt
          hessenberg(i, k) = basis.col(i).dot(w);
          w -= hessenberg(i, k) * basis.col(i);
        }
        hessenberg(k + 1, k) = w.norm();
        if (!(hessenberg(k + 1, k) > 0.0)) {
          ++k;
          break;
        }
        basis.col(k + 1) = w / hessenberg(k + 1, k);
      }
      // min ‖β e1 − H c‖ by a QR least-squares solve.
      Eigen::VectorXd target = Eigen::VectorXd::Zero(k + 1);
      target(0) = beta;
      const Eigen::VectorXd c = hessenberg.topLeftCorner(k + 1, k).colPivHouseholderQr().solve(target);
      y += basis.leftCols(k) * c;
    }
    if (!converged) {
      Eigen::VectorXd ay(size);
      op(y, &ay);
      x = y;
      solver.Solve(x.data());
      if (!((rhs - ay).norm() <= 1e-12 * (rhs.norm() + norm * x.norm()))) return false;
    }
    x_re->col(j) = x.head(n);
    x_im->col(j) = size > n ? Eigen::VectorXd(x.tail(n)) : Eigen::VectorXd::Zero(n);
  }
  return true;
}

}  // namespace

std::vector<RegulationTransfer> RegulationTransfers(const simulation::ClosedLoop& loop) {
  PDEODE_DEMAND(loop.regulation.has_value());
  const auto& regulation = *loop.regulation;
  const Eigen::Index n = loop.A.rows();
  const Eigen::MatrixXd b = Eigen::MatrixXd(loop.B_ex);
  const Eigen::MatrixXd e = Eigen::MatrixXd(regulation.error);
  const Eigen::MatrixXd e_ex = Eigen::MatrixXd(regulation.error_ex);
  std::vector<RegulationTransfer> transfers;
  for (const double omega : regulation.frequencies) {
    const numerics::SparsePlusLowRank real_form = RealForm(loop.A, omega);
    // −[[A, ω I], [−ω I, A]] [x_r; x_i] = [b; 0]  ⇔  (i ω − A)(x_r + i x_i) = b. The sparse part
    // alone is singular at the exosystem's frequencies whenever the feedback is kept low-rank (the
    // internal model's blocks, an insulated PDE's eigenvalue 0, are moved only by it), so M − σ I
    // is factored instead and the solve refined against M itself: the error contracts by
    // σ ‖(M − σ I)⁻¹‖ ≈ σ / dist(σ(A), i ω) per step (1e-3 for the plate of docs/regulation.md).
    // σ starts at 1e-8 ‖S‖ and grows where the Woodbury capacitance of the nearly singular
    // M − σ I is itself singular (a MIMO observer's rank-36 update) or the refinement stalls.
    const double norm = MaxAbsRowSum(real_form.sparse) + 1.0;
    Eigen::MatrixXd x_re(n, b.cols()), x_im(n, b.cols());
    bool solved = false;
    for (const double relative_shift : {1e-8, 1e-6, 1e-4, 1e-2}) {
      ShiftedSolver solver(real_form);
      try {
        solver.Factor(relative_shift * norm, -1.0);
      } catch (const NumericalError&) {
        continue;
      }
      solved = SolveRefined(solver, real_form, norm, b, &x_re, &x_im) ||
               SolveGmres(solver, real_form, norm, b, &x_re, &x_im);
      if (solved) break;
    }
    if (!solved) {
      throw NumericalError(fmt::format(
          "the regulation check: (i omega - A_cl) x = b at omega = {:g} (regulation.frequencies) could not be "
          "solved to rounding (the closed loop has an eigenvalue at or very near i omega: it does not regulate there)",
          omega));
    }
    const Eigen::MatrixXd t_re = e * x_re + e_ex;
    const Eigen::MatrixXd t_im = e * x_im;
    RegulationTransfer transfer;
    transfer.omega = omega;
    transfer.norm = std::hypot(t_re.norm(), t_im.norm());
    const double scale = e.norm() * std::hypot(x_re.norm(), x_im.norm()) + e_ex.norm();
    transfer.relative = scale > 0.0 ? transfer.norm / scale : 0.0;
    transfers.push_back(transfer);
  }
  return transfers;
}

}  // namespace pdeode::analysis
