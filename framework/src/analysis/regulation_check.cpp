#include "pdeode/analysis/regulation_check.h"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <type_traits>

#include "pdeode/core/error.h"
#include "pdeode/numerics/block_shifted_solver.h"
#include "pdeode/numerics/shifted_low_rank_solver.h"

namespace pdeode::analysis {

namespace {

/// α I + β M factored by the loop's blocks (numerics/block_shifted_solver.h: one factorization
/// serves the plate and its copy in the controller) when asked and the loop has them, else as a
/// whole by KLU; in real arithmetic at ω = 0, in complex arithmetic elsewhere.
template <typename Scalar>
class ShiftedSolver {
 public:
  ShiftedSolver(const numerics::SparsePlusLowRank& m, bool by_blocks)
      : blocks_(by_blocks ? numerics::BasicBlockShiftedSolver<Scalar>::Create(m) : nullptr) {
    if (!blocks_) whole_ = std::make_unique<numerics::BasicShiftedLowRankSolver<Scalar>>(m);
  }
  bool by_blocks() const { return blocks_ != nullptr; }
  void Factor(Scalar alpha, double beta) {
    if (blocks_) {
      blocks_->Factor(alpha, beta);
    } else {
      whole_->Factor(alpha, beta);
    }
  }
  void Solve(Scalar* x) const {
    if (blocks_) {
      blocks_->Solve(x);
    } else {
      whole_->Solve(x);
    }
  }

