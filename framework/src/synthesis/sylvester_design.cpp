#include "pdeode/synthesis/sylvester_design.h"

#include "pdeode/synthesis/regulation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseLU>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <future>
#include <limits>
#include <memory>
#include <system_error>
#include <thread>

#include "pdeode/core/error.h"
#include "pdeode/numerics/pole_placement.h"
#include "pdeode/numerics/riccati.h"
#include "pdeode/synthesis/gain.h"

namespace pdeode::synthesis {

namespace {

using ComplexSparse = Eigen::SparseMatrix<Complex>;

/// [[t I − A (or its transpose), border_a], [border_bᵀ, 0]] as a sparse matrix (complex, or real
/// for a real t).
template <typename Scalar>
Eigen::SparseMatrix<Scalar> Bordered(const SparseMatrix& a, Scalar t, bool transpose, const Eigen::MatrixXd& border_col,
                                     const Eigen::MatrixXd& border_row) {
  const Eigen::Index n = a.rows();
  const Eigen::Index k = border_col.cols();
  std::vector<Eigen::Triplet<Scalar>> entries;
  entries.reserve(static_cast<std::size_t>(a.nonZeros() + n + 2 * n * k));
  for (int col = 0; col < a.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
      const Eigen::Index r = transpose ? it.col() : it.row();
      const Eigen::Index c = transpose ? it.row() : it.col();
      entries.emplace_back(r, c, -it.value());
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) entries.emplace_back(i, i, t);
  for (Eigen::Index j = 0; j < k; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (border_col(i, j) != 0.0) entries.emplace_back(i, n + j, border_col(i, j));
      if (border_row(i, j) != 0.0) entries.emplace_back(n + j, i, border_row(i, j));
    }
  }
  Eigen::SparseMatrix<Scalar> matrix(n + k, n + k);
  matrix.setFromTriplets(entries.begin(), entries.end());
  matrix.makeCompressed();
  return matrix;
}

/// The bordered solves of one Sylvester equation, one sparse LU per distinct shift t = t_ii: the
/// conjugate shift of a pair reuses it, (t̄ I − A)⁻¹ b = conj((t I − A)⁻¹ b̄) (A and the borders
/// are real), and a real shift is factored in real arithmetic (a quarter of a complex LU's
/// cost), its solution taken for the real and imaginary parts of b. Shifts closer than
/// 1e3·eps·scale, scale = max(1, ‖E1‖), count as equal.
class BorderedSolves {
 public:
  BorderedSolves(const SparseMatrix& a, bool transpose, const Eigen::MatrixXd& border_col,
                 const Eigen::MatrixXd& border_row, double scale)
      : a_(a), transpose_(transpose), col_(border_col), row_(border_row),
        same_(1e3 * std::numeric_limits<double>::epsilon() * scale) {}

  Eigen::VectorXcd Solve(Complex t, const Eigen::VectorXcd& rhs) {
    for (const Entry& entry : cache_) {
      if (std::abs(entry.t - t) <= same_) return entry.Solve(rhs);
      if (std::abs(std::conj(entry.t) - t) <= same_) return entry.Solve(rhs.conjugate()).conjugate();
    }
    Entry entry;
    entry.t = t;
    bool singular = false;
    if (std::abs(t.imag()) <= same_) {
      entry.real = std::make_unique<RealLu>(Bordered<double>(a_, t.real(), transpose_, col_, row_));
      singular = entry.real->info() != Eigen::Success;
    } else {
      entry.complex = std::make_unique<ComplexLu>(Bordered<Complex>(a_, t, transpose_, col_, row_));
      singular = entry.complex->info() != Eigen::Success;
    }
    if (singular) {
      throw DesignError(fmt::format("t I - A_h is singular at t = {}: an eigenvalue of E1 is an "
                                    "eigenvalue of the discretised PDE", FormatComplex(t)));
    }
    cache_.push_back(std::move(entry));
    return cache_.back().Solve(rhs);
  }
  int factorizations() const { return static_cast<int>(cache_.size()); }

