#include "pdeode/synthesis/cascade.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseLU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pdeode/core/error.h"
#include "pdeode/synthesis/discrete_cascade.h"

namespace pdeode::synthesis {

namespace {

std::string FormatComplex(double z) { return fmt::format("{:g}", z); }
std::string FormatComplex(Complex z) {
  if (z.imag() == 0.0) return FormatComplex(z.real());
  return fmt::format("{:g} {} {:g}i", z.real(), z.imag() < 0 ? "-" : "+", std::abs(z.imag()));
}


/// [[A − σI, border_col], [border_rowᵀ, 0]]: nonsingular at a simple eigenvalue σ of A as long
/// as the borders are not orthogonal to its left and right eigenvectors, so it stays well
/// conditioned where A − σI itself is singular (the Neumann rod's constant mode, or any grid
/// fine enough that a small shift drowns in ‖A_h‖). Complex for the pairs of modes, real for a
/// real mode (a real LU costs a quarter of a complex one).
template <typename Scalar>
Eigen::SparseMatrix<Scalar> BorderedShift(const SparseMatrix& a, Scalar sigma,
                                          const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& border_col,
                                          const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& border_row) {
  const Eigen::Index n = a.rows();
  std::vector<Eigen::Triplet<Scalar>> entries;
  entries.reserve(static_cast<std::size_t>(a.nonZeros() + 3 * n));
  for (int col = 0; col < a.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) entries.emplace_back(it.row(), it.col(), it.value());
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    entries.emplace_back(i, i, -sigma);
    entries.emplace_back(i, n, border_col(i));
    entries.emplace_back(n, i, border_row(i));
  }
  Eigen::SparseMatrix<Scalar> bordered(n + 1, n + 1);
  bordered.setFromTriplets(entries.begin(), entries.end());
  bordered.makeCompressed();
  return bordered;
}

/// Right and left eigenvectors of the sparse A_h at the eigenvalue nearest to `lambda` (A r =
/// λ_h r, yᵀ A = λ_h yᵀ, yᵀ r = 1; transposes, not adjoints): inverse iteration through the
/// bordered matrix (x solves (A − σI) x ∥ l, rᵀ x = 1), first at the fixed shift σ = λ (so it
/// settles on the discrete eigenvalue nearest the plugin's, not on a larger one the start vector
/// happens to favour), then with the two-sided Rayleigh quotient as the shift. The start vector
/// is a fixed non-symmetric profile, so no mode is orthogonal to it by symmetry. A real λ keeps
/// every iterate real, and is iterated in real arithmetic (Scalar = double).
/// @throws NumericalError when the bordered matrix is singular or the iteration stalls.
template <typename Scalar>
void DiscreteModeVectorsIn(const SparseMatrix& a, Scalar lambda, Eigen::VectorXcd* right, Eigen::VectorXcd* left,
                           Complex* discrete_lambda) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Sparse = Eigen::SparseMatrix<Scalar>;
  const Eigen::Index n = a.rows();
  double a_norm = 0;  // ‖A‖_1, the scale of the residual test
  for (int col = 0; col < a.outerSize(); ++col) {
    double sum = 0;
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) sum += std::abs(it.value());
    a_norm = std::max(a_norm, sum);
  }
  Vector r(n);
  for (Eigen::Index i = 0; i < n; ++i) r(i) = 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(i) + 0.3);
  r.normalize();
  Vector l = r;
  constexpr int kFixedShiftIterations = 6;
  Scalar sigma = lambda;
  Scalar estimate = lambda;
  double residual = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 40; ++iteration) {
    // x from [[A − σI, l], [rᵀ, 0]], y from its transpose [[Aᵀ − σI, r], [lᵀ, 0]]: one LU.
    Eigen::SparseLU<Sparse, Eigen::COLAMDOrdering<int>> lu(BorderedShift<Scalar>(a, sigma, l, r));
    if (lu.info() != Eigen::Success) {
      throw NumericalError(fmt::format(
          "moving the unstable PDE mode at {} into the ODE: the bordered eigenvector system of "
          "the discretised PDE ({} states) is singular near {}; the discrete spectrum has a "
          "multiple or clustered eigenvalue there (try another pde.resolution)",
          FormatComplex(lambda), n, FormatComplex(sigma)));
    }
    Vector unit = Vector::Zero(n + 1);
    unit(n) = 1.0;
    const Vector x = lu.solve(unit).head(n);
    const Vector y = lu.transpose().solve(unit).head(n);
    if (!x.allFinite() || !y.allFinite() || x.norm() == 0.0 || y.norm() == 0.0) break;
    r = x.normalized();
    l = y.normalized();
    const Scalar overlap = l.transpose() * r;
    if (std::abs(overlap) < 1e-12) break;
    const Scalar previous = estimate;
    estimate = Scalar(l.transpose() * (a * r)) / overlap;
    residual = (a * r - estimate * r).norm();
    // Done when the residual is at the rounding of A_h, or small and the eigenvalue settled: for a
    // stiff operator (‖A_h‖ ∝ N⁴) a residual of 1e-13 ‖A_h‖ alone leaves the eigenvector, and so the
    // mode's projection, far less accurate than the eigenvalue (1e-5 at N = 200 for a beam).
    const bool settled = std::abs(estimate - previous) <= 1e-14 * std::max(1.0, std::abs(estimate));
    if (residual <= 8.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, a_norm) ||
        (residual <= 1e-13 * std::max(1.0, a_norm) && settled && iteration >= kFixedShiftIterations)) {
      break;
    }
    if (iteration + 1 >= kFixedShiftIterations) sigma = estimate;
  }
  const Scalar scale = l.transpose() * r;
  if (!(residual <= 1e-8 * std::max(1.0, a_norm)) || std::abs(scale) < 1e-12) {
    throw NumericalError(fmt::format(
        "moving the unstable PDE mode at {} into the ODE: no discrete eigenvector of the "
        "discretised PDE ({} states) was found near it (residual {:.1e} relative to ||A_h|| = "
        "{:.1e}); check the plugin's UnstableModes() against its Discretize(), or try another "
        "pde.resolution", FormatComplex(lambda), n, residual, a_norm));
  }
  *right = r.template cast<Complex>();
  *left = (l / scale).template cast<Complex>();
  *discrete_lambda = estimate;
}

