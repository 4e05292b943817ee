// A plugin with planted author mistakes, for the teeth of `pdeode plugin-check` (tests/conformance/
// CMakeLists.txt runs each mistake and expects the check to name it).
//
// The correct model: z_t = a z_xx + r z on (0, ℓ), z(0) = 0, input z_x(ℓ) = u (B = a δ_ℓ on L²),
// output y = z(ℓ). With μ² = (s − r)/a, ẑ = c sinh μx and c μ cosh μℓ = u, so
//     G(s) = tanh(μℓ) / μ,
// an even function of μ. Eigenvalues λ_k = r − a ((k + ½) π / ℓ)², φ_k = sin((k + ½) π x / ℓ),
// ψ_k = (2/ℓ) φ_k (⟨φ, ψ⟩ = 1), C φ_k = φ_k(ℓ) = (−1)^k, ⟨B, ψ_k⟩ = a ψ_k(ℓ) = (2a/ℓ)(−1)^k: the
// residue of G at λ_k is 2a/ℓ. Discretization: nodes x_j = jh, z_0 = 0 eliminated, the last
// node a half cell, (h/2) z_N' = a u − a (z_N − z_{N−1})/h + (h/2) r z_N; second order.
//
// `mistake` plants one error at a time:
//   none             the correct model (passes plugin-check --each)
//   sign_off_default G has the wrong sign where r < 0 (off the defaults' branch: --each's sign
//                    change of r finds it)
//   ill_posed        the schema admits a < 0 and the model accepts it (an ill-posed operator:
//                    --each's sign change of a finds it by the well-posedness check)
//   abscissa_twice   the declared abscissa of the stable part is twice too negative
//   eigenvalue_typo  λ_0 computed with (k + ½) π typed as 1.5707 (relative error 2e-5)
//   coupling_doubled ⟨B, ψ⟩ of an unstable mode doubled (visible only where a mode is unstable:
//                    --each's range end r = 10 makes λ_0 unstable)
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/plugin/abi.h"

namespace {

using pdeode::Complex;
constexpr double kPi = 3.14159265358979323846;

class PlantedRod final : public pdeode::PdeModel {
 public:
  PlantedRod(double length, double a, double r, std::string mistake)
      : length_(length), a_(a), r_(r), mistake_(std::move(mistake)) {
    if (mistake_ != "ill_posed") {
      PDEODE_THROW_UNLESS(a_ > 0.0, "planted_rod: diffusivity must be > 0, got {}", a_);
    }
  }

  double Lambda(int k) const {
    const double half = (mistake_ == "eigenvalue_typo" && k == 0) ? 1.5707 : (k + 0.5) * kPi;
    return r_ - a_ * (half / length_) * (half / length_);
  }

  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = {pdeode::Role::kActuator, pdeode::Role::kSensor};
    info.input_names = {fmt::format("z_x({:g})", length_)};
    info.output_names = {fmt::format("z({:g})", length_)};
    info.default_resolution = 100;
    info.declared_order = 2.0;
    int k = 0;
    while (a_ > 0.0 && Lambda(k) >= 0.0 && k < 1000) ++k;  // (a < 0: the formula's λ_0, as written)
    info.stable_part_abscissa = mistake_ == "abscissa_twice" ? 2.0 * Lambda(k) : Lambda(k);
    info.description = fmt::format("planted_rod (mistake: {}) z_t = {:g} z_xx + {:g} z", mistake_, a_, r_);
    return info;
  }

  Eigen::MatrixXcd TransferFunction(Complex s) const override {
    const Complex mu = std::sqrt((s - r_) / a_);
    // tanh(μℓ)/μ, exponentially scaled for large |μℓ| (Re μ ≥ 0 by the principal root).
    const Complex e = std::exp(-2.0 * mu * length_);
    Complex g = std::abs(mu * length_) < 1e-4 ? Complex(length_) : (1.0 - e) / ((1.0 + e) * mu);
    if (mistake_ == "sign_off_default" && r_ < 0.0) g = -g;
    return Eigen::MatrixXcd::Constant(1, 1, g);
  }

