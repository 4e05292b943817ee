#include "pdeode/numerics/discrete_sylvester.h"

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <complex>
#include <limits>
#include <memory>
#include <vector>

#include "pdeode/core/error.h"

namespace pdeode::numerics {

using Complex = std::complex<double>;
using SparseC = Eigen::SparseMatrix<Complex>;

namespace {

// Caches one sparse LU of (λ I − M) per distinct λ. Since M is real, (λ̄ I − M)⁻¹ r =
// conj((λ I − M)⁻¹ conj r): a conjugate shift reuses the factors. Shifts closer than
// 1e3·eps·scale, with scale = max(1, ‖E1‖) (the shifts are eigenvalues of E1), count as equal.
// (Not ‖A_h‖: that grows like N²·‖A‖ and would merge distinct eigenvalues of E1 at large N.)
class ShiftedSolver {
 public:
  ShiftedSolver(const Eigen::SparseMatrix<double>& m, double scale) : m_(m.cast<Complex>()),
                                                                     scale_(scale) {
    m_.makeCompressed();
  }

  Eigen::VectorXcd Solve(Complex shift, const Eigen::VectorXcd& rhs) {
    const double same = 1e3 * std::numeric_limits<double>::epsilon() * scale_;
    for (Entry& e : cache_) {
      if (std::abs(e.shift - shift) <= same) return e.lu->solve(rhs);
      if (std::abs(std::conj(e.shift) - shift) <= same) {
        return e.lu->solve(rhs.conjugate()).conjugate();
      }
    }
    const Eigen::Index n = m_.rows();
    SparseC identity(n, n);
    identity.setIdentity();
    SparseC shifted = shift * identity - m_;
    shifted.makeCompressed();
    auto lu = std::make_unique<Eigen::SparseLU<SparseC, Eigen::COLAMDOrdering<int>>>();
    lu->compute(shifted);
    ++factorizations_;
    if (lu->info() != Eigen::Success) {
      throw DesignError(fmt::format(
          "discrete Sylvester equation: λI − A_h is singular at the eigenvalue λ = {}{:+}i of E1 "
          "(λ is numerically an eigenvalue of A_h): {}",
          shift.real(), shift.imag(), lu->lastErrorMessage()));
    }
    cache_.push_back({shift, std::move(lu)});
    Eigen::VectorXcd x = cache_.back().lu->solve(rhs);
    if (!x.allFinite()) {
      throw DesignError(fmt::format(
          "discrete Sylvester equation: the solve with λI − A_h at λ = {}{:+}i is not finite",
          shift.real(), shift.imag()));
    }
    return x;
  }

  int factorizations() const { return factorizations_; }