void DiscreteModeVectors(const SparseMatrix& a, Complex lambda, Eigen::VectorXcd* right, Eigen::VectorXcd* left,
                         Complex* discrete_lambda) {
  if (lambda.imag() == 0.0) {
    DiscreteModeVectorsIn<double>(a, lambda.real(), right, left, discrete_lambda);
  } else {
    DiscreteModeVectorsIn<Complex>(a, lambda, right, left, discrete_lambda);
  }
}

/// One moved mode in real form (UnstableMode): Λ (1 × 1 or 2 × 2), output and input couplings.
struct RealModeBlock {
  Eigen::MatrixXd generator, output, input;
};

RealModeBlock RealForm(const UnstableMode& mode) {
  RealModeBlock block;
  if (!mode.pair()) {
    block.generator = Eigen::MatrixXd::Constant(1, 1, mode.eigenvalue);
    block.output = mode.output_coupling;
    block.input = mode.input_coupling;
    return block;
  }
  const double a = mode.eigenvalue, b = mode.frequency;
  const Eigen::VectorXcd c = mode.OutputCoupling();
  const Eigen::RowVectorXcd beta = mode.InputCoupling();
  block.generator.resize(2, 2);
  block.generator << a, b, -b, a;
  block.output.resize(c.size(), 2);
  block.output << c.real(), c.imag();
  block.input.resize(2, beta.size());
  block.input << 2.0 * beta.real(), -2.0 * beta.imag();
  return block;
}

}  // namespace

