#include "plugins/transport/transport_model.h"

#include <fmt/format.h>

#include <cmath>

#include "pdeode/core/error.h"

namespace pdeode::plugins::transport {
namespace {

using Triplet = Eigen::Triplet<double>;

const char* SchemeName(Scheme scheme) {
  return scheme == Scheme::kUpwind2 ? "upwind2" : "upwind1";
}

}  // namespace

const ParameterSchema& TransportSchema() {
  static const ParameterSchema schema = [] {
    ParameterSchema s;
    s.AddReal("length", 1.0, "m", "length ℓ of the line (0, ℓ); the ODE sits at x = 0", Range::Above(0.0));
    s.AddReal("speed", 1.0, "m/s", "transport speed c, toward x = 0 (delay ℓ/c)", Range::Above(0.0));
    s.AddReal("reaction", 0.0, "1/s",
              "reaction r in z_t = c z_x + r z (any sign, |r ℓ/c| <= 700; the spectrum stays empty, "
              "G gains e^{rℓ/c})");
    s.AddChoice("scheme", "upwind2", {"upwind2", "upwind1"},
                "method of lines: second-order upwind (default) or first-order upwind (whose loop the "
                "characteristic integrator steps exactly along the characteristics)");
    return s;
  }();
  return schema;
}

TransportConfig ConfigFromParameters(const ParameterSet& parameters) {
  TransportConfig config;
  config.length = parameters.GetReal("length");
  config.speed = parameters.GetReal("speed");
  config.reaction = parameters.GetReal("reaction");
  const std::string& scheme = parameters.GetString("scheme");
  if (scheme == "upwind2") {
    config.scheme = Scheme::kUpwind2;
  } else if (scheme == "upwind1") {
    config.scheme = Scheme::kUpwind1;
  } else {
    throw InputError(fmt::format(
        "transport: parameter 'scheme' = '{}' is not supported; expected upwind2|upwind1",
        scheme));
  }
  return config;
}

TransportModel::TransportModel(const TransportConfig& config) : config_(config) {
  PDEODE_THROW_UNLESS(std::isfinite(config.length) && config.length > 0.0,
                      "transport: parameter 'length' = {:g} is invalid; expected a length > 0",
                      config.length);
  PDEODE_THROW_UNLESS(std::isfinite(config.speed) && config.speed > 0.0,
                      "transport: parameter 'speed' = {:g} is invalid; expected c > 0 (the "
                      "signal travels from the input at x = ℓ toward x = 0)",
                      config.speed);
  PDEODE_THROW_UNLESS(std::isfinite(config.reaction),
                      "transport: parameter 'reaction' = {:g} is invalid; expected a finite "
                      "real number",
                      config.reaction);
  // G(s) = e^{-(s - r) ℓ/c}: its gain e^{rℓ/c} is a double only for |r ℓ/c| below about 709.
  const double exponent = config.reaction * config.length / config.speed;
  PDEODE_THROW_UNLESS(std::abs(exponent) <= 700.0,
                      "transport: parameter 'reaction' = {:g} gives the line the gain e^(r length/speed) = "
                      "e^{:.4g}, beyond double precision (|r length/speed| <= 700)",
                      config.reaction, exponent);
}

ModelInfo TransportModel::Info() const {
  ModelInfo info;
  info.roles = {Role::kActuator, Role::kSensor};
  info.input_names = {fmt::format("z({:g})", config_.length)};
  info.output_names = {"z(0)"};
  info.stiffness = StiffnessClass::kHyperbolic;
  info.default_resolution = 200;
  info.declared_order = config_.scheme == Scheme::kUpwind2 ? 2.0 : 1.0;
  // σ(A) = ∅ and the semigroup is nilpotent (T(t) = 0 for t ≥ ℓ/c) whatever r is, so every real
  // number bounds σ(A) from the right. −∞ is not usable (the design contour needs a finite
  // distance to the stable part), so we report the conventional finite margin −c/ℓ (one over
  // the transit time); σ(A_h) ⊂ {Re ≤ r − 3c/(4h)} stays left of it for h < 3ℓ/(4(1 + rℓ/c)).
  info.stable_part_abscissa = -config_.speed / config_.length;
  info.input_admissible = true;  // Dirichlet inflow is admissible for transport
  info.description = fmt::format(
      "transport z_t = {:g} z_x + {:g} z on (0, {:g}), inflow z({:g}) = u, output z(0); "
      "G(s) = exp(-(s - r) l / c), empty spectrum (nilpotent semigroup); {} method of lines",
      config_.speed, config_.reaction, config_.length, config_.length,
      SchemeName(config_.scheme));
  return info;
}

Eigen::MatrixXcd TransportModel::TransferFunction(Complex s) const {
  // ẑ(x) = û e^{(s − r)(x − ℓ)/c} solves s ẑ = c ẑ_x + r ẑ with ẑ(ℓ) = û; y = ẑ(0).
  Eigen::MatrixXcd g(1, 1);
  g(0, 0) = std::exp(-(s - config_.reaction) * config_.length / config_.speed);
  return g;
}

std::vector<Complex> TransportModel::KnownEigenvalues(int /*count*/) const {
  return {};  // the point spectrum is empty: (sI − A)^{-1} is entire (a Volterra operator)
}

std::vector<UnstableMode> TransportModel::UnstableModes() const { return {}; }

DiscreteSystem TransportModel::Discretize(int resolution) const {
  PDEODE_THROW_UNLESS(resolution >= 2,
                      "transport: resolution {} is too small; expected N >= 2 intervals",
                      resolution);
  const int n = resolution;  // states z_0..z_{N−1}; node N is the input
  const double h = config_.length / n;
  const double c = config_.speed;
  const double r = config_.reaction;

  std::vector<Triplet> a_entries;
  std::vector<Triplet> b_entries;
  // Adds coefficient `value` of z at `node` to row `row`: the inflow node N is the input u.
  auto add = [&](int row, int node, double value) {
    if (node < n) {
      a_entries.emplace_back(row, node, value);
    } else {
      b_entries.emplace_back(row, 0, value);
    }
  };

  for (int j = 0; j < n; ++j) {
    add(j, j, r);  // reaction r z_j
    if (config_.scheme == Scheme::kUpwind1) {
      // c z_x ≈ c (z_{j+1} − z_j)/h
      add(j, j, -c / h);
      add(j, j + 1, c / h);
    } else if (j <= n - 2) {
      // c z_x ≈ c (−3 z_j + 4 z_{j+1} − z_{j+2})/(2h): second order, upwind side x + h
      add(j, j, -3.0 * c / (2.0 * h));
      add(j, j + 1, 4.0 * c / (2.0 * h));
      add(j, j + 2, -c / (2.0 * h));
    } else {
      // last node next to the inflow: central c (z_N − z_{N−2})/(2h), z_N = u
      add(j, j - 1, -c / (2.0 * h));
      add(j, j + 1, c / (2.0 * h));
    }
  }

  DiscreteSystem system;
  system.A.resize(n, n);
  system.A.setFromTriplets(a_entries.begin(), a_entries.end());
  system.B.resize(n, 1);
  system.B.setFromTriplets(b_entries.begin(), b_entries.end());
  system.C.resize(1, n);
  system.C.insert(0, 0) = 1.0;  // y = z_0
  system.C.makeCompressed();
  system.D.resize(1, 1);

  system.nodes = Eigen::VectorXd::LinSpaced(n + 1, 0.0, config_.length);

  std::vector<Triplet> gram_entries;
  for (int j = 0; j < n; ++j) gram_entries.emplace_back(j, j, j == 0 ? h / 2.0 : h);
  system.gram.resize(n, n);
  system.gram.setFromTriplets(gram_entries.begin(), gram_entries.end());

  ProfileMap profile;
  profile.name = "z";
  profile.map.resize(n + 1, n);  // row N, the inflow z(ℓ) = u, is the input's
  std::vector<Triplet> profile_entries;
  for (int j = 0; j < n; ++j) profile_entries.emplace_back(j, j, 1.0);
  profile.map.setFromTriplets(profile_entries.begin(), profile_entries.end());
  profile.input_map.resize(n + 1, 1);
  profile.input_map.insert(n, 0) = 1.0;
  profile.input_map.makeCompressed();
  system.profiles.push_back(std::move(profile));
  return system;
}

}  // namespace pdeode::plugins::transport
