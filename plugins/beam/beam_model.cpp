#include "plugins/beam/beam_model.h"

#include <Eigen/SparseCore>
#include <boost/math/quadrature/gauss.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "pdeode/core/error.h"

namespace pdeode::plugins::beam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kKrylovRadius = 1.5;     // |κ| up to which the Krylov basis is used
constexpr double kMinPinnedDamping = 1e-3;  // the rigid rotation's 0 and −d stay apart
// The rotation's eigenvalues 0 and −d are computed to about ε ‖A_h‖ / |d|, ‖A_h‖ ≈ 16 EI (1 + β)
// (N/ℓ)⁴: the pinned beam needs ℓ⁴ |d| / (EI (1 + β)) at least this for plugin-check's N = 200 to
// see its eigenvalues converge (measured: 0.025 passes, 0.015 fails).
constexpr double kMinPinnedMargin = 0.02;

// ℓ⁴ |d| / (EI (1 + β)).
double PinnedMargin(const BeamConfig& c) {
  return std::pow(c.length, 4) * std::abs(c.damping) / (c.stiffness * (1.0 + c.kelvin_voigt));
}

// The four basis functions' derivative of `order` at ξ, for W'''' = κ⁴ W (see beam_model.h).
using Basis = Eigen::Matrix<Complex, 1, 4>;

// Krylov functions: K_j(ξ) = Σ_n Q^n ξ^{4n+j}/(4n+j)!, Q = κ⁴; K_j' = K_{j−1}, K_0' = Q K_3.
Basis KrylovBasis(Complex quartic, double xi, int order) {
  std::array<Complex, 4> k{};
  for (int j = 0; j < 4; ++j) {
    Complex term = std::pow(xi, j) / std::tgamma(j + 1.0);
    Complex sum = 0.0;
    for (int n = 0; n < 40 && term != 0.0; ++n) {
      sum += term;
      const double a = 4.0 * n + j;
      term *= quartic * std::pow(xi, 4) / ((a + 1.0) * (a + 2.0) * (a + 3.0) * (a + 4.0));
      if (std::abs(term) <= 1e-18 * std::abs(sum)) break;
    }
    k[static_cast<std::size_t>(j)] = sum;
  }
  Basis row;
  for (int j = 0; j < 4; ++j) {
    const int shifted = j - order;
    row(j) = shifted >= 0 ? k[static_cast<std::size_t>(shifted)] : quartic * k[static_cast<std::size_t>(shifted + 4)];
  }
  return row;
}

// e^{r(ξ − ξ_r)} for r = κ, −κ, iκ, −iκ (Re κ ≥ |Im κ|), ξ_r = 1 where Re r > 0: bounded by 1.
Basis ExponentialBasis(Complex kappa, double xi, int order) {
  const std::array<Complex, 4> roots{kappa, -kappa, Complex(0, 1) * kappa, Complex(0, -1) * kappa};
  Basis row;
  for (std::size_t j = 0; j < 4; ++j) {
    const Complex r = roots[j];
    const double anchor = r.real() > 0.0 ? 1.0 : 0.0;
    row(static_cast<Eigen::Index>(j)) = std::pow(r, order) * std::exp(r * (xi - anchor));
  }
  return row;
}

// The real basis e^{−κξ}, e^{κ(ξ−1)}, cos κξ, sin κξ of a mode κ > 0 (bounded by 1), derivative `order`.
Eigen::RowVector4d ModeBasis(double kappa, double xi, int order) {
  const double scale = std::pow(kappa, order);
  const double phase = order * 0.5 * kPi;
  return Eigen::RowVector4d(std::pow(-kappa, order) * std::exp(-kappa * xi), scale * std::exp(kappa * (xi - 1.0)),
                            scale * std::cos(kappa * xi + phase), scale * std::sin(kappa * xi + phase));
}

// The root conditions' derivative orders: clamped W = W' = 0, pinned W = W'' = 0.
std::array<int, 2> RootOrders(Root root) { return root == Root::kClamped ? std::array<int, 2>{0, 1} : std::array<int, 2>{0, 2}; }

}  // namespace

