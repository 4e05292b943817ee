// Test plugin `synth_linear`: a finite-dimensional "PDE" ż = A z + B u, y = C z, whose discrete
// view is the system itself (exact at any resolution) and whose transfer function
// G(s) = C (sI − A)⁻¹ B is computed here by a dense complex solve. The synthesis tests compare
// the designs on it with dense Kronecker solutions of the Sylvester equations.
//
// `variant`:
//   jordan         A = [[-2, 1], [0, -3]], B = [0; 1], C = [1, 0]         (SISO, σ(A) = {-2, -3})
//   mimo           A = [[-1, 1, 0], [0, -2, 1], [0.5, 0, -4]], B = [[1, 0], [0, 0], [0, 1]],
//                  C = [[1, 0, 0], [0, 1, 1]]                               (2 inputs, 2 outputs)
//   unstable       A = [[0.5, 0], [1, -2]], B = [1; 1], C = [1, 1]: the eigenvalue 0.5 is reported
//                  by UnstableModes() (φ = [2.5, 1], ψ = [0.4, 0], Cφ = 3.5, ⟨B, ψ⟩ = 0.4)
//   oscillating    A = [[0.3, 1.2, 0], [-1.2, 0.3, 0], [1, 0, -2]], B = [1; 0; 1], C = [1, 0, 1]: the
//                  pair λ = 0.3 ± 1.2i is reported by UnstableModes() as one entry. At λ = 0.3 + 1.2i:
//                  φ = (1 + i) [1, i, 1/(λ + 2)] (A φ = λ φ), ψ-row y = [1/2, −i/2, 0] / (1 + i)
//                  (yᵀ A = λ yᵀ, yᵀ φ = 1), so C φ = (1 + i)(1 + 1/(λ + 2)) and ⟨B, ψ⟩ = yᵀ B =
//                  (1 − i)/4: both complex, so the real form's signs are exercised; σ of the
//                  stable part: {−2}
//   actuator_only  as jordan, but Info().roles = {actuator}
#include <Eigen/Dense>

#include <string>

#include "pdeode/plugin/abi.h"

namespace {

struct LinearData {
  Eigen::MatrixXd a, b, c;
  std::vector<pdeode::Role> roles{pdeode::Role::kActuator, pdeode::Role::kSensor};
  std::vector<pdeode::UnstableMode> modes;
  double abscissa{-1.0};
};

LinearData MakeData(const std::string& variant) {
  LinearData data;
  if (variant == "mimo") {
    data.a.resize(3, 3);
    data.a << -1, 1, 0, 0, -2, 1, 0.5, 0, -4;
    data.b.resize(3, 2);
    data.b << 1, 0, 0, 0, 0, 1;
    data.c.resize(2, 3);
    data.c << 1, 0, 0, 0, 1, 1;
  } else if (variant == "unstable") {
    data.a.resize(2, 2);
    data.a << 0.5, 0, 1, -2;
    data.b.resize(2, 1);
    data.b << 1, 1;
    data.c.resize(1, 2);
    data.c << 1, 1;
    pdeode::UnstableMode mode;
    mode.eigenvalue = 0.5;
    mode.output_coupling = Eigen::VectorXd::Constant(1, 3.5);   // C φ, φ = [2.5, 1]
    mode.input_coupling = Eigen::RowVectorXd::Constant(1, 0.4);  // ψᵀ B, ψ = [0.4, 0]
    mode.description = "the eigenvalue 0.5 of the test system";
    data.modes.push_back(mode);
  } else if (variant == "oscillating") {
    data.a.resize(3, 3);
    data.a << 0.3, 1.2, 0, -1.2, 0.3, 0, 1, 0, -2;
    data.b.resize(3, 1);
    data.b << 1, 0, 1;
    data.c.resize(1, 3);
    data.c << 1, 0, 1;
    const pdeode::Complex lambda(0.3, 1.2);
    const pdeode::Complex c_phi = pdeode::Complex(1.0, 1.0) * (1.0 + 1.0 / (lambda + 2.0));
    const pdeode::Complex b_psi = 0.5 / pdeode::Complex(1.0, 1.0);
    pdeode::UnstableMode mode;
    mode.eigenvalue = lambda.real();
    mode.frequency = lambda.imag();
    mode.output_coupling = Eigen::VectorXd::Constant(1, c_phi.real());
    mode.output_coupling_imag = Eigen::VectorXd::Constant(1, c_phi.imag());
    mode.input_coupling = Eigen::RowVectorXd::Constant(1, b_psi.real());
    mode.input_coupling_imag = Eigen::RowVectorXd::Constant(1, b_psi.imag());
    mode.description = "the pair 0.3 +- 1.2i of the test system";
    data.modes.push_back(mode);
  } else {
    data.a.resize(2, 2);
    data.a << -2, 1, 0, -3;
    data.b.resize(2, 1);
    data.b << 0, 1;
    data.c.resize(1, 2);
    data.c << 1, 0;
    if (variant == "actuator_only") data.roles = {pdeode::Role::kActuator};
  }
  // Rightmost eigenvalue of A once the unstable modes are removed.
  Eigen::EigenSolver<Eigen::MatrixXd> solver(data.a, false);
  data.abscissa = -1e300;
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i) {
    const double re = solver.eigenvalues()(i).real();
    if (re < 0) data.abscissa = std::max(data.abscissa, re);
  }
  return data;
}