  std::vector<Complex> KnownEigenvalues(int count) const override {
    std::vector<Complex> result;
    if (a_ <= 0.0) return result;  // the author's formulas assume a > 0
    for (int k = 0; k < count; ++k) result.emplace_back(Lambda(k), 0.0);
    return result;
  }

  std::vector<pdeode::UnstableMode> UnstableModes() const override {
    std::vector<pdeode::UnstableMode> modes;
    for (int k = 0; a_ > 0.0 && k < 1000 && Lambda(k) >= 0.0; ++k) {
      pdeode::UnstableMode mode;
      mode.eigenvalue = Lambda(k);
      const double sign = k % 2 == 0 ? 1.0 : -1.0;
      mode.output_coupling = Eigen::VectorXd::Constant(1, sign);
      const double coupling = 2.0 * a_ / length_ * sign;
      mode.input_coupling = Eigen::RowVectorXd::Constant(1, mistake_ == "coupling_doubled" ? 2.0 * coupling : coupling);
      modes.push_back(mode);
    }
    return modes;
  }

  pdeode::DiscreteSystem Discretize(int resolution) const override {
    const int n = resolution;  // states z_1 … z_N
    const double h = length_ / n;
    std::vector<Eigen::Triplet<double>> a, gram;
    for (int j = 1; j <= n; ++j) {
      const int i = j - 1;
      const double w = j == n ? 0.5 * h : h;
      gram.emplace_back(i, i, w);
      a.emplace_back(i, i, r_ - (j == n ? a_ / (h * w) : 2.0 * a_ / (h * h)));
      if (j > 1) a.emplace_back(i, i - 1, a_ / (h * w));
      if (j < n) a.emplace_back(i, i + 1, a_ / (h * h));
    }
    pdeode::DiscreteSystem system;
    system.A.resize(n, n);
    system.A.setFromTriplets(a.begin(), a.end());
    system.B.resize(n, 1);
    system.B.insert(n - 1, 0) = a_ / (0.5 * h);
    system.C.resize(1, n);
    system.C.insert(0, n - 1) = 1.0;
    system.D.resize(1, 1);
    system.gram.resize(n, n);
    system.gram.setFromTriplets(gram.begin(), gram.end());
    Eigen::VectorXd nodes(n);
    for (int j = 1; j <= n; ++j) nodes(j - 1) = j * h;
    system.nodes = nodes;
    pdeode::ProfileMap profile;
    profile.name = "z";
    profile.map.resize(n, n);
    profile.map.setIdentity();
    system.profiles.push_back(std::move(profile));
    return system;
  }

 private:
  double length_, a_, r_;
  std::string mistake_;
};

class PlantedRodPlugin final : public pdeode::PdePlugin {
 public:
  PlantedRodPlugin() {
    schema_.AddReal("length", 1.0, "m", "rod length", pdeode::Range::Above(0.0));
    // The correct schema would say Range::Above(0) for a; the ill_posed mistake needs the wide one,
    // and the model refuses a <= 0 unless that mistake is planted.
    schema_.AddReal("diffusivity", 1.0, "m^2/s", "a in z_t = a z_xx + r z", pdeode::Range::Between(-10.0, 10.0));
    schema_.AddReal("reaction", 0.0, "1/s", "r in z_t = a z_xx + r z", pdeode::Range::Between(-10.0, 10.0));
    schema_.AddChoice("mistake", "none",
                      {"none", "sign_off_default", "ill_posed", "abscissa_twice", "eigenvalue_typo", "coupling_doubled"},
                      "the planted mistake");
  }
  std::string Description() const override { return "A heat rod with planted mistakes (tests of plugin-check)."; }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet& parameters,
                                                const pdeode::HostServices& /*services*/) const override {
    return std::make_unique<PlantedRod>(parameters.GetReal("length"), parameters.GetReal("diffusivity"),
                                        parameters.GetReal("reaction"), parameters.GetString("mistake"));
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

PDEODE_REGISTER_PLUGIN(PlantedRodPlugin, "planted_rod", "1.0.0")