 private:
  using RealLu = Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>>;
  using ComplexLu = Eigen::SparseLU<ComplexSparse, Eigen::COLAMDOrdering<int>>;
  struct Entry {
    Complex t;
    std::unique_ptr<RealLu> real;
    std::unique_ptr<ComplexLu> complex;
    Eigen::VectorXcd Solve(const Eigen::VectorXcd& rhs) const {
      if (complex) return complex->solve(rhs);
      const Eigen::VectorXd re = real->solve(Eigen::VectorXd(rhs.real()));
      const Eigen::VectorXd im = real->solve(Eigen::VectorXd(rhs.imag()));
      Eigen::VectorXcd x(re.size());
      x.real() = re;
      x.imag() = im;
      return x;
    }
  };
  const SparseMatrix& a_;
  bool transpose_;
  const Eigen::MatrixXd& col_;
  const Eigen::MatrixXd& row_;
  double same_;
  std::vector<Entry> cache_;
};

void CheckMargins(const numerics::PbhMarginResult& margins, const DesignSection& section,
                  bool observer, std::vector<std::string>* warnings,
                  const std::shared_ptr<spdlog::logger>& logger, const Regulation* regulation = nullptr) {
  for (Eigen::Index i = 0; i < margins.margins.size(); ++i) {
    const double relative = margins.margins(i) / margins.scale;
    const Complex lambda = margins.eigenvalues(i);
    // An internal-model eigenvalue i ω that the input cannot reach is the non-resonance
    // condition failing: the cascade's transfer from u to e loses rank at i ω.
    const double omega = regulation != nullptr && !observer ? regulation->FrequencyOf(lambda, 1e-9) : -1.0;
    const std::string what =
        omega >= 0.0
            ? fmt::format("the cascade cannot be regulated at the frequency omega = {:g} (regulation.frequencies): "
                          "its transfer function from u to the regulated output e loses rank at s = {} "
                          "(a transmission zero; the internal model's mode there is unreachable, "
                          "Proposition 3.5 on the augmented plant)", omega, omega == 0.0 ? std::string("0") : fmt::format("+-{:g} i", omega))
        : observer ? fmt::format("C1Pi + J1 does not see the plant mode at lambda = {} "
                               "(Proposition 4.5 / Assumption 4.7: G(lambda) G1 v + J1 v = 0)",
                               FormatComplex(lambda))
                 : fmt::format("PiB1 + J1 cannot reach the plant mode at lambda = {} "
                               "(Proposition 3.5 / Assumption 3.9: v^T F1 G(lambda) + v^T J1 = 0)",
                               FormatComplex(lambda));
    if (relative < section.margin_tolerance) {
      throw DesignError(fmt::format("design not solvable: {}; PBH margin {:.3e} (relative) is "
                                    "below the tolerance {:.1e} (design.margin_tolerance)",
                                    what, relative, section.margin_tolerance));
    }
    if (relative < section.margin_warning) {
      const std::string warning = fmt::format(
          "small PBH margin {:.3e} at lambda = {}: the design is nearly unsolvable there, expect "
          "large gains", relative, FormatComplex(lambda));
      logger->warn("{}", warning);
      warnings->push_back(warning);
    }
  }
}

/// SolveDeflatedSylvester on a thread of its own where one starts (otherwise when the answer is
/// asked for): the discrete Π needs neither ΠB1 / C1Π nor the gains, so its bordered solves
/// overlap the transfer function's contour integrals (on the regulated plate, 0.13 s each).
/// The matrices passed by reference live in the DesignPde; e1 and coupling are copied.
std::future<DeflatedSylvester> SolveDeflatedSylvesterAside(Role role, const Eigen::MatrixXd& e1, const SparseMatrix& a_h,
                                                           const Eigen::MatrixXd& coupling, const SparseMatrix& boundary,
                                                           const Eigen::MatrixXd& v, const Eigen::MatrixXd& u) {
  auto job = [role, e1, coupling, &a_h, &boundary, &v, &u] {
    return SolveDeflatedSylvester(role, e1, a_h, coupling, boundary, v, u);
  };
  // Below a few thousand states the solves take milliseconds: not worth a thread.
  if (a_h.rows() > 2000 && std::thread::hardware_concurrency() > 1) {
    try {
      return std::async(std::launch::async, job);
    } catch (const std::system_error&) {  // no thread to be had
    }
  }
  return std::async(std::launch::deferred, job);
}

}  // namespace