 private:
  struct Entry {
    Complex shift;
    std::unique_ptr<Eigen::SparseLU<SparseC, Eigen::COLAMDOrdering<int>>> lu;
  };
  SparseC m_;
  double scale_;
  std::vector<Entry> cache_;
  int factorizations_{0};
};

Eigen::ComplexSchur<Eigen::MatrixXcd> SchurOf(const Eigen::Ref<const Eigen::MatrixXd>& e1) {
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(Eigen::MatrixXcd(e1.cast<Complex>()), true);
  if (schur.info() != Eigen::Success) throw DesignError("Schur decomposition of E1 failed");
  return schur;
}

}  // namespace

DiscreteSylvesterSolution SolveDiscreteSylvesterActuator(
    const Eigen::Ref<const Eigen::MatrixXd>& e1, const Eigen::SparseMatrix<double>& a_h,
    const Eigen::Ref<const Eigen::MatrixXd>& f1, const Eigen::SparseMatrix<double>& c_h) {
  const Eigen::Index n1 = e1.rows();
  const Eigen::Index n = a_h.rows();
  PDEODE_THROW_UNLESS(e1.cols() == n1 && a_h.cols() == n && f1.rows() == n1 &&
                          c_h.rows() == f1.cols() && c_h.cols() == n,
                      "SolveDiscreteSylvesterActuator: sizes E1 {}x{}, A_h {}x{}, F1 {}x{}, "
                      "C_h {}x{} are inconsistent",
                      e1.rows(), e1.cols(), a_h.rows(), a_h.cols(), f1.rows(), f1.cols(),
                      c_h.rows(), c_h.cols());
  PDEODE_THROW_UNLESS(e1.allFinite() && f1.allFinite(),
                      "SolveDiscreteSylvesterActuator: non-finite E1 or F1");
  DiscreteSylvesterSolution out;
  const Eigen::MatrixXd f1c_h = f1 * c_h;  // n1 × N (dense: n1 is small)
  if (n1 == 0 || n == 0) {
    out.pi = Eigen::MatrixXd::Zero(n1, n);
    return out;
  }
  const auto schur = SchurOf(e1);
  const Eigen::MatrixXcd& t = schur.matrixT();
  const Eigen::MatrixXcd& u = schur.matrixU();
  const Eigen::MatrixXcd r = u.adjoint() * f1c_h.cast<Complex>();
  // Row i of Y: y_i (t_ii I − A_h) = rhs_i  ⇔  (t_ii I − A_hᵀ) y_iᵀ = rhs_iᵀ.
  const Eigen::SparseMatrix<double> a_t = a_h.transpose();
  ShiftedSolver solver(a_t, std::max(1.0, e1.norm()));
  Eigen::MatrixXcd y(n1, n);
  for (Eigen::Index i = n1 - 1; i >= 0; --i) {
    Eigen::VectorXcd rhs = r.row(i).transpose();
    const Eigen::Index below = n1 - 1 - i;
    if (below > 0) {
      rhs.noalias() -= (t.row(i).tail(below) * y.bottomRows(below)).transpose();
    }
    y.row(i) = solver.Solve(t(i, i), rhs).transpose();
  }
  const Eigen::MatrixXcd pi = u * y;
  out.pi = pi.real();
  out.imaginary_part = pi.imag().norm();
  out.factorizations = solver.factorizations();
  const Eigen::MatrixXd residual = e1 * out.pi - out.pi * a_h - f1c_h;
  const double ref = f1c_h.norm();
  out.relative_residual = ref > 0.0 ? residual.norm() / ref : residual.norm();
  return out;
}

DiscreteSylvesterSolution SolveDiscreteSylvesterSensor(const Eigen::Ref<const Eigen::MatrixXd>& e1,
                                                       const Eigen::SparseMatrix<double>& a_h,
                                                       const Eigen::SparseMatrix<double>& b_h,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& g1) {
  const Eigen::Index n1 = e1.rows();
  const Eigen::Index n = a_h.rows();
  PDEODE_THROW_UNLESS(e1.cols() == n1 && a_h.cols() == n && b_h.rows() == n &&
                          g1.rows() == b_h.cols() && g1.cols() == n1,
                      "SolveDiscreteSylvesterSensor: sizes E1 {}x{}, A_h {}x{}, B_h {}x{}, "
                      "G1 {}x{} are inconsistent",
                      e1.rows(), e1.cols(), a_h.rows(), a_h.cols(), b_h.rows(), b_h.cols(),
                      g1.rows(), g1.cols());
  PDEODE_THROW_UNLESS(e1.allFinite() && g1.allFinite(),
                      "SolveDiscreteSylvesterSensor: non-finite E1 or G1");
  DiscreteSylvesterSolution out;
  const Eigen::MatrixXd bg = b_h * g1;  // N × n1
  if (n1 == 0 || n == 0) {
    out.pi = Eigen::MatrixXd::Zero(n, n1);
    return out;
  }
  const auto schur = SchurOf(e1);
  const Eigen::MatrixXcd& t = schur.matrixT();
  const Eigen::MatrixXcd& u = schur.matrixU();
  const Eigen::MatrixXcd r = bg.cast<Complex>() * u;
  ShiftedSolver solver(a_h, std::max(1.0, e1.norm()));
  Eigen::MatrixXcd z(n, n1);
  for (Eigen::Index k = 0; k < n1; ++k) {
    Eigen::VectorXcd rhs = r.col(k);
    if (k > 0) rhs.noalias() -= z.leftCols(k) * t.col(k).head(k);
    z.col(k) = solver.Solve(t(k, k), rhs);
  }
  const Eigen::MatrixXcd pi = z * u.adjoint();
  out.pi = pi.real();
  out.imaginary_part = pi.imag().norm();
  out.factorizations = solver.factorizations();
  const Eigen::MatrixXd residual = out.pi * e1 - a_h * out.pi - bg;
  const double ref = bg.norm();
  out.relative_residual = ref > 0.0 ? residual.norm() / ref : residual.norm();
  return out;
}

}  // namespace pdeode::numerics
