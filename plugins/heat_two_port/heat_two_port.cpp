// The heat_two_port plugin: a heat rod seen as a two-port, m = q = 2 (the shipped multi-channel
// configuration). One file, as docs/writing-a-plugin.md recommends.
//
// PDE      z_t = a z_xx + r z on (0, ℓ), a > 0, r constant.
// Inputs   the boundary fluxes  z_x(0) = u1,  z_x(ℓ) = u2  (B = [−a δ_0, a δ_ℓ] on L²).
// Outputs  the end temperatures  y1 = z(0),  y2 = z(ℓ).
// Exact    with μ² = (s − r)/a, ẑ = α cosh μx + β sinh(μx)/μ; the inputs fix β = u1 and
//          α μ sinh μℓ = u2 − u1 cosh μℓ, so
//              G(s) = 1/(μ sinh μℓ) [[−cosh μℓ, 1], [−1, cosh μℓ]].
//          μ sinh μℓ and cosh μℓ are functions of μ² only: power series for |μ²ℓ²| < 1, and
//          with E = e^{−μℓ} (Re μ ≥ 0) beyond, G = 1/(μ(1 − E²)) [[−(1 + E²), 2E], [−2E, 1 + E²]].
//          Eigenvalues λ_k = r − a (kπ/ℓ)², k = 0, 1, ... (Neumann–Neumann). For r ≥ 0 the
//          constant mode λ_0 = r is unstable: φ = 1, ψ = 1/ℓ (⟨φ, ψ⟩ = 1 in L²), Cφ = (1, 1),
//          ⟨B, ψ⟩ = (−a/ℓ, a/ℓ); the residue of G at r is (a/ℓ) [[−1, 1], [−1, 1]], their product.
//          r must stay below aπ²/ℓ², so that λ_0 is the only eigenvalue with Re ≥ 0.
// Discrete N cells, nodes x_j = jh, all N + 1 nodes are states; interior (z_{j+1} − 2z_j +
//          z_{j−1}) a/h², the ends are half cells (ghost nodes): (h/2) z_0' = a(z_1 − z_0)/h −
//          a u1 + (h/2) r z_0 and (h/2) z_N' = a u2 − a(z_N − z_{N−1})/h + (h/2) r z_N. Gram:
//          trapezoid weights, W A_h symmetric. |G_h − G| = O(h²).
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

