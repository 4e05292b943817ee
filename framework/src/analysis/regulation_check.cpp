#include "pdeode/analysis/regulation_check.h"

#include "pdeode/core/error.h"
#include "pdeode/numerics/shifted_low_rank_solver.h"
#include "pdeode/synthesis/discrete_cascade.h"

namespace pdeode::analysis {

namespace {

/// [[M, ω I], [−ω I, M]] for M = S + P Q, kept sparse plus low rank (P and Q twice, block-diagonal).
numerics::SparsePlusLowRank RealForm(const numerics::SparsePlusLowRank& m, double omega) {
  using synthesis::BlockBuilder;
  const Eigen::Index n = m.rows();
  const Eigen::Index r = m.rank();
  SparseMatrix identity(n, n);
  identity.setIdentity();
  BlockBuilder s(2 * n, 2 * n), p(2 * n, 2 * r), q(2 * r, 2 * n);
  s.Add(0, 0, m.sparse);
  s.Add(n, n, m.sparse);
  if (omega != 0.0) {
    s.Add(0, n, identity, omega);
    s.Add(n, 0, identity, -omega);
  }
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
    numerics::ShiftedLowRankSolver solver(real_form);
    // −[[A, ω I], [−ω I, A]] [x_r; x_i] = [b; 0]  ⇔  (i ω − A)(x_r + i x_i) = b.
    solver.Factor(0.0, -1.0);
    Eigen::MatrixXd x_re(n, b.cols()), x_im(n, b.cols());
    Eigen::VectorXd column(2 * n);
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
      column.head(n) = b.col(j);
      column.tail(n).setZero();
      solver.Solve(column.data(), true);
      x_re.col(j) = column.head(n);
      x_im.col(j) = column.tail(n);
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