class LinearModel final : public pdeode::PdeModel {
 public:
  explicit LinearModel(std::string variant) : variant_(std::move(variant)), data_(MakeData(variant_)) {}

  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = data_.roles;
    for (Eigen::Index j = 0; j < data_.b.cols(); ++j) info.input_names.push_back("u" + std::to_string(j));
    for (Eigen::Index i = 0; i < data_.c.rows(); ++i) info.output_names.push_back("y" + std::to_string(i));
    info.default_resolution = static_cast<int>(data_.a.rows());
    info.declared_order = 2.0;
    info.stable_part_abscissa = data_.abscissa;
    info.input_admissible = true;
    info.description = "finite-dimensional test system '" + variant_ + "'";
    return info;
  }

  Eigen::MatrixXcd TransferFunction(pdeode::Complex s) const override {
    const Eigen::Index n = data_.a.rows();
    const Eigen::MatrixXcd resolvent =
        s * Eigen::MatrixXcd::Identity(n, n) - data_.a.cast<pdeode::Complex>();
    return data_.c.cast<pdeode::Complex>() *
           resolvent.partialPivLu().solve(data_.b.cast<pdeode::Complex>());
  }

  std::vector<pdeode::UnstableMode> UnstableModes() const override { return data_.modes; }

  pdeode::DiscreteSystem Discretize(int /*resolution*/) const override {
    const Eigen::Index n = data_.a.rows();
    pdeode::DiscreteSystem system;
    system.A = data_.a.sparseView();
    system.B = data_.b.sparseView();
    system.C = data_.c.sparseView();
    system.D = pdeode::SparseMatrix(data_.c.rows(), data_.b.cols());
    system.nodes = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
    system.gram = Eigen::MatrixXd::Identity(n, n).sparseView();
    pdeode::ProfileMap profile{"z", Eigen::MatrixXd::Identity(n, n).sparseView(), {}};
    system.profiles.push_back(profile);
    return system;
  }

 private:
  std::string variant_;
  LinearData data_;
};

class LinearPlugin final : public pdeode::PdePlugin {
 public:
  LinearPlugin() {
    schema_.AddChoice("variant", "jordan", {"jordan", "mimo", "unstable", "oscillating", "actuator_only"},
                      "which finite-dimensional test system");
  }
  std::string Description() const override {
    return "test plugin: finite-dimensional linear systems with closed-form Sylvester references";
  }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet& parameters,
                                                const pdeode::HostServices& /*services*/) const override {
    return std::make_unique<LinearModel>(parameters.GetString("variant"));
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

PDEODE_REGISTER_PLUGIN(LinearPlugin, "synth_linear", "1.0.0")