class HeatTwoPortModel final : public pdeode::PdeModel {
 public:
  HeatTwoPortModel(double length, double a, double r) : length_(length), a_(a), r_(r) {
    PDEODE_THROW_UNLESS(std::isfinite(length_) && length_ > 0.0 && length_ < 1e6,
                        "heat_two_port: length must be in (0, 1e6), got {}", length_);
    PDEODE_THROW_UNLESS(std::isfinite(a_) && a_ > 0.0 && a_ < 1e12,
                        "heat_two_port: diffusivity must be in (0, 1e12), got {}", a_);
    const double first = a_ * kPi * kPi / (length_ * length_);
    PDEODE_THROW_UNLESS(std::isfinite(r_) && r_ < first,
                        "heat_two_port: reaction {} would make a second mode unstable (it must "
                        "stay below a pi^2 / l^2 = {:g})", r_, first);
  }

  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = {pdeode::Role::kActuator, pdeode::Role::kSensor};
    info.input_names = {"z_x(0)", fmt::format("z_x({:g})", length_)};
    info.output_names = {"z(0)", fmt::format("z({:g})", length_)};
    info.stiffness = pdeode::StiffnessClass::kParabolic;
    info.default_resolution = 200;
    info.declared_order = 2.0;
    // The constant mode is moved into the ODE when r ≥ 0; otherwise it is the rightmost.
    info.stable_part_abscissa = r_ >= 0.0 ? r_ - a_ * kPi * kPi / (length_ * length_) : r_;
    info.input_admissible = true;
    info.description = fmt::format(
        "heat rod z_t = {:g} z_xx + {:g} z on (0, {:g}), inputs z_x(0) = u1, z_x({:g}) = u2, "
        "outputs y = (z(0), z({:g}))", a_, r_, length_, length_, length_);
    return info;
  }

  Eigen::MatrixXcd TransferFunction(Complex s) const override {
    const Complex m = (s - r_) / a_;  // μ²
    const Complex x = m * length_ * length_;
    Complex denominator, diagonal, off;  // G = [[−diagonal, off], [−off, diagonal]] / denominator
    if (std::abs(x) < 1.0) {
      // μ sinh μℓ = m ℓ Σ x^k/(2k+1)!,  cosh μℓ = Σ x^k/(2k)!
      Complex sinh_term = 0.0, cosh_term = 0.0, term = 1.0;  // term = x^k/(2k)!
      for (int k = 0; k < 30; ++k) {
        cosh_term += term;
        sinh_term += term / static_cast<double>(2 * k + 1);
        term *= x / static_cast<double>((2 * k + 1) * (2 * k + 2));
      }
      denominator = m * length_ * sinh_term;
      diagonal = cosh_term;
      off = 1.0;
    } else {
      const Complex mu = std::sqrt(m);  // principal: Re μ ≥ 0, so |E| ≤ 1
      const Complex e = std::exp(-mu * length_);
      denominator = mu * (1.0 - e * e);
      diagonal = 1.0 + e * e;
      off = 2.0 * e;
    }
    Eigen::MatrixXcd g(2, 2);
    g << -diagonal, off, -off, diagonal;
    return g / denominator;
  }

  std::vector<Complex> KnownEigenvalues(int count) const override {
    std::vector<Complex> values;
    for (int k = 0; k < count; ++k) {
      const double wave = k * kPi / length_;
      values.emplace_back(r_ - a_ * wave * wave, 0.0);
    }
    return values;
  }

  std::vector<pdeode::UnstableMode> UnstableModes() const override {
    if (r_ < 0.0) return {};
    pdeode::UnstableMode mode;
    mode.eigenvalue = r_;
    mode.output_coupling = Eigen::Vector2d(1.0, 1.0);                       // φ(0), φ(ℓ)
    mode.input_coupling = Eigen::RowVector2d(-a_ / length_, a_ / length_);  // ⟨B, ψ⟩, ψ = 1/ℓ
    mode.description = "phi = 1, psi = 1/l: the constant temperature of the insulated rod";
    return {mode};
  }

  pdeode::DiscreteSystem Discretize(int resolution) const override {
    PDEODE_THROW_UNLESS(resolution >= 2, "heat_two_port: resolution must be at least 2, got {}", resolution);
    const int cells = resolution;
    const int n = cells + 1;
    const double h = length_ / cells;
    using Triplet = Eigen::Triplet<double>;
    std::vector<Triplet> a, gram, identity;
    for (int j = 0; j < n; ++j) {
      const double weight = (j == 0 || j == cells) ? 0.5 * h : h;
      // Flux differences a(z_{j±1} − z_j)/h over the cell's weight, plus the reaction.
      double diagonal = r_;
      if (j > 0) {
        a.emplace_back(j, j - 1, a_ / (h * weight));
        diagonal -= a_ / (h * weight);
      }
      if (j < cells) {
        a.emplace_back(j, j + 1, a_ / (h * weight));
        diagonal -= a_ / (h * weight);
      }
      a.emplace_back(j, j, diagonal);
      gram.emplace_back(j, j, weight);
      identity.emplace_back(j, j, 1.0);
    }
    pdeode::DiscreteSystem system;
    system.A.resize(n, n);
    system.A.setFromTriplets(a.begin(), a.end());
    system.B.resize(n, 2);
    system.B.insert(0, 0) = -a_ / (0.5 * h);
    system.B.insert(cells, 1) = a_ / (0.5 * h);
    system.C.resize(2, n);
    system.C.insert(0, 0) = 1.0;
    system.C.insert(1, cells) = 1.0;
    system.D.resize(2, 2);
    system.nodes = Eigen::VectorXd::LinSpaced(n, 0.0, length_);
    system.gram.resize(n, n);
    system.gram.setFromTriplets(gram.begin(), gram.end());
    pdeode::ProfileMap profile;
    profile.name = "z";
    profile.map.resize(n, n);
    profile.map.setFromTriplets(identity.begin(), identity.end());
    system.profiles.push_back(std::move(profile));
    return system;
  }

 private:
  double length_;
  double a_;
  double r_;
};

class HeatTwoPortPlugin final : public pdeode::PdePlugin {
 public:
  HeatTwoPortPlugin() {
    schema_.AddReal("length", 1.0, "m", "rod length l; the domain is (0, l)", pdeode::Range::Above(0.0));
    schema_.AddReal("diffusivity", 1.0, "m^2/s", "a in z_t = a z_xx + r z", pdeode::Range::Above(0.0));
    schema_.AddReal("reaction", 0.0, "1/s",
                    "r in z_t = a z_xx + r z; r >= 0 makes the constant mode (eigenvalue r) "
                    "unstable, and r must stay below a pi^2 / l^2");
  }
  std::string Description() const override {
    return "Heat rod as a two-port (two inputs, two outputs): z_t = a z_xx + r z on (0, l) with "
           "the boundary fluxes z_x(0) = u1 and z_x(l) = u2 as inputs and the end temperatures "
           "z(0), z(l) as outputs. G(s) = [[-cosh(mu l), 1], [-1, cosh(mu l)]] / (mu sinh(mu l)), "
           "mu^2 = (s - r)/a; eigenvalues r - a (k pi / l)^2, the constant mode moved into the "
           "ODE for r >= 0. Second-order finite differences on N + 1 nodes (half cells at the "
           "ends), L2 trapezoid Gram matrix.";
  }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }
  std::unique_ptr<pdeode::PdeModel> CreateModel(const pdeode::ParameterSet& parameters,
                                                const pdeode::HostServices& /*services*/) const override {
    return std::make_unique<HeatTwoPortModel>(parameters.GetReal("length"), parameters.GetReal("diffusivity"),
                                              parameters.GetReal("reaction"));
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

PDEODE_REGISTER_PLUGIN(HeatTwoPortPlugin, "heat_two_port", "1.0.0")