 private:
  std::unique_ptr<numerics::BasicBlockShiftedSolver<Scalar>> blocks_;
  std::unique_ptr<numerics::BasicShiftedLowRankSolver<Scalar>> whole_;
};

template <typename Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <typename Scalar>
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

/// The exosystem's point on the imaginary axis: i ω, or 0 in real arithmetic.
template <typename Scalar>
Scalar OnTheAxis(double omega) {
  if constexpr (std::is_same_v<Scalar, double>) {
    return 0.0;
  } else {
    return Scalar(0.0, omega);
  }
}

/// out = (i ω I − M) x.
template <typename Scalar>
void ApplyShifted(const numerics::SparsePlusLowRank& m, Scalar shift, const Vector<Scalar>& x, Vector<Scalar>* out) {
  out->resize(m.rows());
  numerics::ApplyTo(m, x.data(), out->data());
  *out = shift * x - *out;
}

double MaxAbsRowSum(const SparseMatrix& m) {
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(m.rows());
  for (int k = 0; k < m.outerSize(); ++k) {
    for (SparseMatrix::InnerIterator it(m, k); it; ++it) sums(it.row()) += std::abs(it.value());
  }
  return sums.size() > 0 ? sums.maxCoeff() : 0.0;
}

/// Refinement steps of the shifted solve; at a contraction of 1e-3 five reach rounding.
constexpr int kRefinements = 12;

/// x = (i ω − M)⁻¹ b column by column, refined against M with the factored shifted solver; false
/// when a column's residual does not fall to 1e-12 (‖b‖ + ‖M‖ ‖x‖), a backward error that rounding
/// reaches (`norm` bounds ‖S‖, which dominates ‖M‖ for a discretized PDE).
template <typename Scalar>
bool SolveRefined(const ShiftedSolver<Scalar>& solver, const numerics::SparsePlusLowRank& m, double omega,
                  double norm, const Eigen::MatrixXd& b, Matrix<Scalar>* x_all) {
  const Scalar shift = OnTheAxis<Scalar>(omega);
  Vector<Scalar> rhs, x, residual, step;
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    rhs = b.col(j).cast<Scalar>();
    x = rhs;
    solver.Solve(x.data());
    double last = std::numeric_limits<double>::infinity();
    for (int refinement = 0; refinement <= kRefinements; ++refinement) {
      ApplyShifted(m, shift, x, &residual);  // r = rhs − (i ω − M) x
      residual = rhs - residual;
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
    x_all->col(j) = x;
  }
  return true;
}

/// The same solve by GMRES right-preconditioned with the shifted solver, where the stationary
/// refinement stalls: the loop's gain terms (B_h K, with ‖B_h‖ ∝ 1/h, folded into S or kept by
/// Woodbury) make the shifted solve lose digits as N grows (a contraction above 1/2 at N = 2000 on
/// Example 5.1), which a Krylov method on the preconditioned operator (i ω − M) P still
/// resolves. Restarted every 40 steps, at most 400.
template <typename Scalar>
bool SolveGmres(const ShiftedSolver<Scalar>& solver, const numerics::SparsePlusLowRank& m, double omega,
                double norm, const Eigen::MatrixXd& b, Matrix<Scalar>* x_all) {
  const Eigen::Index size = m.rows();
  const Scalar shift = OnTheAxis<Scalar>(omega);
  constexpr int kRestart = 40, kMaxSteps = 400;
  // y ↦ (i ω − M) P y
  const auto op = [&](const Vector<Scalar>& y, Vector<Scalar>* out) {
    Vector<Scalar> p = y;
    solver.Solve(p.data());
    ApplyShifted(m, shift, p, out);
  };
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    const Vector<Scalar> rhs = b.col(j).cast<Scalar>();
    Vector<Scalar> y = Vector<Scalar>::Zero(size), x = Vector<Scalar>::Zero(size);
    bool converged = false;
    for (int steps = 0; steps < kMaxSteps && !converged;) {
      Vector<Scalar> r(size), ay(size);
      op(y, &ay);
      r = rhs - ay;
      const double beta = r.norm();
      x = y;
      solver.Solve(x.data());
      if (!(beta > 1e-13 * (rhs.norm() + norm * x.norm()))) {
        converged = true;
        break;
      }
      Matrix<Scalar> basis(size, kRestart + 1);
      Matrix<Scalar> hessenberg = Matrix<Scalar>::Zero(kRestart + 1, kRestart);
      basis.col(0) = r / beta;
      int k = 0;
      for (; k < kRestart && steps < kMaxSteps; ++k, ++steps) {
        Vector<Scalar> w(size);
        op(basis.col(k), &w);
        for (int i = 0; i <= k; ++i) {  // modified Gram–Schmidt (dot conjugates its first factor)
          hessenberg(i, k) = basis.col(i).dot(w);
          w -= hessenberg(i, k) * basis.col(i);
        }
        hessenberg(k + 1, k) = w.norm();
        if (!(std::abs(hessenberg(k + 1, k)) > 0.0)) {
          ++k;
          break;
        }
        basis.col(k + 1) = w / hessenberg(k + 1, k);
      }
      // min ‖β e1 − H c‖ by a QR least-squares solve.
      Vector<Scalar> target = Vector<Scalar>::Zero(k + 1);
      target(0) = beta;
      const Vector<Scalar> c = hessenberg.topLeftCorner(k + 1, k).colPivHouseholderQr().solve(target);
      y += basis.leftCols(k) * c;
    }
    if (!converged) {
      Vector<Scalar> ay(size);
      op(y, &ay);
      x = y;
      solver.Solve(x.data());
      if (!((rhs - ay).norm() <= 1e-12 * (rhs.norm() + norm * x.norm()))) return false;
    }
    x_all->col(j) = x;
  }
  return true;
}

/// x = (i ω − A)⁻¹ b, or nothing when no shift of the solver reaches rounding.
template <typename Scalar>
std::optional<Matrix<Scalar>> SolveOnTheAxis(const numerics::SparsePlusLowRank& a, double omega,
                                             const Eigen::MatrixXd& b) {
  // The sparse part alone is singular at the exosystem's frequencies whenever the feedback is
  // kept low-rank (the internal model's blocks, an insulated PDE's eigenvalue 0, are moved only
  // by it), so (σ + i ω) I − A is factored instead and the solve refined against A itself: the
  // error contracts by σ ‖((σ + i ω) I − A)⁻¹‖ ≈ σ / dist(σ(A), i ω) per step (1e-3 for the plate
  // of docs/regulation.md). σ starts at 1e-8 ‖S‖ and grows where the Woodbury capacitance of the
  // nearly singular shifted matrix is itself singular (a MIMO observer's rank-36 update) or the
  // refinement stalls.
  //
  // By the blocks only where the loop keeps a low-rank part (a plate's gains), as the spectrum
  // and BDF do: in a 1-D loop whose gains are folded into S, Σ holds the boundary node's row,
  // whose Woodbury solve loses every digit from N ≈ 2000 on (Example 5.1: a capacitance of
  // reciprocal condition 6e-15). If the blocks fail at every shift, the whole loop is tried.
  const double norm = MaxAbsRowSum(a.sparse) + std::abs(omega) + 1.0;  // bounds ‖i ω − A‖
  Matrix<Scalar> x(a.rows(), b.cols());
  for (const bool by_blocks : {a.rank() > 0, false}) {
    for (const double relative_shift : {1e-8, 1e-6, 1e-4, 1e-2}) {
      ShiftedSolver<Scalar> solver(a, by_blocks);
      if (by_blocks && !solver.by_blocks()) break;  // no blocks: the whole loop is next
      try {
        solver.Factor(relative_shift * norm + OnTheAxis<Scalar>(omega), -1.0);
      } catch (const NumericalError&) {
        continue;
      }
      if (SolveRefined(solver, a, omega, norm, b, &x) || SolveGmres(solver, a, omega, norm, b, &x)) return x;
    }
    if (!by_blocks) break;
  }
  return std::nullopt;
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
    // (i ω − A)(x_r + i x_i) = b: real at ω = 0.
    Eigen::MatrixXd x_re, x_im;
    bool solved = false;
    if (omega == 0.0) {
      if (auto x = SolveOnTheAxis<double>(loop.A, omega, b)) {
        x_re = *x;
        x_im = Eigen::MatrixXd::Zero(n, b.cols());
        solved = true;
      }
    } else if (auto x = SolveOnTheAxis<std::complex<double>>(loop.A, omega, b)) {
      x_re = x->real();
      x_im = x->imag();
      solved = true;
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
