// example_lag: a pdeode PDE plugin built OUT OF TREE (see CMakeLists.txt next to this file and
// docs/writing-a-plugin.md). One file: the model, the plugin class, PDEODE_REGISTER_PLUGIN.
//
// The thermal lag of a wall: heat diffusion with Dirichlet ends,
//     z_t = k z_xx on (0, ℓ),   z(0, t) = 0 (ambient),   z(ℓ, t) = u(t) (the heated face),
// output either the heat flux into the cold face, y = k z_x(0), or the mean temperature
// y = (1/ℓ) ∫ z dx. With μ² = s/k and w = μℓ:
//     flux:  G(s) = (k/ℓ) · w / sinh w         (G(0) = k/ℓ)
//     mean:  G(s) = tanh(w/2) / w              (G(0) = 1/2)
// Both are even in w, hence functions of s = k w²/ℓ² alone: no branch of √ is ever chosen.
// Eigenvalues λ_n = −k (nπ/ℓ)², n ≥ 1; A is exponentially stable (no unstable modes).
//
// Discrete view (declared order 2): nodes x_j = j h, h = ℓ/N; states z_1 … z_{N−1} (the two
// Dirichlet nodes are not states), A_h = (k/h²) tridiag(1, −2, 1), the input enters through the
// stencil of node N − 1, y = k (4 z_1 − z_2)/(2h) (one-sided, second order, z_0 = 0) or the
// trapezoid mean. Gram matrix h·I (the L² trapezoid weights of the interior nodes). Profile "z"
// at all N + 1 nodes; its rows for the two Dirichlet nodes are zero (z_0 = 0, z_N = u is the
// input, not the state).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/plugin/abi.h"

namespace {

using pdeode::Complex;
using Triplet = Eigen::Triplet<double>;

enum class Output { kFlux, kMean };

/// w / sinh w, accurate near w = 0.
Complex WOverSinh(Complex w) {
  if (std::abs(w) < 1e-3) return 1.0 / (1.0 + w * w / 6.0);
  return w / std::sinh(w);
}

/// tanh(w/2) / w, accurate near w = 0.
Complex TanhHalfOverW(Complex w) {
  if (std::abs(w) < 1e-3) return 0.5 - w * w / 24.0;
  return std::tanh(w / 2.0) / w;
}

class LagModel final : public pdeode::PdeModel {
 public:
  LagModel(double length, double diffusivity, Output output)
      : length_(length), diffusivity_(diffusivity), output_(output) {}

  pdeode::ModelInfo Info() const override {
    pdeode::ModelInfo info;
    info.roles = {pdeode::Role::kActuator, pdeode::Role::kSensor};
    info.input_names = {"z(" + Number(length_) + ")"};
    info.output_names = {output_ == Output::kFlux ? "k z_x(0)" : "mean z"};
    info.stiffness = pdeode::StiffnessClass::kParabolic;
    info.default_resolution = 100;
    info.declared_order = 2.0;
    // The exact rightmost eigenvalue −kπ²/ℓ². A_h's is −(4k/h²) sin²(πh/2ℓ), kπ⁴h²/(12ℓ⁴) to
    // its right: inside the conformance tolerance 1e-8 ρ(A_h) ≈ 4e-8 k/h² once h ≤ ℓ/120, i.e.
    // for the finest of the default resolutions 50, 100, 200.
    info.stable_part_abscissa = -diffusivity_ * kPi * kPi / (length_ * length_);
    info.input_admissible = false;  // a Dirichlet boundary input is not admissible on L²
    info.description = "thermal lag z_t = " + Number(diffusivity_) + " z_xx on (0, " +
                       Number(length_) + "), z(0) = 0, z(" + Number(length_) +
                       ") = u; y = " + info.output_names[0];
    return info;
  }

  Eigen::MatrixXcd TransferFunction(Complex s) const override {
    const Complex w = std::sqrt(s / diffusivity_) * length_;
    Eigen::MatrixXcd g(1, 1);
    g(0, 0) = output_ == Output::kFlux ? diffusivity_ / length_ * WOverSinh(w) : TanhHalfOverW(w);
    return g;
  }

  std::vector<Complex> KnownEigenvalues(int count) const override {
    std::vector<Complex> eigenvalues;
    for (int n = 1; n <= count; ++n) {
      const double kappa = n * kPi / length_;
      eigenvalues.emplace_back(-diffusivity_ * kappa * kappa, 0.0);
    }
    return eigenvalues;
  }

