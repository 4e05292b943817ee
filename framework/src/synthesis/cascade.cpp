#include "pdeode/synthesis/cascade.h"

#include <Eigen/SparseLU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pdeode/core/error.h"

namespace pdeode::synthesis {

namespace {

/// Right and left eigenvectors of the sparse A_h at the eigenvalue nearest to `lambda`, by
/// inverse iteration with the shift lambda + δ (δ keeps the shifted matrix nonsingular even
/// when A_h has the eigenvalue exactly, as the Neumann rod's constant mode).
void DiscreteModeVectors(const SparseMatrix& a, double lambda, Eigen::VectorXd* right,
                         Eigen::VectorXd* left, double* discrete_lambda) {
  const Eigen::Index n = a.rows();
  const double shift = lambda + 1e-6 * std::max(1.0, std::abs(lambda));
  SparseMatrix shifted = a;
  for (Eigen::Index i = 0; i < n; ++i) shifted.coeffRef(i, i) -= shift;
  shifted.makeCompressed();
  Eigen::SparseLU<SparseMatrix> lu(shifted);
  PDEODE_DEMAND(lu.info() == Eigen::Success);
  SparseMatrix shifted_t = SparseMatrix(shifted.transpose());
  Eigen::SparseLU<SparseMatrix> lu_t(shifted_t);
  PDEODE_DEMAND(lu_t.info() == Eigen::Success);
  Eigen::VectorXd r = Eigen::VectorXd::Ones(n), l = Eigen::VectorXd::Ones(n);
  for (int iteration = 0; iteration < 8; ++iteration) {
    r = lu.solve(r).normalized();
    l = lu_t.solve(l).normalized();
  }
  const double scale = l.dot(r);
  PDEODE_DEMAND_MSG(std::abs(scale) > 1e-12, "left and right discrete modes are orthogonal");
  *right = r;
  *left = l / scale;
  *discrete_lambda = l.dot(a * r) / scale;
}

}  // namespace

DiscreteSystem WithInputFilter(const DiscreteSystem& plain) {
  // Remark 3.5: [ż; ẋ_u] = [[A, B], [0, −I]] [z; x_u] + [0; I] v, output C z (+ D x_u).
  const Eigen::Index n = plain.A.rows();
  const Eigen::Index m = plain.B.cols();
  const auto copy_into = [](const SparseMatrix& from, Eigen::Index row, Eigen::Index col,
                            std::vector<Eigen::Triplet<double>>* to) {
    for (int k = 0; k < from.outerSize(); ++k) {
      for (SparseMatrix::InnerIterator it(from, k); it; ++it) {
        to->emplace_back(row + it.row(), col + it.col(), it.value());
      }
    }
  };
  DiscreteSystem filtered = plain;
  std::vector<Eigen::Triplet<double>> a, b, c, gram;
  copy_into(plain.A, 0, 0, &a);
  copy_into(plain.B, 0, n, &a);
  copy_into(plain.C, 0, 0, &c);
  copy_into(plain.D, 0, n, &c);  // the feedthrough D u becomes D x_u
  copy_into(plain.gram, 0, 0, &gram);
  for (Eigen::Index j = 0; j < m; ++j) {
    a.emplace_back(n + j, n + j, -1.0);
    b.emplace_back(n + j, j, 1.0);
    gram.emplace_back(n + j, n + j, 1.0);
  }
  filtered.A.resize(n + m, n + m);
  filtered.A.setFromTriplets(a.begin(), a.end());
  filtered.B.resize(n + m, m);
  filtered.B.setFromTriplets(b.begin(), b.end());
  filtered.C.resize(plain.C.rows(), n + m);
  filtered.C.setFromTriplets(c.begin(), c.end());
  filtered.D = SparseMatrix(plain.D.rows(), m);
  filtered.gram.resize(n + m, n + m);
  filtered.gram.setFromTriplets(gram.begin(), gram.end());
  for (auto& profile : filtered.profiles) profile.map.conservativeResize(profile.map.rows(), n + m);
  return filtered;
}

DesignPde::DesignPde(const PdeModel& model, Role role, int resolution, DesignMethod method)
    : model_(model), info_(model.Info()) {
  const bool sylvester = method == DesignMethod::kSylvester;
  if (std::find(info_.roles.begin(), info_.roles.end(), role) == info_.roles.end()) {
    std::string supported;
    for (Role r : info_.roles) supported += (supported.empty() ? "" : ", ") + std::string(ToString(r));
    throw InputError(fmt::format("pde.role: the PDE ({}) does not support the role '{}'; it supports: {}",
                                 info_.description, ToString(role), supported.empty() ? "none" : supported));
  }
  resolution_ = resolution > 0 ? resolution : info_.default_resolution;
  moved_modes_ = model.UnstableModes();
  filtered_ = sylvester && role == Role::kActuator && !info_.input_admissible;
  inputs_ = static_cast<int>(info_.input_names.size());
  outputs_ = static_cast<int>(info_.output_names.size());
  stable_abscissa_ = info_.stable_part_abscissa;
  if (filtered_) stable_abscissa_ = std::max(stable_abscissa_, -1.0);  // filter pole at −1
  // Transport lines and absorbing strings have an empty spectrum (abscissa −∞), but G grows like
  // e^{−s ℓ/c} to the left: keep the contour of the Riesz–Dunford integral near σ(E1) anyway.
  stable_abscissa_ = std::max(stable_abscissa_, -4.0);
  if (sylvester && !(stable_abscissa_ < 0)) {
    throw DesignError(fmt::format(
        "the PDE ({}) is not exponentially stable once its unstable modes are moved out "
        "(spectral abscissa of the stable part {:g}); the Sylvester design needs Assumption 3.1 "
        "(resp. 4.1): stabilise the PDE first (e.g. boundary damping)",
        info_.description, info_.stable_part_abscissa));
  }
  if (filtered_ && !moved_modes_.empty()) {
    throw DesignError("a PDE with unstable modes and a non-admissible input (Remark 3.5 filter) "
                      "is not supported");
  }
  for (const auto& mode : moved_modes_) {
    PDEODE_DEMAND(mode.output_coupling.size() == outputs_);
    PDEODE_DEMAND(mode.input_coupling.size() == inputs_);
  }

  DiscreteSystem plain = model.Discretize(resolution_);
  discrete_ = filtered_ ? WithInputFilter(plain) : std::move(plain);

  const Eigen::Index n = discrete_.A.rows();
  const Eigen::Index k = static_cast<Eigen::Index>(moved_modes_.size());
  mode_right_.resize(n, k);
  mode_left_.resize(n, k);
  discrete_mode_eigenvalues_.resize(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    Eigen::VectorXd right, left;
    double lambda_h = 0;
    const auto& mode = moved_modes_[static_cast<std::size_t>(j)];
    DiscreteModeVectors(discrete_.A, mode.eigenvalue, &right, &left, &lambda_h);
    // Scale the discrete eigenvector like the plugin's φ, so that ζ_h = Uᵀ z_h is the same
    // coordinate as the ζ of the augmented plant: match C_h r to Cφ (least squares over the
    // outputs), or, for a mode the output does not see, Uᵀ B_h to ⟨B, ψ⟩.
    const Eigen::VectorXd c_r = discrete_.C * right;
    double scale = 1.0;
    if (mode.output_coupling.norm() > 1e-12 && c_r.norm() > 1e-300) {
      scale = c_r.dot(mode.output_coupling) / c_r.squaredNorm();
    } else {
      const Eigen::RowVectorXd l_b = left.transpose() * discrete_.B;
      PDEODE_DEMAND_MSG(l_b.norm() > 1e-300, "unstable mode {} is neither seen nor driven", mode.eigenvalue);
      scale = l_b.dot(mode.input_coupling) / mode.input_coupling.squaredNorm();
    }
    PDEODE_DEMAND_MSG(std::isfinite(scale) && scale != 0.0, "cannot scale the discrete mode at {}", mode.eigenvalue);
    right *= scale;
    left /= scale;
    mode_right_.col(j) = right;
    mode_left_.col(j) = left;
    discrete_mode_eigenvalues_(j) = lambda_h;
  }
}

Eigen::MatrixXcd DesignPde::Transfer(Complex s) const {
  Eigen::MatrixXcd g = model_.TransferFunction(s);
  for (const auto& mode : moved_modes_) {
    // G_s(s) = G(s) − Cφ ⟨B, ψ⟩ / (s − λ): the moved mode's contribution removed.
    g -= (mode.output_coupling.cast<Complex>() * mode.input_coupling.cast<Complex>()) /
         (s - mode.eigenvalue);
  }
  if (filtered_) g /= (s + 1.0);
  return g;
}

AugmentedPlant AugmentPlant(const PlantSection& plant, const DesignPde& pde, Role role) {
  const ScenarioNode& where = *plant.node;
  const Eigen::Index n = plant.E.value.rows();
  const Eigen::Index m = pde.inputs();
  const Eigen::Index q = pde.outputs();
  const auto expect = [&](const MatrixEntry& entry, const char* name, Eigen::Index rows,
                          Eigen::Index cols, const std::string& why) {
    if (entry.value.rows() != rows || entry.value.cols() != cols) {
      entry.Fail(where, fmt::format("{} must be {} x {} ({}), got {} x {}", name, rows, cols, why,
                                    entry.value.rows(), entry.value.cols()));
    }
  };
  const auto or_zero = [](const MatrixEntry& entry, Eigen::Index rows, Eigen::Index cols) {
    return entry.node ? entry.value : Eigen::MatrixXd(Eigen::MatrixXd::Zero(rows, cols));
  };
  AugmentedPlant result;
  result.original_states = n;
  const auto& modes = pde.moved_modes();
  const Eigen::Index k = static_cast<Eigen::Index>(modes.size());
  Eigen::MatrixXd coupling_out(q, k), coupling_in(k, m);
  Eigen::VectorXd lambdas(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    coupling_out.col(j) = modes[static_cast<std::size_t>(j)].output_coupling;
    coupling_in.row(j) = modes[static_cast<std::size_t>(j)].input_coupling;
    lambdas(j) = modes[static_cast<std::size_t>(j)].eigenvalue;
  }

  if (role == Role::kActuator) {
    // ẇ = Ew + F C z + J u, y = G w + H C z; the PDE has m inputs and q outputs.
    expect(plant.F, "F", n, q, fmt::format("n x q: the PDE has {} output(s)", q));
    const Eigen::MatrixXd j_mat = or_zero(plant.J, n, m);
    if (plant.J.node) expect(plant.J, "J", n, m, fmt::format("n x m: the PDE has {} input(s)", m));
    const Eigen::Index p = plant.G.value.rows();
    expect(plant.G, "G", p, n, "p x n");
    const Eigen::MatrixXd h = or_zero(plant.H, p, q);
    if (plant.H.node) expect(plant.H, "H", p, q, "p x q");
    // Moving mode ζ (ζ̇ = λζ + ⟨B,ψ⟩u, C z = Cφ ζ + C z_s): E ← [[E, F Cφ], [0, Λ]],
    // F ← [F; 0], J ← [J; ⟨B,ψ⟩], G ← [G, H Cφ].
    result.E = Eigen::MatrixXd::Zero(n + k, n + k);
    result.E.topLeftCorner(n, n) = plant.E.value;
    result.E.topRightCorner(n, k) = plant.F.value * coupling_out;
    result.E.bottomRightCorner(k, k) = lambdas.asDiagonal();
    result.F = Eigen::MatrixXd::Zero(n + k, q);
    result.F.topRows(n) = plant.F.value;
    result.J = Eigen::MatrixXd::Zero(n + k, m);
    result.J.topRows(n) = j_mat;
    result.J.bottomRows(k) = coupling_in;
    result.G = Eigen::MatrixXd::Zero(p, n + k);
    result.G.leftCols(n) = plant.G.value;
    result.G.rightCols(k) = h * coupling_out;
    result.H = h;
  } else {
    // ẇ = Ew + F u, ż = Az + B(Gw + Hu), y = C z + J w; the PDE has q_in = m inputs.
    const Eigen::Index mu = plant.F.value.cols();
    expect(plant.F, "F", n, mu, "n x (number of plant inputs)");
    expect(plant.G, "G", m, n, fmt::format("(PDE inputs) x n: the PDE has {} input(s)", m));
    const Eigen::MatrixXd h = or_zero(plant.H, m, mu);
    if (plant.H.node) expect(plant.H, "H", m, mu, "(PDE inputs) x (plant inputs)");
    const Eigen::MatrixXd j_mat = or_zero(plant.J, q, n);
    if (plant.J.node) expect(plant.J, "J", q, n, fmt::format("p x n: the PDE has {} output(s)", q));
    // Moving mode ζ (ζ̇ = λζ + ⟨B,ψ⟩(Gw + Hu), y = Cφ ζ + C z_s): E ← [[E, 0], [⟨B,ψ⟩G, Λ]],
    // F ← [F; ⟨B,ψ⟩H], G ← [G, 0], J ← [J, Cφ].
    result.E = Eigen::MatrixXd::Zero(n + k, n + k);
    result.E.topLeftCorner(n, n) = plant.E.value;
    result.E.bottomLeftCorner(k, n) = coupling_in * plant.G.value;
    result.E.bottomRightCorner(k, k) = lambdas.asDiagonal();
    result.F = Eigen::MatrixXd::Zero(n + k, mu);
    result.F.topRows(n) = plant.F.value;
    result.F.bottomRows(k) = coupling_in * h;
    result.G = Eigen::MatrixXd::Zero(m, n + k);
    result.G.leftCols(n) = plant.G.value;
    result.H = h;
    result.J = Eigen::MatrixXd::Zero(q, n + k);
    result.J.leftCols(n) = j_mat;
    result.J.rightCols(k) = coupling_out;
  }
  return result;
}

}  // namespace pdeode::synthesis