DiscreteSystem WithInputFilter(const DiscreteSystem& plain, double pole) {
  // Remark 3.8 (there p = 1): [ż; ẋ_u] = [[A, B], [0, −p I]] [z; x_u] + [0; p I] v, output
  // C z (+ D x_u). The factor p on v keeps the filter's DC gain 1 for every pole.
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
    a.emplace_back(n + j, n + j, -pole);
    b.emplace_back(n + j, j, pole);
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
  for (auto& profile : filtered.profiles) {
    profile.map.conservativeResize(profile.map.rows(), n + m);
    if (profile.input_map.size() == 0) continue;
    // The PDE's input is now the filter state x_u (the system's input is v): a node whose value
    // the input is reads x_u, the columns n … n + m − 1.
    profile.map = SparseMatrix(profile.map + Embed(profile.input_map, profile.map.rows(), n + m, 0, n));
    profile.input_map = SparseMatrix();
  }
  return filtered;
}

DesignPde::DesignPde(const PdeModel& model, Role role, int resolution, const PdeRequirements& needs,
                     const InputFilter& filter)
    : model_(model), info_(model.Info()) {
  if (std::find(info_.roles.begin(), info_.roles.end(), role) == info_.roles.end()) {
    std::string supported;
    for (Role r : info_.roles) supported += (supported.empty() ? "" : ", ") + std::string(ToString(r));
    throw InputError(fmt::format("pde.role: the PDE ({}) does not support the role '{}'; it supports: {}",
                                 info_.description, ToString(role), supported.empty() ? "none" : supported));
  }
  resolution_ = resolution > 0 ? resolution : info_.default_resolution;
  moved_modes_ = model.UnstableModes();
  const bool filterable = needs.filter_non_admissible_input && role == Role::kActuator;
  filtered_ = filterable && (filter.mode == InputFilter::Mode::kPole ||
                             (filter.mode == InputFilter::Mode::kAuto && !info_.input_admissible));
  filter_pole_ = filter.mode == InputFilter::Mode::kPole ? filter.pole : 1.0;
  if (filterable && filter.mode == InputFilter::Mode::kOff && !info_.input_admissible) {
    notes_.push_back(fmt::format(
        "design.input_filter: off in front of a non-admissible input ({}): outside Theorems 3.4 / 3.7, "
        "which Remark 3.8's filter brings it into; only the verification of the discrete loop vouches "
        "for this design", info_.description));
  }
  if (!filterable && filter.mode == InputFilter::Mode::kPole) {
    notes_.push_back(role == Role::kSensor
                         ? "design.input_filter is ignored: a sensor cascade's PDE input is the plant's output"
                         : "design.input_filter is ignored: this design method acts on the PDE's input directly");
  }
  inputs_ = static_cast<int>(info_.input_names.size());
  outputs_ = static_cast<int>(info_.output_names.size());
  // Transport lines and absorbing strings have an empty spectrum (abscissa −∞), but G grows like
  // e^{−s ℓ/c} to the left: keep the contour of the Riesz–Dunford integral near σ(E1) anyway.
  unfiltered_abscissa_ = std::max(info_.stable_part_abscissa, -4.0);
  stable_abscissa_ = filtered_ ? std::max(unfiltered_abscissa_, -filter_pole_) : unfiltered_abscissa_;
  if (needs.exponentially_stable_part && !(stable_abscissa_ < 0)) {
    throw DesignError(fmt::format(
        "the PDE ({}) is not exponentially stable once its unstable modes are moved out "
        "(spectral abscissa of the stable part {:g}); the Sylvester design needs Assumption 3.1 "
        "(resp. 4.1): stabilise the PDE first (e.g. boundary damping)",
        info_.description, info_.stable_part_abscissa));
  }
  if (filtered_ && !moved_modes_.empty()) {
    throw DesignError(filter.mode == InputFilter::Mode::kPole
                          ? "design.input_filter: a filter in front of a PDE with unstable modes is not supported "
                            "(the moved modes would be driven through the filter); use auto or off"
                          : "a PDE with unstable modes and a non-admissible input (Remark 3.8 filter) "
                            "is not supported");
  }
  for (const auto& mode : moved_modes_) {
    const auto sized = [](Eigen::Index size, Eigen::Index expected) { return size == 0 || size == expected; };
    if (mode.output_coupling.size() != outputs_ || mode.input_coupling.size() != inputs_ ||
        !sized(mode.output_coupling_imag.size(), outputs_) || !sized(mode.input_coupling_imag.size(), inputs_) ||
        !std::isfinite(mode.eigenvalue) || !std::isfinite(mode.frequency) || mode.frequency < 0.0 ||
        !mode.OutputCoupling().allFinite() || !mode.InputCoupling().allFinite()) {
      throw PluginError(fmt::format(
          "plugin contract: UnstableModes() of the PDE ({}) returned the mode at {} with output "
          "coupling [{}] and input coupling [{}] (expected {} and {} finite entries); for extreme "
          "parameters the plugin should refuse them instead",
          info_.description, FormatComplex(mode.lambda()), fmt::join(mode.output_coupling.data(),
                                                         mode.output_coupling.data() + mode.output_coupling.size(), ", "),
          fmt::join(mode.input_coupling.data(), mode.input_coupling.data() + mode.input_coupling.size(), ", "),
          outputs_, inputs_));
    }
  }

  DiscreteSystem plain = model.Discretize(resolution_);
  discrete_ = filtered_ ? WithInputFilter(plain, filter_pole_) : std::move(plain);

  // The real form of the moved modes, and A_h's invariant subspaces at them in the same form.
  Eigen::Index k = 0;
  for (const auto& mode : moved_modes_) {
    mode_offsets_.push_back(k);
    k += mode.states();
  }
  const Eigen::Index n = discrete_.A.rows();
  moved_generator_ = Eigen::MatrixXd::Zero(k, k);
  moved_output_coupling_ = Eigen::MatrixXd::Zero(outputs_, k);
  moved_input_coupling_ = Eigen::MatrixXd::Zero(k, inputs_);
  mode_right_.resize(n, k);
  mode_left_.resize(n, k);
  discrete_mode_eigenvalues_.resize(k);
  std::vector<Eigen::VectorXcd> found;  // the complex right eigenvectors, for the duplicate test
  for (std::size_t j = 0; j < moved_modes_.size(); ++j) {
    const auto& mode = moved_modes_[j];
    const Eigen::Index at = mode_offsets_[j], size = mode.states();
    const RealModeBlock block = RealForm(mode);
    moved_generator_.block(at, at, size, size) = block.generator;
    moved_output_coupling_.middleCols(at, size) = block.output;
    moved_input_coupling_.middleRows(at, size) = block.input;

    Eigen::VectorXcd right, left;
    Complex lambda_h;
    DiscreteModeVectors(discrete_.A, mode.lambda(), &right, &left, &lambda_h);
    for (std::size_t i = 0; i < found.size(); ++i) {
      // Against the earlier mode's eigenvector and its conjugate (the other member of a pair).
      const double cosine = std::max(std::abs(Complex(found[i].normalized().adjoint() * right.normalized())),
                                     std::abs(Complex(found[i].normalized().transpose() * right.normalized())));
      if (cosine > 1.0 - 1e-6) {
        throw NumericalError(fmt::format(
            "moving the unstable PDE modes into the ODE: the plugin's modes at {} and {} both "
            "lead to the discrete eigenvalue {} ({} states); the discrete spectrum has no "
            "eigenvalue near {} (check UnstableModes() against Discretize(), or pde.resolution)",
            FormatComplex(moved_modes_[i].lambda()), FormatComplex(mode.lambda()), FormatComplex(lambda_h), n,
            FormatComplex(mode.lambda())));
      }
    }
    found.push_back(right);
    // Scale the discrete eigenvector like the plugin's φ, so that the ODE coordinates of the
    // augmented plant are the same functionals of z_h: match C_h r to Cφ (least squares over the
    // outputs), or, for a mode the output does not see, yᵀ B_h to ⟨B, ψ⟩.
    const Eigen::VectorXcd c_phi = mode.OutputCoupling();
    const Eigen::RowVectorXcd b_psi = mode.InputCoupling();
    const Eigen::VectorXcd c_r = discrete_.C.cast<Complex>() * right;
    Complex scale = 1.0;
    if (c_phi.norm() > 1e-12 && c_r.norm() > 1e-300) {
      scale = Complex(c_r.adjoint() * c_phi) / c_r.squaredNorm();
    } else {
      const Eigen::RowVectorXcd l_b = left.transpose() * discrete_.B.cast<Complex>();
      if (!(l_b.norm() > 1e-300) || !(b_psi.squaredNorm() > 0.0)) {
        throw DesignError(fmt::format(
            "the unstable PDE mode at {} is neither seen by the PDE's output nor driven by its "
            "input (discrete view at {} states): no design can stabilise it", FormatComplex(mode.lambda()), n));
      }
      scale = Complex(b_psi.conjugate() * l_b.transpose()) / b_psi.squaredNorm();
    }
    if (!std::isfinite(std::abs(scale)) || scale == 0.0) {
      throw NumericalError(fmt::format(
          "moving the unstable PDE mode at {} into the ODE: its discrete eigenvector cannot be "
          "scaled like the plugin's eigenfunction at {} states (scale {}); try another "
          "pde.resolution", FormatComplex(mode.lambda()), n, FormatComplex(scale)));
    }
    right *= scale;
    left /= scale;
    if (mode.pair()) {
      // The pair's real form needs yᵀ r̄ = 0 (λ_h ≠ λ̄_h), which the computed vectors meet only to
      // their accuracy: about the residual over the gap 2|Im λ_h|, i.e. ε ‖A_h‖ / |Im λ_h| for a
      // stiff operator (1e-7 for a beam whose ‖A_h‖ grows like N⁴). A small ε = yᵀ r̄ is such an
      // error and is removed exactly, y ← (y − ε ȳ)/(1 − |ε|²) (then yᵀ r = 1, yᵀ r̄ = 0), up to 1e-2
      // (a beam at N = 3000 reaches 7.5e-4); beyond, the discrete pair is nearly real or double,
      // and no projection is well conditioned.
      const Complex epsilon = left.transpose() * right.conjugate();
      if (!(std::abs(epsilon) < 1e-2) || !(std::abs(lambda_h.imag()) > 1e-6 * std::abs(lambda_h))) {
        throw NumericalError(fmt::format(
            "moving the unstable PDE pair at {} into the ODE: its discrete eigenvalue {} at {} states is "
            "(nearly) real or double (|y^T conj(r)| = {:.1e} for y^T r = 1), so the pair has no "
            "well-conditioned real form; move the plugin's parameters away from a double eigenvalue, or "
            "check UnstableModes() against Discretize()",
            FormatComplex(mode.lambda()), FormatComplex(lambda_h), n, std::abs(epsilon)));
      }
      left = (left - epsilon * left.conjugate()) / (1.0 - std::norm(epsilon));
      mode_right_.col(at) = right.real();
      mode_right_.col(at + 1) = right.imag();
      mode_left_.col(at) = 2.0 * left.real();
      mode_left_.col(at + 1) = -2.0 * left.imag();
      // Uᵀ V = I now holds to rounding (yᵀ r = 1, yᵀ r̄ = 0 by construction).
      const double off_identity =
          (mode_left_.middleCols(at, 2).transpose() * mode_right_.middleCols(at, 2) - Eigen::Matrix2d::Identity()).norm();
      if (!(off_identity < 1e-6)) {
        throw NumericalError(fmt::format(
            "moving the unstable PDE pair at {} into the ODE: its real-form projection at {} states is off by "
            "|U^T V - I| = {:.1e} after biorthogonalization; the discrete eigenvectors are too ill-conditioned",
            FormatComplex(mode.lambda()), n, off_identity));
      }
      discrete_mode_eigenvalues_(at) = lambda_h;
      discrete_mode_eigenvalues_(at + 1) = std::conj(lambda_h);
    } else {
      mode_right_.col(at) = right.real();
      mode_left_.col(at) = left.real();
      discrete_mode_eigenvalues_(at) = lambda_h.real();
    }
  }
}