  pdeode::DiscreteSystem Discretize(int resolution) const override {
    PDEODE_THROW_UNLESS(resolution >= 2, "example_lag: resolution {} is below 2", resolution);
    const int n = resolution;
    const int states = n - 1;  // z_1 .. z_{N-1}
    const double h = length_ / n;
    const double k = diffusivity_ / (h * h);

    std::vector<Triplet> a, b, c, d;
    // Coefficient `value` of z at `node` in row `row` of (A | B) or (C | D): node 0 is zero,
    // node N is the input u.
    const auto add = [&](std::vector<Triplet>& state, std::vector<Triplet>& input, int row,
                         int node, double value) {
      if (node == 0) return;
      if (node == n) {
        input.emplace_back(row, 0, value);
      } else {
        state.emplace_back(row, node - 1, value);
      }
    };
    for (int j = 1; j <= states; ++j) {
      add(a, b, j - 1, j - 1, k);
      add(a, b, j - 1, j, -2.0 * k);
      add(a, b, j - 1, j + 1, k);
    }
    if (output_ == Output::kFlux) {
      add(c, d, 0, 1, diffusivity_ * 4.0 / (2.0 * h));
      add(c, d, 0, 2, -diffusivity_ / (2.0 * h));
    } else {
      for (int j = 1; j <= n; ++j) add(c, d, 0, j, (j == n ? h / 2.0 : h) / length_);
    }

    pdeode::DiscreteSystem system;
    system.A.resize(states, states);
    system.A.setFromTriplets(a.begin(), a.end());
    system.B.resize(states, 1);
    system.B.setFromTriplets(b.begin(), b.end());
    system.C.resize(1, states);
    system.C.setFromTriplets(c.begin(), c.end());
    system.D.resize(1, 1);
    system.D.setFromTriplets(d.begin(), d.end());
    system.nodes = Eigen::VectorXd::LinSpaced(n + 1, 0.0, length_);
    system.gram.resize(states, states);
    system.gram.setIdentity();
    system.gram *= h;
    pdeode::ProfileMap profile;
    profile.name = "z";
    profile.map.resize(n + 1, states);
    std::vector<Triplet> p;
    for (int j = 1; j <= states; ++j) p.emplace_back(j, j - 1, 1.0);
    profile.map.setFromTriplets(p.begin(), p.end());
    system.profiles.push_back(std::move(profile));
    return system;
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  static std::string Number(double x) { return fmt::format("{:g}", x); }

  double length_;
  double diffusivity_;
  Output output_;
};

class LagPlugin final : public pdeode::PdePlugin {
 public:
  LagPlugin() {
    schema_.AddReal("length", 1.0, "m", "thickness ℓ of the wall (0, ℓ); z(ℓ) = u is the input",
                    pdeode::Range::Above(0.0));
    schema_.AddReal("diffusivity", 1.0, "m^2/s", "thermal diffusivity k in z_t = k z_xx", pdeode::Range::Above(0.0));
    schema_.AddChoice("output", "flux", {"flux", "mean"},
                      "flux: y = k z_x(0), the heat flux into the cold face; mean: y = (1/ℓ) ∫ z");
  }

  std::string Description() const override {
    return "Example out-of-tree plugin: the thermal lag of a wall, z_t = k z_xx on (0, l) with "
           "z(0) = 0 and the input z(l) = u; output the flux k z_x(0) or the mean temperature. "
           "G(s) = (k/l) w/sinh(w) or tanh(w/2)/w, w = l sqrt(s/k). Second-order finite "
           "differences on a uniform grid, Dirichlet nodes eliminated, L2 trapezoid Gram.";
  }
  const pdeode::ParameterSchema& Schema() const override { return schema_; }

  std::unique_ptr<pdeode::PdeModel> CreateModel(
      const pdeode::ParameterSet& parameters,
      const pdeode::HostServices& services) const override {
    const Output output =
        parameters.GetString("output") == "mean" ? Output::kMean : Output::kFlux;
    services.logger->debug("example_lag: length {}, diffusivity {}",
                           parameters.GetReal("length"), parameters.GetReal("diffusivity"));
    return std::make_unique<LagModel>(parameters.GetReal("length"),
                                      parameters.GetReal("diffusivity"), output);
  }

 private:
  pdeode::ParameterSchema schema_;
};

}  // namespace

PDEODE_REGISTER_PLUGIN(LagPlugin, "example_lag", "1.0.0")