double FrequencyRoot(Root root, int j) {
  // Newton on bounded forms of the frequency equations, from their asymptotes:
  //   clamped: cos x + 1/cosh x = 0 from (j − ½)π;  pinned: sin x − cos x tanh x = 0 from (j + ¼)π.
  double x = root == Root::kClamped ? (j - 0.5) * kPi : (j + 0.25) * kPi;
  for (int iteration = 0; iteration < 50; ++iteration) {
    double f = 0.0, df = 0.0;
    if (root == Root::kClamped) {
      f = std::cos(x) + 1.0 / std::cosh(x);
      df = -std::sin(x) - std::tanh(x) / std::cosh(x);
    } else {
      const double t = std::tanh(x);
      f = std::sin(x) - std::cos(x) * t;
      df = std::cos(x) + std::sin(x) * t - std::cos(x) * (1.0 - t * t);
    }
    const double step = f / df;
    x -= step;
    if (std::abs(step) < 1e-15 * x) break;
  }
  return x;
}

BeamModel::BeamModel(BeamConfig config) : config_(config) {
  // The schema's ranges, again for a model built from a configuration directly.
  const BeamConfig& c = config_;
  PDEODE_THROW_UNLESS(std::isfinite(c.length) && c.length >= 1e-2 && c.length <= 1e2,
                      "beam: length must be in [0.01, 100] m, got {}", c.length);
  PDEODE_THROW_UNLESS(std::isfinite(c.stiffness) && c.stiffness >= 1e-3 && c.stiffness <= 1e3,
                      "beam: stiffness EI must be in [1e-3, 1e3], got {}", c.stiffness);
  PDEODE_THROW_UNLESS(std::isfinite(c.kelvin_voigt) && c.kelvin_voigt >= 1e-6 && c.kelvin_voigt <= 1.0,
                      "beam: kelvin_voigt beta must be in [1e-6, 1], got {} (beta -> 0 leaves a d < 0 beam with every "
                      "mode growing, and the spectrum's list right of -1/(2 beta) without end)", c.kelvin_voigt);
  PDEODE_THROW_UNLESS(std::isfinite(c.damping) && std::abs(c.damping) <= 20.0, "beam: damping d must be in [-20, 20], got {}",
                      c.damping);
  PDEODE_THROW_UNLESS(std::isfinite(c.sensor_position) && c.sensor_position > 0.0 && c.sensor_position <= 1.0,
                      "beam: sensor_position must be in (0, 1], got {}", c.sensor_position);
  PDEODE_THROW_UNLESS(c.root != Root::kPinned || PinnedMargin(c) >= kMinPinnedMargin,
                      "beam: a pinned beam needs length^4 |damping| / (stiffness (1 + kelvin_voigt)) >= {:g}, got {:.3g}",
                      kMinPinnedMargin, PinnedMargin(c));
  PDEODE_THROW_UNLESS(c.root != Root::kPinned || std::abs(c.damping) >= kMinPinnedDamping,
                      "beam: a pinned root needs |damping| >= {:g}, got {}: the rigid rotation w ~ x has the eigenvalues 0 "
                      "and -d, a Jordan block at d = 0 that no design can move into the ODE",
                      kMinPinnedDamping, c.damping);
  BuildSpectrum();
}

ModelInfo BeamModel::Info() const {
  const BeamConfig& c = config_;
  const double x0 = c.sensor_position * c.length;
  ModelInfo info;
  info.roles = {Role::kActuator, Role::kSensor};
  info.input_names = {fmt::format(c.load == Load::kForce ? "tip force at {:g}" : "tip moment at {:g}", c.length)};
  info.output_names = {fmt::format(c.output == Output::kDisplacement ? "w({:g})" : "w_t({:g})", x0)};
  info.stiffness = StiffnessClass::kParabolic;  // β > 0: an analytic semigroup
  info.default_resolution = 100;
  info.declared_order = 2.0;
  info.stable_part_abscissa = abscissa_;
  info.description = fmt::format(
      "Kelvin-Voigt beam w_tt + {:g} w_t + {:g} (w + {:g} w_t)_xxxx = 0 on (0, {:g}), {} at 0, free at {:g} with a tip {} "
      "u, output {}", c.damping, c.stiffness, c.kelvin_voigt, c.length, c.root == Root::kClamped ? "clamped" : "pinned",
      c.length, c.load == Load::kForce ? "force" : "moment", info.output_names.front());
  return info;
}