Eigen::MatrixXcd DesignPde::Transfer(Complex s) const {
  Eigen::MatrixXcd g = UnfilteredTransfer(s);
  if (filtered_) g *= filter_pole_ / (s + filter_pole_);
  return g;
}

Eigen::MatrixXcd DesignPde::UnfilteredTransfer(Complex s) const {
  Eigen::MatrixXcd g = model_.TransferFunction(s);
  for (const auto& mode : moved_modes_) {
    // G_s(s) = G(s) − Cφ ⟨B, ψ⟩ / (s − λ) (and the conjugate term for a pair): the moved
    // mode's contribution removed.
    const Eigen::MatrixXcd residue = mode.OutputCoupling() * mode.InputCoupling();
    g -= residue / (s - mode.lambda());
    if (mode.pair()) g -= residue.conjugate() / (s - std::conj(mode.lambda()));
  }
  return g;
}

AugmentedPlant AugmentPlant(const PlantMatrices& plant, const DesignPde& pde, Role role) {
  const Eigen::Index n = plant.E.rows();
  const Eigen::Index m = pde.inputs();
  const Eigen::Index q = pde.outputs();
  AugmentedPlant result;
  result.original_states = n;
  const Eigen::Index k = pde.moved_states();
  const Eigen::MatrixXd& coupling_out = pde.moved_output_coupling();
  const Eigen::MatrixXd& coupling_in = pde.moved_input_coupling();
  const Eigen::MatrixXd& lambdas = pde.moved_generator();
  const Eigen::MatrixXd& e = plant.E;
  const Eigen::MatrixXd& f = plant.F;
  const Eigen::MatrixXd& g = plant.G;
  const Eigen::MatrixXd& h = plant.H;
  const Eigen::MatrixXd& j_mat = plant.J;

  if (role == Role::kActuator) {
    // ẇ = Ew + F C z + J u, y = G w + H C z; the PDE has m inputs and q outputs.
    const Eigen::Index p = g.rows();
    // Moving modes ζ (ζ̇ = Λζ + ⟨B,ψ⟩u, C z = Cφ ζ + C z_s, in real form): E ← [[E, F Cφ], [0, Λ]],
    // F ← [F; 0], J ← [J; ⟨B,ψ⟩], G ← [G, H Cφ].
    result.E = Eigen::MatrixXd::Zero(n + k, n + k);
    result.E.topLeftCorner(n, n) = e;
    result.E.topRightCorner(n, k) = f * coupling_out;
    result.E.bottomRightCorner(k, k) = lambdas;
    result.F = Eigen::MatrixXd::Zero(n + k, q);
    result.F.topRows(n) = f;
    result.J = Eigen::MatrixXd::Zero(n + k, m);
    result.J.topRows(n) = j_mat;
    result.J.bottomRows(k) = coupling_in;
    result.G = Eigen::MatrixXd::Zero(p, n + k);
    result.G.leftCols(n) = g;
    result.G.rightCols(k) = h * coupling_out;
    result.H = h;
  } else {
    // ẇ = Ew + F u, ż = Az + B(Gw + Hu), y = C z + J w; the PDE has q_in = m inputs.
    const Eigen::Index mu = f.cols();
    // Moving mode ζ (ζ̇ = λζ + ⟨B,ψ⟩(Gw + Hu), y = Cφ ζ + C z_s): E ← [[E, 0], [⟨B,ψ⟩G, Λ]],
    // F ← [F; ⟨B,ψ⟩H], G ← [G, 0], J ← [J, Cφ].
    result.E = Eigen::MatrixXd::Zero(n + k, n + k);
    result.E.topLeftCorner(n, n) = e;
    result.E.bottomLeftCorner(k, n) = coupling_in * g;
    result.E.bottomRightCorner(k, k) = lambdas;
    result.F = Eigen::MatrixXd::Zero(n + k, mu);
    result.F.topRows(n) = f;
    result.F.bottomRows(k) = coupling_in * h;
    result.G = Eigen::MatrixXd::Zero(m, n + k);
    result.G.leftCols(n) = g;
    result.H = h;
    result.J = Eigen::MatrixXd::Zero(q, n + k);
    result.J.leftCols(n) = j_mat;
    result.J.rightCols(k) = coupling_out;
  }
  return result;
}

}  // namespace pdeode::synthesis