DeflatedSylvester SolveDeflatedSylvester(Role role, const Eigen::MatrixXd& e1, const SparseMatrix& a_h,
                                         const Eigen::MatrixXd& coupling, const SparseMatrix& boundary,
                                         const Eigen::MatrixXd& v, const Eigen::MatrixXd& u) {
  const Eigen::Index n1 = e1.rows();
  const Eigen::Index n = a_h.rows();
  const Eigen::Index k = v.cols();
  DeflatedSylvester result;
  if (n1 == 0) {  // E is Hurwitz: nothing to solve
    result.pi = role == Role::kActuator ? Eigen::MatrixXd::Zero(0, n) : Eigen::MatrixXd::Zero(n, 0);
    return result;
  }
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(e1.cast<Complex>());
  if (schur.info() != Eigen::Success) {
    throw NumericalError(fmt::format("the discrete Sylvester equation: the Schur form of E1 ({} x {}) "
                                     "did not converge", n1, n1));
  }
  const Eigen::MatrixXcd& t = schur.matrixT();
  const Eigen::MatrixXcd& q = schur.matrixU();
  Eigen::MatrixXcd solution;
  if (role == Role::kActuator) {
    // Y = Q* Π: row i: y_i (t_ii I − A) = r_i − Σ_{j>i} t_ij y_j, y_i V = 0 (bordered, transposed).
    const Eigen::MatrixXcd r = q.adjoint() * coupling.cast<Complex>() * Eigen::MatrixXd(boundary).cast<Complex>();
    Eigen::MatrixXcd y = Eigen::MatrixXcd::Zero(n1, n);
    BorderedSolves solves(a_h, true, u, v, std::max(1.0, e1.norm()));
    for (Eigen::Index i = n1 - 1; i >= 0; --i) {
      Eigen::RowVectorXcd rhs = r.row(i);
      for (Eigen::Index j = i + 1; j < n1; ++j) rhs -= t(i, j) * y.row(j);
      Eigen::VectorXcd full = Eigen::VectorXcd::Zero(n + k);
      full.head(n) = rhs.transpose();
      y.row(i) = solves.Solve(t(i, i), full).head(n).transpose();
    }
    result.factorizations = solves.factorizations();
    solution = q * y;
    const Eigen::MatrixXd pi = solution.real();
    Eigen::MatrixXd projected_rhs = coupling * Eigen::MatrixXd(boundary);
    if (k > 0) projected_rhs -= projected_rhs * v * u.transpose();
    const Eigen::MatrixXd residual = e1 * pi - pi * a_h - projected_rhs;
    result.relative_residual = residual.norm() / std::max(projected_rhs.norm(), 1e-300);
    result.pi = pi;
  } else {
    // Z = Π Q: column c: (t_cc I − A) z_c + V μ = rhs_c − Σ_{j<c} t_jc z_j, Uᵀ z_c = 0.
    const Eigen::MatrixXcd r = Eigen::MatrixXd(boundary).cast<Complex>() * coupling.cast<Complex>() * q;
    Eigen::MatrixXcd z = Eigen::MatrixXcd::Zero(n, n1);
    BorderedSolves solves(a_h, false, v, u, std::max(1.0, e1.norm()));
    for (Eigen::Index c = 0; c < n1; ++c) {
      Eigen::VectorXcd rhs = r.col(c);
      for (Eigen::Index j = 0; j < c; ++j) rhs -= t(j, c) * z.col(j);
      Eigen::VectorXcd full = Eigen::VectorXcd::Zero(n + k);
      full.head(n) = rhs;
      z.col(c) = solves.Solve(t(c, c), full).head(n);
    }
    result.factorizations = solves.factorizations();
    solution = z * q.adjoint();
    const Eigen::MatrixXd pi = solution.real();
    Eigen::MatrixXd projected_rhs = Eigen::MatrixXd(boundary) * coupling;
    if (k > 0) projected_rhs -= v * (u.transpose() * projected_rhs);
    const Eigen::MatrixXd residual = pi * e1 - a_h * pi - projected_rhs;
    result.relative_residual = residual.norm() / std::max(projected_rhs.norm(), 1e-300);
    result.pi = pi;
  }
  return result;
}