Eigen::MatrixXcd BeamModel::TransferFunction(Complex s) const {
  const BeamConfig& c = config_;
  const double l = c.length;
  const Complex p = c.stiffness * (1.0 + c.kelvin_voigt * s);
  const Complex quartic = -(s * s + c.damping * s) / p * std::pow(l, 4);  // κ⁴
  // The fourth root with arg in [−π/4, π/4]: Re κ ≥ |Im κ|.
  Complex kappa = std::pow(quartic, 0.25);
  for (int turn = 0; turn < 4 && !(kappa.real() >= std::abs(kappa.imag()) - 1e-15 * std::abs(kappa)); ++turn) {
    kappa *= Complex(0, 1);
  }
  const bool krylov = std::abs(kappa) <= kKrylovRadius;
  const auto basis = [&](double xi, int order) {
    return krylov ? KrylovBasis(quartic, xi, order) : ExponentialBasis(kappa, xi, order);
  };
  const double row_scale = std::max(1.0, std::abs(kappa));
  Eigen::Matrix4cd m;
  Eigen::Vector4cd rhs = Eigen::Vector4cd::Zero();
  const std::array<int, 2> root_orders = RootOrders(c.root);
  for (int i = 0; i < 2; ++i) m.row(i) = basis(0.0, root_orders[static_cast<std::size_t>(i)]) / std::pow(row_scale, root_orders[static_cast<std::size_t>(i)]);
  m.row(2) = basis(1.0, 2) / std::pow(row_scale, 2);
  m.row(3) = basis(1.0, 3) / std::pow(row_scale, 3);
  if (c.load == Load::kForce) {
    rhs(3) = -std::pow(l, 3) / p / std::pow(row_scale, 3);
  } else {
    rhs(2) = l * l / p / std::pow(row_scale, 2);
  }
  const Eigen::Vector4cd coefficients = m.fullPivLu().solve(rhs);
  Complex g;
  const double xi = c.sensor_position;
  if (std::abs(kappa) * xi <= kKrylovRadius) {
    // Near the root, W(ξ) = Σ_i W⁽ⁱ⁾(0) K_i(ξ) from its derivatives at 0, the root's two exactly 0:
    // a sum of the four basis functions there would cancel to O(ξ²) (ξ₀ = 1e-6 lost 5 digits).
    const Basis taylor = KrylovBasis(quartic, xi, 0);
    for (int i = 0; i < 4; ++i) {
      if (i == root_orders[0] || i == root_orders[1]) continue;
      g += taylor(i) * Complex(basis(0.0, i) * coefficients);
    }
  } else {
    g = Complex(basis(xi, 0) * coefficients);
  }
  if (c.output == Output::kVelocity) g *= s;
  return Eigen::MatrixXcd::Constant(1, 1, g);
}

BeamModel::ModeShape BeamModel::Shape(double kappa_l) const {
  const BeamConfig& c = config_;
  const double l = c.length;
  ModeShape shape;
  if (kappa_l == 0.0) {  // the pinned beam's rotation Y = √(3/ℓ³) x
    const double a = std::sqrt(3.0 / std::pow(l, 3));
    shape.at_sensor = a * c.sensor_position * l;
    shape.at_tip = a * l;
    shape.slope_at_tip = a;
    return shape;
  }
  const std::array<int, 2> root_orders = RootOrders(c.root);
  Eigen::Matrix4d m;
  for (int i = 0; i < 2; ++i) {
    const int order = root_orders[static_cast<std::size_t>(i)];
    m.row(i) = ModeBasis(kappa_l, 0.0, order) / std::pow(kappa_l, order);
  }
  m.row(2) = ModeBasis(kappa_l, 1.0, 2) / std::pow(kappa_l, 2);
  m.row(3) = ModeBasis(kappa_l, 1.0, 3) / std::pow(kappa_l, 3);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(m, Eigen::ComputeFullV);
  const Eigen::Vector4d coefficients = svd.matrixV().col(3);
  // ∫₀ℓ Y² dx = ℓ ∫₀¹ Y(ξ)² dξ, Gauss–Legendre on pieces shorter than a quarter wave.
  const int pieces = 4 + static_cast<int>(std::ceil(2.0 * kappa_l / kPi));
  double integral = 0.0;
  for (int piece = 0; piece < pieces; ++piece) {
    integral += boost::math::quadrature::gauss<double, 20>::integrate(
        [&](double xi) {
          const double y = ModeBasis(kappa_l, xi, 0).dot(coefficients);
          return y * y;
        },
        static_cast<double>(piece) / pieces, static_cast<double>(piece + 1) / pieces);
  }
  const double norm = 1.0 / std::sqrt(l * integral);
  shape.at_sensor = norm * ModeBasis(kappa_l, c.sensor_position, 0).dot(coefficients);
  shape.at_tip = norm * ModeBasis(kappa_l, 1.0, 0).dot(coefficients);
  shape.slope_at_tip = norm * ModeBasis(kappa_l, 1.0, 1).dot(coefficients) / l;
  return shape;
}

std::vector<Complex> BeamModel::KnownEigenvalues(int count) const {
  std::vector<Complex> result;
  for (const auto& lambda : known_) {
    if (static_cast<int>(result.size()) >= count) break;
    result.push_back(lambda);
  }
  return result;
}

// Both roots of s² + (d + β EI κ⁴) s + EI κ⁴ = 0 per mode, until every further root lies left of
// −1/(2β) (the underdamped pairs' real parts and the far roots decrease with κ, the near real
// roots tend to −1/β).
void BeamModel::BuildSpectrum() {
  const BeamConfig& c = config_;
  const double cut = -0.5 / c.kelvin_voigt;
  std::vector<Complex> all;
  // The stable part's abscissa: the largest stable real part, also of the roots left of the cut
  // (with d > 1/β the first mode's slow root lies in (−1/β, −1/(2β))), and −1/β itself.
  abscissa_ = -1.0 / c.kelvin_voigt;
  const int first = c.root == Root::kPinned ? 0 : 1;  // j = 0: the pinned beam's rigid rotation
  for (int j = first; j <= 100000; ++j) {
    const double kappa_l = j == 0 ? 0.0 : FrequencyRoot(c.root, j);
    const double stiffness = c.stiffness * std::pow(kappa_l / c.length, 4);
    const double b = c.damping + c.kelvin_voigt * stiffness;
    const double discriminant = b * b - 4.0 * stiffness;
    std::vector<Complex> roots;
    if (discriminant < 0.0) {
      roots = {Complex(-0.5 * b, 0.5 * std::sqrt(-discriminant)), Complex(-0.5 * b, -0.5 * std::sqrt(-discriminant))};
    } else {
      const double root = std::sqrt(discriminant);
      // The small root without cancellation: EI κ⁴ / (far root).
      const double far = -0.5 * (b + (b >= 0.0 ? root : -root));
      roots = {Complex(far, 0.0), Complex(stiffness / far + 0.0, 0.0)};  // + 0: the rotation's 0, not -0
    }
    bool any_right = false;
    for (const Complex lambda : roots) {
      if (lambda.real() < 0.0) abscissa_ = std::max(abscissa_, lambda.real());
      if (!(lambda.real() > cut)) continue;
      all.push_back(lambda);
      any_right = true;
      if (lambda.real() >= 0.0 && lambda.imag() >= 0.0) {
        const ModeShape shape = Shape(kappa_l);
        const double drive = c.load == Load::kForce ? shape.at_tip : shape.slope_at_tip;
        const Complex input = drive / (2.0 * lambda + b);
        const Complex output = shape.at_sensor * (c.output == Output::kVelocity ? lambda : 1.0);
        UnstableMode mode;
        mode.eigenvalue = lambda.real();
        mode.frequency = lambda.imag();
        mode.output_coupling = Eigen::VectorXd::Constant(1, output.real());
        mode.input_coupling = Eigen::RowVectorXd::Constant(1, input.real());
        if (mode.pair()) {
          mode.output_coupling_imag = Eigen::VectorXd::Constant(1, output.imag());
          mode.input_coupling_imag = Eigen::RowVectorXd::Constant(1, input.imag());
        }
        mode.description = j == 0 ? std::string("the rigid rotation of the pinned beam")
                                  : fmt::format("mode {} of the beam (kappa l = {:.6f})", j, kappa_l);
        unstable_.push_back(mode);
        PDEODE_THROW_UNLESS(unstable_.size() <= 8, "beam: more than 8 unstable modes (damping d = {:g}, kelvin_voigt {:g}); "
                            "at most 8 are supported", c.damping, c.kelvin_voigt);
      }
    }
    if (j > 0 && !any_right && b > 0.0 && discriminant >= 0.0) break;  // overdamped from here on
  }
  std::sort(all.begin(), all.end(), [](Complex x, Complex y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  known_ = all;
}

DiscreteSystem BeamModel::Discretize(int resolution) const {
  PDEODE_THROW_UNLESS(resolution >= 4 && resolution <= 2'000'000,
                      "beam: resolution N = {} is out of range; expected 4 <= N <= 2e6", resolution);
  const BeamConfig& c = config_;
  const int n = resolution;
  const double h = c.length / n;
  const double h4 = std::pow(h, 4);
  // D4 on m_1 … m_N (index j − 1), with the ghosts eliminated (rows 1, N − 1, N special).
  std::vector<Eigen::Triplet<double>> d4;
  const auto add = [&](int row, int col, double value) {
    if (col >= 1 && col <= n) d4.emplace_back(row - 1, col - 1, value / h4);
  };
  for (int j = 1; j <= n; ++j) {
    if (j == n) {  // half cell: 2 (m_{N−2} − 2 m_{N−1} + m_N)/h⁴ (the load's ghost terms go to B)
      add(j, j - 2, 2.0), add(j, j - 1, -4.0), add(j, j, 2.0);
    } else if (j == n - 1) {  // m_{N+1} = 2 m_N − m_{N−1} (+ h² m_xx(ℓ))
      add(j, j - 2, 1.0), add(j, j - 1, -4.0), add(j, j, 5.0), add(j, j + 1, -2.0);
    } else if (j == 1) {  // m_0 = 0; m_{−1} = m_1 (clamped) or −m_1 (pinned)
      add(j, j, c.root == Root::kClamped ? 7.0 : 5.0), add(j, j + 1, -4.0), add(j, j + 2, 1.0);
    } else {
      add(j, j - 2, 1.0), add(j, j - 1, -4.0), add(j, j, 6.0), add(j, j + 1, -4.0), add(j, j + 2, 1.0);
    }
  }
  const double ei = c.stiffness, beta = c.kelvin_voigt;
  std::vector<Eigen::Triplet<double>> a, gram;
  for (int j = 0; j < n; ++j) a.emplace_back(j, n + j, 1.0);  // w' = v
  for (const auto& entry : d4) {
    a.emplace_back(n + entry.row(), entry.col(), -ei * entry.value());            // −EI D4 w
    a.emplace_back(n + entry.row(), n + entry.col(), -ei * beta * entry.value());  // −EI β D4 v
  }
  for (int j = 0; j < n; ++j) a.emplace_back(n + j, n + j, -c.damping);
  // Gram: blockdiag(EI W D4 (+ W where D4 has a kernel), W).
  const auto weight = [&](int index) { return index == n - 1 ? 0.5 * h : h; };
  for (const auto& entry : d4) gram.emplace_back(entry.row(), entry.col(), ei * weight(static_cast<int>(entry.row())) * entry.value());
  for (int j = 0; j < n; ++j) {
    if (c.root == Root::kPinned) gram.emplace_back(j, j, weight(j));
    gram.emplace_back(n + j, n + j, weight(j));
  }
  DiscreteSystem system;
  system.A.resize(2 * n, 2 * n);
  system.A.setFromTriplets(a.begin(), a.end());
  system.B.resize(2 * n, 1);
  if (c.load == Load::kForce) {
    system.B.insert(2 * n - 1, 0) = 2.0 / h;  // the tip force on the half cell h/2
  } else {
    system.B.insert(2 * n - 2, 0) = -1.0 / (h * h);  // the moment's ghost m_{N+1}, m_{N+2} terms
    system.B.insert(2 * n - 1, 0) = 2.0 / (h * h);
  }
  // The output at x₀ = ξ₀ ℓ, quadratic through the nodes k − 1, k, k + 1 nearest to it (node 0 is
  // w = 0, not a state): exact for the clamped root's w ≈ c x², where a linear one is off by h/x₀.
  system.C.resize(1, 2 * n);
  const int offset = c.output == Output::kDisplacement ? 0 : n;
  const double at = c.sensor_position * n;
  const int k = std::clamp(static_cast<int>(std::lround(at)), 1, n - 1);
  const double t = at - k;
  const double weights[3] = {0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0)};
  for (int i = 0; i < 3; ++i) {
    const int node = k - 1 + i;
    if (node >= 1 && weights[i] != 0.0) system.C.insert(0, offset + node - 1) = weights[i];
  }
  system.D.resize(1, 1);
  system.gram.resize(2 * n, 2 * n);
  system.gram.setFromTriplets(gram.begin(), gram.end());
  Eigen::VectorXd nodes(n + 1);
  for (int j = 0; j <= n; ++j) nodes(j) = j * h;
  system.nodes = nodes;
  for (const char* name : {"displacement", "velocity"}) {
    ProfileMap profile;
    profile.name = name;
    profile.map.resize(n + 1, 2 * n);
    const int first = std::string(name) == "displacement" ? 0 : n;
    for (int j = 1; j <= n; ++j) profile.map.insert(j, first + j - 1) = 1.0;
    system.profiles.push_back(std::move(profile));
  }
  return system;
}

BeamConfig BeamConfig::FromParameters(const ParameterSet& parameters) {
  BeamConfig config;
  config.length = parameters.GetReal("length");
  config.stiffness = parameters.GetReal("stiffness");
  config.kelvin_voigt = parameters.GetReal("kelvin_voigt");
  config.damping = parameters.GetReal("damping");
  config.root = parameters.GetString("root") == "pinned" ? Root::kPinned : Root::kClamped;
  config.load = parameters.GetString("input") == "moment" ? Load::kMoment : Load::kForce;
  config.output = parameters.GetString("output") == "velocity" ? Output::kVelocity : Output::kDisplacement;
  config.sensor_position = parameters.GetReal("sensor_position");
  PDEODE_THROW_UNLESS(config.root != Root::kPinned || std::abs(config.damping) >= kMinPinnedDamping,
                      "{}: a pinned beam needs |damping| >= {:g}, got {} (its rigid rotation has the eigenvalues 0 and "
                      "-d, a Jordan block at d = 0)", parameters.Key("damping"), kMinPinnedDamping, config.damping);
  PDEODE_THROW_UNLESS(config.root != Root::kPinned || PinnedMargin(config) >= kMinPinnedMargin,
                      "{}: a pinned beam needs length^4 |damping| / (stiffness (1 + kelvin_voigt)) >= {:g}, got {:.3g}: "
                      "its rigid rotation's eigenvalues 0 and -d are computed only to about eps ||A_h|| / |d|, and "
                      "||A_h|| grows like stiffness (N / length)^4; lengthen the beam, soften it or raise |damping|",
                      parameters.Key("damping"), kMinPinnedMargin, PinnedMargin(config));
  return config;
}

const ParameterSchema& BeamSchema() {
  static const ParameterSchema schema = [] {
    // Ranges where the exact view and the h⁻⁴ discrete view stay within double precision at the
    // resolutions plugin-check uses (a beam of 1e-6 m has ‖A_h‖ ≈ 1e40; d = −100 makes eigenvector
    // couplings that stop converging at their rounding, 1e-6).
    ParameterSchema s;
    s.AddReal("length", 1.0, "m", "beam length l", Range::Between(1e-2, 1e2));
    s.AddReal("stiffness", 1.0, "N m^2", "bending stiffness EI per unit mass", Range::Between(1e-3, 1e3));
    s.AddReal("kelvin_voigt", 0.01, "s", "beta in EI (w + beta w_t)_xxxx", Range::Between(1e-6, 1.0));
    s.AddReal("damping", 0.1, "1/s", "d in w_tt + d w_t: either sign (d < 0: flutter); |d| >= 1e-3 when pinned",
              Range::Between(-20.0, 20.0));
    s.AddChoice("root", "clamped", {"clamped", "pinned"},
                "the end x = 0: clamped (w = w_x = 0) or pinned (w = 0, zero moment; a rigid rotation at eigenvalue 0)");
    s.AddChoice("input", "force", {"force", "moment"}, "the load u at the free tip: a shear force or a bending moment");
    s.AddChoice("output", "displacement", {"displacement", "velocity"}, "w or w_t at the sensor");
    s.AddReal("sensor_position", 1.0, "1", "the sensor at x = sensor_position * l (1: the tip)", Range::AboveUpTo(0.0, 1.0));
    return s;
  }();
  return schema;
}

}  // namespace pdeode::plugins::beam