SylvesterDesign DesignSylvester(const CascadeProblem& problem, const DesignPde& pde,
                                const std::shared_ptr<spdlog::logger>& logger) {
  const DesignSection& section = problem.design;
  const Role role = problem.role;
  SylvesterDesign design;
  design.role = role;
  design.type = section.type;
  design.plant = AugmentPlant(problem.plant, pde, role);
  const AugmentedPlant& plant = design.plant;

  // 1. Split E: T⁻¹ E T = diag(E1, E2), closed right half-plane part first.
  design.split = numerics::SplitSpectrum(plant.E);
  const auto& split = design.split;
  const Eigen::Index n1 = split.n1;
  if (n1 == 0) {
    const std::string note = "E is Hurwitz: there is nothing to stabilise (n1 = 0); K = 0";
    logger->warn("{}", note);
    design.warnings.push_back(note);
  }
  const Eigen::MatrixXd t1 = split.t_inv.topRows(n1);  // w1 = t1 w
  const auto& discrete = pde.discrete();
  design.resolution = pde.resolution();
  design.state_size = discrete.state_size();
  const Eigen::Index k_modes = pde.moved_states();

  const auto g_stable = [&pde](Complex s) { return pde.Transfer(s); };

  if (role == Role::kActuator) {
    design.F1 = (split.t_inv * plant.F).topRows(n1);
    if (pde.filtered()) design.filter_pole = pde.filter_pole();
    design.J1 = (split.t_inv * plant.J).topRows(n1);
    design.G1 = (plant.G * split.t).leftCols(n1);
    // 6., begun here: Π on the discretised state, E1 Π = Π A_h + F1 C_h, moved modes deflated.
    auto discrete_pi = SolveDeflatedSylvesterAside(role, split.e1, discrete.A, design.F1, discrete.C,
                                                   pde.mode_right(), pde.mode_left());
    // 2. ΠB1 from G alone (Lemma 3.3, eq. act:Pisum, as a Riesz–Dunford integral).
    if (n1 > 0) {
      design.projection = numerics::ProjectedInputFromTransfer(split.e1, design.F1, g_stable,
                                                              pde.stable_abscissa());
      design.PiB = design.projection.value;
      if (pde.filtered()) {
        const auto g_plain = [&pde](Complex s) { return pde.UnfilteredTransfer(s); };
        design.PiB_unfiltered =
            numerics::ProjectedInputFromTransfer(split.e1, design.F1, g_plain, pde.unfiltered_abscissa()).value;
      }
    } else {
      design.PiB = Eigen::MatrixXd::Zero(0, pde.inputs());
    }
    const Eigen::MatrixXd b = design.PiB + design.J1;
    // 3. Solvability (Proposition 3.5 with Remark 3.10).
    design.margins = numerics::PbhMargins(split.e1, b);
    CheckMargins(design.margins, section, false, &design.warnings, logger, problem.regulation.get());
    // 4. K: E1 + (ΠB1 + J1) K Hurwitz.
    design.K = n1 > 0 ? ChooseGain(section.controller, split.e1, b, false, &design.gain_method_K,
                                   &design.condition_K, &design.X_K)
                      : Eigen::MatrixXd::Zero(pde.inputs(), 0);
    design.achieved_eigs_K = Eigenvalues(split.e1 + b * design.K);
    DemandHurwitz(design.achieved_eigs_K, "E1 + (PiB1 + J1) K");
    // 5. Output feedback: L1 with E1 + L1 G1 Hurwitz (Theorem 3.7), L = T [L1; 0].
    if (section.type == DesignType::kOutput) {
      design.L = ChooseGain(section.observer, split.e1, design.G1, true, &design.gain_method_L,
                            &design.condition_L, &design.X_L);
      design.L_w = split.t.leftCols(n1) * design.L;
      design.achieved_eigs_L = Eigenvalues(plant.E + design.L_w * plant.G);
      DemandHurwitz(design.achieved_eigs_L, "E + L G");
    }
    // 6. Π on the discretised state (begun before step 2).
    const DeflatedSylvester solved = discrete_pi.get();
    design.Pi_h = solved.pi;
    design.pi_residual = solved.relative_residual;
    design.factorizations = solved.factorizations;
    design.PiB_h = design.Pi_h * Eigen::MatrixXd(discrete.B);
    // u = K w1 + K Π z_s with w1 = t1 [w; ζ], ζ = Uᵀ z_h the moved modes' coordinates.
    const Eigen::Index n_original = plant.original_states;
    design.K_w = design.K * t1.leftCols(n_original);
    design.K_z = design.K * design.Pi_h;
    if (k_modes > 0) {
      design.K_z += design.K * t1.rightCols(k_modes) * pde.mode_left().transpose();
    }
  } else {
    design.G1 = (plant.G * split.t).leftCols(n1);
    design.J1 = (plant.J * split.t).leftCols(n1);
    design.F1 = (split.t_inv * plant.F).topRows(n1);
    // Π on the discretised state, Π E1 = A_h Π + B_h G1 (below), begun here.
    auto discrete_pi = SolveDeflatedSylvesterAside(role, split.e1, discrete.A, design.G1, discrete.B,
                                                   pde.mode_right(), pde.mode_left());
    // 2. C1Π from G alone (Lemma 4.3, eq. sen:Pisum).
    design.projection = numerics::ProjectedOutputFromTransfer(split.e1, design.G1, g_stable,
                                                             pde.stable_abscissa());
    design.CPi = design.projection.value;
    const Eigen::MatrixXd c = design.CPi + design.J1;
    design.margins = numerics::PbhObserverMargins(split.e1, c);
    CheckMargins(design.margins, section, true, &design.warnings, logger);
    design.L = ChooseGain(section.observer, split.e1, c, true, &design.gain_method_L,
                          &design.condition_L, &design.X_L);
    design.achieved_eigs_L = Eigenvalues(split.e1 + design.L * c);
    DemandHurwitz(design.achieved_eigs_L, "E1 + L (C1Pi + J1)");
    design.L_w = split.t.leftCols(n1) * design.L;
    const DeflatedSylvester solved = discrete_pi.get();
    design.Pi_h = solved.pi;
    design.pi_residual = solved.relative_residual;
    design.factorizations = solved.factorizations;
    design.PiB_h = Eigen::MatrixXd(discrete.C) * design.Pi_h;
    design.Pi2L = design.Pi_h * design.L;
  }
  logger->info("Sylvester design: n1 = {}, PiB/CPi error estimate {:.1e}, discrete Pi residual {:.1e}",
               n1, design.projection.error_estimate, design.pi_residual);
  return design;
}

}  // namespace pdeode::synthesis
