#include "plugins/diffusion/diffusion_model.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "pdeode/core/error.h"

namespace pdeode::plugins::diffusion {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Shooting grid: level L has kBaseCells · 2^L cells over [0, ℓ]; three consecutive levels are
// combined by Richardson extrapolation, starting no coarser than kMinStartLevel.
constexpr int kBaseCells = 32;
constexpr int kLevels = 8;
constexpr int kMinStartLevel = 3;
// The start level is the first with |μ| h ≤ kMuStep (h the cell width).
constexpr double kMuStep = 0.25;

// The fundamental solutions of w'' = m w (′ = d/dξ), m = μ²:
//   c(ξ) = cosh(μξ), s(ξ) = sinh(μξ)/μ,   c' = m s, s' = c.
// Both are entire in m, so the branch of μ does not matter; with Re μ ≥ 0 (principal root) every
// value is multiplied by e^{−μ·scale} so that nothing overflows for large |μ| (ratios are unchanged).
struct Fundamental {
  Complex c;
  Complex s;
};

Fundamental EvaluateFundamental(Complex m, Complex mu, double xi, double scale) {
  Fundamental f;
  if (std::abs(mu) * xi <= 1.0) {
    // Taylor series in z = m ξ²: c = Σ z^k/(2k)!, s = ξ Σ z^k/(2k+1)!. |z| ≤ 1, so 16 terms reach
    // 1/33! ≈ 1e-37.
    const Complex z = m * xi * xi;
    Complex power(1.0, 0.0);  // z^k
    double inv_even = 1.0;    // 1/(2k)!
    double inv_odd = 1.0;     // 1/(2k+1)!
    Complex c_sum(0.0), s_sum(0.0);
    for (int k = 0; k < 16; ++k) {
      if (k > 0) {
        inv_even = inv_odd / (2.0 * k);
        inv_odd = inv_even / (2.0 * k + 1.0);
        power *= z;
      }
      c_sum += power * inv_even;
      s_sum += power * inv_odd;
    }
    const Complex scaling = scale > 0.0 ? std::exp(-mu * scale) : Complex(1.0);
    f.c = c_sum * scaling;
    f.s = xi * s_sum * scaling;
  } else {
    const Complex grow = std::exp(mu * (xi - scale));
    const Complex decay = std::exp(-mu * (xi + scale));
    f.c = 0.5 * (grow + decay);
    f.s = (grow - decay) / (2.0 * mu);
  }
  return f;
}

const char* ToText(BoundaryType type) {
  switch (type) {
    case BoundaryType::kDirichlet: return "dirichlet";
    case BoundaryType::kNeumann: return "neumann";
    case BoundaryType::kRobin: return "robin";
  }
  return "?";
}

// The kind of condition at one end of the grid, for the discretization.
enum class EndKind { kDirichlet, kNeumann, kRobin, kValueInput, kFluxInput };

// Composite Simpson rule on uniformly spaced samples (an even number of intervals).
double Simpson(const std::vector<double>& f, double h) {
  const int n = static_cast<int>(f.size()) - 1;
  PDEODE_DEMAND(n >= 2 && n % 2 == 0);
  double sum = f.front() + f.back();
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f[i];
  return sum * h / 3.0;
}

// Bisection for a sign change of f on [lo, hi] (f(lo), f(hi) of opposite sign).
template <typename F>
double Bisect(F&& f, double lo, double hi) {
  double f_lo = f(lo);
  for (int iteration = 0; iteration < 200 && hi - lo > 4e-16 * std::max(1.0, std::abs(hi));
       ++iteration) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

std::string Coordinate(double x) { return fmt::format("{:g}", x); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Schema and configuration
// ---------------------------------------------------------------------------------------------

const ParameterSchema& DiffusionSchema() {
  static const ParameterSchema schema = [] {
    ParameterSchema s;
    s.AddReal("length", 1.0, "m", "rod length ℓ; the domain is (0, ℓ)", Range::Above(0.0));
    s.AddExpression("a", "1", "m^2/s",
                    "diffusivity a(x) in z_t = (a z_x)_x + r z; must be > 0 on [0, ℓ]");
    s.AddExpression("r", "0", "1/s", "reaction coefficient r(x) in z_t = (a z_x)_x + r z");
    s.AddChoice("input_end", "right", {"left", "right"},
                "the end where the input u acts (right: x = ℓ, left: x = 0)");
    s.AddChoice("input_type", "flux", {"value", "flux"},
                "value: z = u at the input end (Dirichlet); flux: z_x = u there (the plain "
                "x-derivative, also at x = 0)");
    s.AddChoice("free_end_bc", "neumann", {"dirichlet", "neumann", "robin"},
                "homogeneous condition at the other end: z = 0, z_x = 0, or ∂z/∂n + α z = 0");
    s.AddReal("robin_coefficient", 0.0, "1/m",
              "α in ∂z/∂n + α z = 0 with n the outward normal (z_x(ℓ) + α z(ℓ) = 0 on the right, "
              "−z_x(0) + α z(0) = 0 on the left; α > 0 is a loss); only with free_end_bc: robin");
    s.AddChoice("output_type", "value", {"value", "flux"},
                "y = z(x_o) (value) or y = z_x(x_o) (flux)");
    s.AddChoice("output_location", "free_end", {"free_end", "input_end", "point"},
                "where the output is taken: the free end, the input end or output_point");
    s.AddReal("output_point", 0.0, "m",
              "x_o in [0, ℓ] of the output; required with output_location: point, else unused");
    return s;
  }();
  return schema;
}

DiffusionConfig DiffusionConfig::FromParameters(const ParameterSet& parameters) {
  DiffusionConfig config;
  config.key_path = parameters.Key("");
  config.key_path.pop_back();  // Key("") ends in '.'
  config.length = parameters.GetReal("length");
  config.a = parameters.GetString("a");
  config.r = parameters.GetString("r");
  config.input_end = parameters.GetString("input_end") == "left" ? End::kLeft : End::kRight;
  config.input_type =
      parameters.GetString("input_type") == "value" ? InputType::kValue : InputType::kFlux;
  const std::string& bc = parameters.GetString("free_end_bc");
  config.free_end_bc = bc == "dirichlet" ? BoundaryType::kDirichlet
                       : bc == "robin"   ? BoundaryType::kRobin
                                         : BoundaryType::kNeumann;
  config.robin_coefficient = parameters.GetReal("robin_coefficient");
  config.output_type =
      parameters.GetString("output_type") == "flux" ? OutputType::kFlux : OutputType::kValue;
  const std::string& location = parameters.GetString("output_location");
  config.output_location = location == "point"       ? OutputLocation::kPoint
                           : location == "input_end" ? OutputLocation::kInputEnd
                                                     : OutputLocation::kFreeEnd;
  config.output_point = parameters.GetReal("output_point");

  PDEODE_THROW_UNLESS(
      !parameters.IsSet("robin_coefficient") || config.free_end_bc == BoundaryType::kRobin,
      "diffusion: {} is set but free_end_bc is '{}'; it is used only with free_end_bc: robin",
      parameters.Key("robin_coefficient"), bc);
  PDEODE_THROW_UNLESS(
      !parameters.IsSet("output_point") || config.output_location == OutputLocation::kPoint,
      "diffusion: {} is set but output_location is '{}'; it is used only with output_location: point",
      parameters.Key("output_point"), location);
  PDEODE_THROW_UNLESS(
      parameters.IsSet("output_point") || config.output_location != OutputLocation::kPoint,
      "diffusion: {} is 'point' but output_point is not given; expected a coordinate in [0, length]",
      parameters.Key("output_location"));
  return config;
}

// ---------------------------------------------------------------------------------------------
// Construction
// ---------------------------------------------------------------------------------------------

DiffusionModel::DiffusionModel(DiffusionConfig config, std::shared_ptr<spdlog::logger> logger)
    : config_(std::move(config)),
      logger_(std::move(logger)),
      a_expr_(config_.a, "x", config_.key_path + ".a (plugin 'diffusion')"),
      r_expr_(config_.r, "x", config_.key_path + ".r (plugin 'diffusion')") {
  const double length = config_.length;
  PDEODE_THROW_UNLESS(std::isfinite(length) && length > 0.0,
                      "diffusion: {}.length = {:g}; expected a finite length > 0 (m)", config_.key_path,
                      length);
  PDEODE_THROW_UNLESS(std::isfinite(config_.robin_coefficient),
                      "diffusion: {}.robin_coefficient must be finite", config_.key_path);

  // a > 0 and r finite on a check grid (nodes and midpoints of 1024 cells); the discretization
  // and the shooting grid check their own points again.
  constexpr int kCheckCells = 1024;
  for (int i = 0; i <= 2 * kCheckCells; ++i) {
    const double x = length * i / (2.0 * kCheckCells);
    const double a = A(x);
    PDEODE_THROW_UNLESS(a > 0.0,
                        "diffusion: {}.a = '{}' is {:g} at x = {:g}; the diffusivity "
                        "must be > 0 on [0, {:g}]",
                        config_.key_path, config_.a, a, x, length);
    PDEODE_THROW_UNLESS(a >= kMinParameterMagnitude && a <= kMaxParameterMagnitude,
                        "diffusion: {}.a = '{}' is {:g} at x = {:g}, outside the magnitudes pdeode computes "
                        "with, {:g} to {:g} (rescale the units of length or time)",
                        config_.key_path, config_.a, a, x, kMinParameterMagnitude, kMaxParameterMagnitude);
    const double r = R(x);  // throws InputError if not finite
    PDEODE_THROW_UNLESS(std::abs(r) <= kMaxParameterMagnitude,
                        "diffusion: {}.r = '{}' is {:g} at x = {:g}, beyond the magnitudes pdeode computes "
                        "with, {:g} (rescale the units of time)",
                        config_.key_path, config_.r, r, x, kMaxParameterMagnitude);
    if (a_expr_.IsConstant() && r_expr_.IsConstant()) break;
  }
  constant_coefficients_ = a_expr_.IsConstant() && r_expr_.IsConstant();
  a0_ = A(0.0);
  r0_ = R(0.0);

  // The output point in ξ, the distance from the free end.
  double x_out = 0.0;
  const double x_free = config_.input_end == End::kRight ? 0.0 : length;
  const double x_input = length - x_free;
  switch (config_.output_location) {
    case OutputLocation::kFreeEnd: x_out = x_free; break;
    case OutputLocation::kInputEnd: x_out = x_input; break;
    case OutputLocation::kPoint:
      PDEODE_THROW_UNLESS(config_.output_point >= 0.0 && config_.output_point <= length,
                          "diffusion: {}.output_point = {:g} is outside the rod; "
                          "expected a value in [0, {:g}]",
                          config_.key_path, config_.output_point, length);
      x_out = config_.output_point;
      break;
  }
  xi_out_ = config_.input_end == End::kRight ? x_out : length - x_out;
  if (xi_out_ < 1e-12 * length) xi_out_ = 0.0;
  if (xi_out_ > (1.0 - 1e-12) * length) xi_out_ = length;
  if (xi_out_ == 0.0) {
    PDEODE_THROW_UNLESS(
        !(config_.output_type == OutputType::kValue &&
          config_.free_end_bc == BoundaryType::kDirichlet),
        "diffusion: the output z({}) at the Dirichlet free end is identically zero; choose "
        "output_type: flux or another output_location",
        Coordinate(x_out));
    PDEODE_THROW_UNLESS(
        !(config_.output_type == OutputType::kFlux &&
          config_.free_end_bc == BoundaryType::kNeumann),
        "diffusion: the output z_x({}) at the Neumann free end is identically zero; choose "
        "output_type: value or another output_location",
        Coordinate(x_out));
  }

  BuildShootingGrid();

  // The eigenvalues with Re ≥ 0 and the first one after them (for Info and UnstableModes).
  const double tolerance = 1e-9 * std::abs(a0_) / (length * length);
  for (int count = 4; count <= 256; count *= 2) {
    leading_eigenvalues_.clear();
    for (Complex lambda : KnownEigenvalues(count)) leading_eigenvalues_.push_back(lambda.real());
    if (leading_eigenvalues_.empty() || leading_eigenvalues_.back() < -tolerance) break;
  }
  if (logger_) {
    logger_->debug("diffusion: {} coefficients, {} eigenvalues cached, leading {:g}",
                   constant_coefficients_ ? "constant" : "variable", leading_eigenvalues_.size(),
                   leading_eigenvalues_.empty() ? 0.0 : leading_eigenvalues_.front());
  }
}

double DiffusionModel::A(double x) const {
  std::lock_guard<std::mutex> lock(expression_mutex_);
  return a_expr_(x);
}

double DiffusionModel::R(double x) const {
  std::lock_guard<std::mutex> lock(expression_mutex_);
  return r_expr_(x);
}

double DiffusionModel::XiToX(double xi) const {
  return config_.input_end == End::kRight ? xi : config_.length - xi;
}

// w(0) and w_ξ(0) of the free-end solution. The outward normal at the free end points towards
// decreasing ξ, so ∂z/∂n + α z = 0 reads −w_ξ(0) + α w(0) = 0 at either end.
double DiffusionModel::FreeW0() const {
  return config_.free_end_bc == BoundaryType::kDirichlet ? 0.0 : 1.0;
}

double DiffusionModel::FreeW1() const {
  switch (config_.free_end_bc) {
    case BoundaryType::kDirichlet: return 1.0;
    case BoundaryType::kNeumann: return 0.0;
    case BoundaryType::kRobin: return config_.robin_coefficient;
  }
  return 0.0;
}

void DiffusionModel::BuildShootingGrid() {
  const double length = config_.length;
  std::vector<double> breaks = {0.0};
  if (xi_out_ > 0.0 && xi_out_ < length) breaks.push_back(xi_out_);
  breaks.push_back(length);
  legs_.clear();
  // The output breakpoint is the end of leg `output_leg_end_ − 1` (ξ_o = 0: before any leg).
  output_leg_end_ = xi_out_ == 0.0 ? 0 : 1;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double leg_length = breaks[i + 1] - breaks[i];
    const int cells =
        std::max(2, 2 * static_cast<int>(std::lround(kBaseCells * leg_length / (2.0 * length))));
    legs_.push_back({breaks[i], leg_length, cells});
  }
  shoot_a_.assign(kLevels, {});
  shoot_r_.assign(kLevels, {});
  a_min_ = std::numeric_limits<double>::infinity();
  r_abs_max_ = 0.0;
  for (int level = 0; level < kLevels; ++level) {
    for (const Leg& leg : legs_) {
      const int cells = leg.base_cells << level;
      const double h = leg.length / cells;
      for (int k = 0; k < cells; ++k) {
        const double x = XiToX(leg.start + (k + 0.5) * h);
        const double a = constant_coefficients_ ? a0_ : A(x);
        const double r = constant_coefficients_ ? r0_ : R(x);
        PDEODE_THROW_UNLESS(a > 0.0,
                            "diffusion: {}.a = '{}' is {:g} at x = {:g}; the "
                            "diffusivity must be > 0 on [0, {:g}]",
                            config_.key_path, config_.a, a, x, length);
        shoot_a_[level].push_back(a);
        shoot_r_[level].push_back(r);
        a_min_ = std::min(a_min_, a);
        r_abs_max_ = std::max(r_abs_max_, std::abs(r));
      }
    }
  }
  a_free_ = constant_coefficients_ ? a0_ : A(XiToX(0.0));
  a_input_ = constant_coefficients_ ? a0_ : A(XiToX(length));
  a_out_ = constant_coefficients_ ? a0_ : A(XiToX(xi_out_));
}

// ---------------------------------------------------------------------------------------------
// Exact view: closed forms
// ---------------------------------------------------------------------------------------------

// With ξ the distance from the free end and σ = +1 (input right, ξ = x) or −1 (input left,
// ξ = ℓ − x), the resolvent equation s ẑ = a ẑ'' + r ẑ with the free-end condition gives
// ẑ = κ w(ξ), w = w0 c + w1 s, m = (s − r)/a. The input fixes κ:
//   value: κ w(ℓ) = u,   flux: σ κ w_ξ(ℓ) = u;
// the output is κ w(ξ_o) (value) or σ κ w_ξ(ξ_o) (flux). Hence G = N/D with
//   N = w(ξ_o) or σ w_ξ(ξ_o),   D = w(ℓ) or σ w_ξ(ℓ).
Complex DiffusionModel::ClosedFormTransferFunction(Complex s) const {
  PDEODE_DEMAND(constant_coefficients_);
  const double length = config_.length;
  const Complex m = (s - r0_) / a0_;
  const Complex mu = std::sqrt(m);
  const double scale = std::abs(mu) * length > 1.0 ? length : 0.0;
  const Fundamental at_out = EvaluateFundamental(m, mu, xi_out_, scale);
  const Fundamental at_in = EvaluateFundamental(m, mu, length, scale);
  const double w0 = FreeW0(), w1 = FreeW1(), sigma = Sigma();
  auto w = [&](const Fundamental& f) { return w0 * f.c + w1 * f.s; };
  auto w_xi = [&](const Fundamental& f) { return w0 * m * f.s + w1 * f.c; };
  const Complex numerator =
      config_.output_type == OutputType::kValue ? w(at_out) : sigma * w_xi(at_out);
  const Complex denominator =
      config_.input_type == InputType::kValue ? w(at_in) : sigma * w_xi(at_in);
  return numerator / denominator;
}

Eigen::MatrixXcd DiffusionModel::TransferFunction(Complex s) const {
  Eigen::MatrixXcd g(1, 1);
  g(0, 0) = constant_coefficients_ ? ClosedFormTransferFunction(s) : ShootingTransferFunction(s);
  return g;
}

// ---------------------------------------------------------------------------------------------
// Exact view: shooting for variable coefficients
// ---------------------------------------------------------------------------------------------

int DiffusionModel::ShootingStartLevel(Complex s) const {
  const double mu_max = std::sqrt((std::abs(s) + r_abs_max_) / a_min_);
  for (int level = kMinStartLevel; level < kLevels - 2; ++level) {
    const double h = config_.length / (kBaseCells << level);
    if (mu_max * h <= kMuStep) return level;
  }
  return kLevels - 3;
}

// Integrates d/dξ (w, p) = (p/a, (s − r) w), p = a w_ξ, from the free end with the exponential
// midpoint rule: on each cell the coefficients are frozen at the midpoint and the 2×2 system is
// propagated exactly, exp(hΩ) = cosh(μh) I + (sinh(μh)/(μh)) hΩ since Ω² = μ² I, μ² = (s − r)/a.
// Returns the states at the nodes of `node_level` (a sub-grid of `level`).
std::vector<DiffusionModel::ShotNode> DiffusionModel::Shoot(Complex s, int level,
                                                            int node_level) const {
  const int stride = 1 << (level - node_level);
  std::vector<ShotNode> nodes;
  ShotNode state{Complex(FreeW0()), Complex(a_free_ * FreeW1()), Complex(0.0)};
  nodes.push_back(state);
  const std::vector<double>& a_cells = shoot_a_[level];
  const std::vector<double>& r_cells = shoot_r_[level];
  std::size_t cell = 0;
  for (const Leg& leg : legs_) {
    const int cells = leg.base_cells << level;
    const double h = leg.length / cells;
    for (int k = 0; k < cells; ++k, ++cell) {
      const double a = a_cells[cell];
      const Complex m = (s - r_cells[cell]) / a;
      const Complex mu = std::sqrt(m);
      const bool scaled = std::abs(mu.real()) * h > 1.0;
      const Fundamental f = EvaluateFundamental(m, mu, h, scaled ? h : 0.0);
      const Complex w = f.c * state.w + f.s / a * state.p;
      const Complex p = a * m * f.s * state.w + f.c * state.p;
      state.w = w;
      state.p = p;
      if (scaled) state.log_scale += mu * h;
      const double size = std::abs(state.w) + std::abs(state.p);
      if (size > 1e100 || (size < 1e-100 && size > 0.0)) {
        state.w /= size;
        state.p /= size;
        state.log_scale += std::log(size);
      }
      if ((k + 1) % stride == 0) nodes.push_back(state);
    }
  }
  return nodes;
}

// The output trace N and the input trace D of one shot, both multiplied by exp(−reference) so
// that the traces of different levels share one scale: N_L, D_L are then smooth in h² even
// next to an eigenvalue (where the quotient N_L/D_L is not: its pole moves with h).
std::pair<Complex, Complex> DiffusionModel::ShotTraces(const std::vector<ShotNode>& nodes,
                                                       Complex reference) const {
  std::size_t total_base = 0;
  for (const Leg& leg : legs_) total_base += leg.base_cells;
  const std::size_t cells_per_base = (nodes.size() - 1) / total_base;
  std::size_t out_index = 0;
  for (int i = 0; i < output_leg_end_; ++i) out_index += legs_[i].base_cells * cells_per_base;
  const ShotNode& out = nodes[out_index];
  const ShotNode& in = nodes.back();
  const double sigma = Sigma();
  const Complex numerator =
      config_.output_type == OutputType::kValue ? out.w : sigma * out.p / a_out_;
  const Complex denominator =
      config_.input_type == InputType::kValue ? in.w : sigma * in.p / a_input_;
  return {numerator * std::exp(out.log_scale - reference),
          denominator * std::exp(in.log_scale - reference)};
}

// The error of the exponential midpoint rule is a series in h² (the rule is symmetric), so each
// trace is T_L = T + c1 h_L² + c2 h_L⁴ + ...; two Richardson steps over the levels L, L+1, L+2
// give O(h⁶) for N and D, and G = N/D.
Complex DiffusionModel::ShootingTransferFunction(Complex s, double* error_estimate) const {
  const int level = ShootingStartLevel(s);
  Complex n[3], d[3];
  Complex reference(0.0);
  for (int i = 0; i < 3; ++i) {
    const std::vector<ShotNode> nodes = Shoot(s, level + i, level + i);
    if (i == 0) reference = nodes.back().log_scale;
    std::tie(n[i], d[i]) = ShotTraces(nodes, reference);
  }
  auto extrapolate = [](const Complex* v, Complex* previous) {
    const Complex r1a = (4.0 * v[1] - v[0]) / 3.0;
    const Complex r1b = (4.0 * v[2] - v[1]) / 3.0;
    *previous = r1b;
    return (16.0 * r1b - r1a) / 15.0;
  };
  Complex n_previous, d_previous;
  const Complex n_final = extrapolate(n, &n_previous);
  const Complex d_final = extrapolate(d, &d_previous);
  const Complex g = n_final / d_final;
  if (error_estimate) *error_estimate = std::abs(g - n_previous / d_previous);
  return g;
}

// The characteristic function of the eigenvalue problem: the input-end trace of the free-end
// solution that the homogeneous input condition sets to zero (w(ℓ) for value input, p(ℓ) for
// flux input), at real λ.
double DiffusionModel::ShootingCharacteristic(double lambda) const {
  const int level = ShootingStartLevel(lambda);
  double f[3];
  for (int i = 0; i < 3; ++i) {
    const std::vector<ShotNode> nodes = Shoot(lambda, level + i, level + i);
    const ShotNode& in = nodes.back();
    const Complex trace = config_.input_type == InputType::kValue ? in.w : in.p;
    f[i] = (trace * std::exp(in.log_scale)).real();
  }
  const double r1a = (4.0 * f[1] - f[0]) / 3.0;
  const double r1b = (4.0 * f[2] - f[1]) / 3.0;
  return (16.0 * r1b - r1a) / 15.0;
}

// ---------------------------------------------------------------------------------------------
// Eigenvalues
// ---------------------------------------------------------------------------------------------

// Constant coefficients: λ = r + a m with m = −k² (or +κ²) a root of the input-end trace of
// w = w0 c + w1 s. Dirichlet/Neumann pairs have closed forms; a Robin free end gives
//   value input:  cos kℓ + α sin(kℓ)/k = 0,   flux input: −k sin kℓ + α cos kℓ = 0,
// and, for α < 0, possibly one root with m = κ² > 0:
//   value input: cosh κℓ + α sinh(κℓ)/κ = 0,  flux input: κ sinh κℓ + α cosh κℓ = 0.
std::vector<double> DiffusionModel::ConstantEigenvalues(int count) const {
  const double length = config_.length;
  std::vector<double> m_roots;  // in decreasing order
  const bool value_input = config_.input_type == InputType::kValue;
  if (config_.free_end_bc != BoundaryType::kRobin) {
    const bool dirichlet_free = config_.free_end_bc == BoundaryType::kDirichlet;
    // D–D: nπ/ℓ (n ≥ 1); N–N: nπ/ℓ (n ≥ 0); mixed: (n + ½)π/ℓ.
    const bool same = dirichlet_free == value_input;
    for (int n = 0; static_cast<int>(m_roots.size()) < count; ++n) {
      double k = 0.0;
      if (same && dirichlet_free) {
        k = (n + 1) * kPi / length;
      } else if (same) {
        k = n * kPi / length;
      } else {
        k = (n + 0.5) * kPi / length;
      }
      m_roots.push_back(-k * k);
    }
  } else {
    const double alpha = config_.robin_coefficient;
    auto f_k = [&](double k) {
      const double sinc = k * length < 1e-8 ? length : std::sin(k * length) / k;
      return value_input ? std::cos(k * length) + alpha * sinc
                         : -k * std::sin(k * length) + alpha * std::cos(k * length);
    };
    auto f_kappa = [&](double kappa) {
      const double sinhc = kappa * length < 1e-8 ? length : std::sinh(kappa * length) / kappa;
      return value_input ? std::cosh(kappa * length) + alpha * sinhc
                         : kappa * std::sinh(kappa * length) + alpha * std::cosh(kappa * length);
    };
    const double f0 = f_k(0.0);
    const bool zero_root = std::abs(f0) <= 1e-13 * (1.0 + std::abs(alpha) * length);
    // m > 0: only for α < 0; κ ≤ 2|α| + 2/ℓ bounds every root of both functions.
    if (alpha < 0.0) {
      const int intervals = 400;
      const double kappa_max = 2.0 * std::abs(alpha) + 2.0 / length;
      std::vector<double> kappas;
      for (int j = zero_root ? 1 : 0; j < intervals; ++j) {
        const double lo = kappa_max * j / intervals, hi = kappa_max * (j + 1) / intervals;
        if ((f_kappa(lo) < 0.0) != (f_kappa(hi) < 0.0)) kappas.push_back(Bisect(f_kappa, lo, hi));
      }
      std::sort(kappas.rbegin(), kappas.rend());
      for (double kappa : kappas) m_roots.push_back(kappa * kappa);
    }
    if (zero_root) m_roots.push_back(0.0);
    // m < 0: scan k with step π/(32ℓ); sign changes are bracketed and bisected.
    const double dk = kPi / (32.0 * length);
    for (int j = zero_root ? 1 : 0;
         static_cast<int>(m_roots.size()) < count && j < 64 * (count + 4); ++j) {
      const double lo = dk * j, hi = dk * (j + 1);
      if ((f_k(lo) < 0.0) != (f_k(hi) < 0.0)) {
        const double k = Bisect(f_k, lo, hi);
        m_roots.push_back(-k * k);
      }
    }
  }
  std::vector<double> eigenvalues;
  for (int i = 0; i < count && i < static_cast<int>(m_roots.size()); ++i) {
    eigenvalues.push_back(r0_ + a0_ * m_roots[i]);
  }
  return eigenvalues;
}

// Variable coefficients: the eigenvalues of A_h (symmetric in the trapezoid inner product, so
// W^{1/2} A_h W^{-1/2} is a symmetric tridiagonal matrix) at N and 2N, Richardson-extrapolated
// (the error is O(h²)), then refined by a secant iteration on the shooting characteristic
// function. A refinement that wanders off (more than 1e-4 relative) is discarded.
std::vector<double> DiffusionModel::VariableEigenvalues(int count) const {
  const int n1 = std::min(2048, std::max(128, 16 * count));
  auto discrete = [&](int resolution) {
    const DiscreteSystem system = Discretize(resolution);
    const int n = system.state_size();
    Eigen::VectorXd diagonal(n), off(std::max(0, n - 1));
    for (int i = 0; i < n; ++i) diagonal(i) = system.A.coeff(i, i);
    for (int i = 0; i + 1 < n; ++i) {
      off(i) = std::sqrt(system.A.coeff(i + 1, i) * system.A.coeff(i, i + 1));
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
    solver.computeFromTridiagonal(diagonal, off, Eigen::EigenvaluesOnly);
    std::vector<double> values(solver.eigenvalues().data(),
                               solver.eigenvalues().data() + solver.eigenvalues().size());
    std::sort(values.rbegin(), values.rend());
    return values;
  };
  const std::vector<double> coarse = discrete(n1);
  const std::vector<double> fine = discrete(2 * n1);
  std::vector<double> eigenvalues;
  for (int i = 0; i < count && i < static_cast<int>(coarse.size()) / 8; ++i) {
    const double estimate = (4.0 * fine[i] - coarse[i]) / 3.0;
    double x0 = estimate, x1 = estimate + 1e-7 * (1.0 + std::abs(estimate));
    double f0 = ShootingCharacteristic(x0), f1 = ShootingCharacteristic(x1);
    bool converged = false;
    for (int iteration = 0; iteration < 40 && f1 != f0; ++iteration) {
      const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
      x0 = x1, f0 = f1;
      x1 = x2, f1 = ShootingCharacteristic(x1);
      if (std::abs(x1 - x0) <= 1e-14 * (1.0 + std::abs(x1)) || f1 == 0.0) {
        converged = true;
        break;
      }
    }
    const bool accept = converged && std::abs(x1 - estimate) <= 1e-4 * (1.0 + std::abs(estimate));
    eigenvalues.push_back(accept ? x1 : estimate);
  }
  return eigenvalues;
}

std::vector<Complex> DiffusionModel::KnownEigenvalues(int count) const {
  std::vector<Complex> result;
  if (count <= 0) return result;
  const std::vector<double> values =
      constant_coefficients_ ? ConstantEigenvalues(count) : VariableEigenvalues(count);
  for (double value : values) result.emplace_back(value, 0.0);
  return result;
}

// The eigenfunction φ of λ normalised by ∫φ² = 1 (φ = ψ: the operator is self-adjoint in L²
// for these conditions), sampled in ξ, with its traces.
DiffusionModel::EigenData DiffusionModel::Eigenfunction(double lambda) const {
  EigenData data;
  data.eigenvalue = lambda;
  std::vector<double> w, w_xi;  // φ and φ_ξ at the nodes
  std::vector<std::pair<std::size_t, std::size_t>> leg_ranges;
  if (constant_coefficients_) {
    const Complex m = (lambda - r0_) / a0_;
    const Complex mu = std::sqrt(m);
    const double w0 = FreeW0(), w1 = FreeW1();
    std::vector<double> breaks = {0.0};
    if (xi_out_ > 0.0 && xi_out_ < config_.length) breaks.push_back(xi_out_);
    breaks.push_back(config_.length);
    for (std::size_t leg = 0; leg + 1 < breaks.size(); ++leg) {
      const int cells = 2048;
      const std::size_t first = data.xi.size();
      for (int k = (leg == 0 ? 0 : 1); k <= cells; ++k) {
        const double xi = breaks[leg] + (breaks[leg + 1] - breaks[leg]) * k / cells;
        const Fundamental f = EvaluateFundamental(m, mu, xi, 0.0);
        data.xi.push_back(xi);
        w.push_back((w0 * f.c + w1 * f.s).real());
        w_xi.push_back((w0 * m * f.s + w1 * f.c).real());
      }
      leg_ranges.emplace_back(first == 0 ? 0 : first - 1, data.xi.size());
    }
  } else {
    const int level = ShootingStartLevel(lambda);
    std::vector<std::vector<ShotNode>> shots;
    for (int i = 0; i < 3; ++i) shots.push_back(Shoot(lambda, level + i, level));
    const std::size_t count = shots[0].size();
    std::vector<double> xi_nodes;
    xi_nodes.push_back(0.0);
    std::size_t first = 0;
    for (const Leg& leg : legs_) {
      const int cells = leg.base_cells << level;
      for (int k = 1; k <= cells; ++k) xi_nodes.push_back(leg.start + leg.length * k / cells);
      leg_ranges.emplace_back(first, xi_nodes.size());
      first = xi_nodes.size() - 1;
    }
    PDEODE_DEMAND(xi_nodes.size() == count);
    data.xi = xi_nodes;
    for (std::size_t j = 0; j < count; ++j) {
      double wv[3], pv[3];
      for (int i = 0; i < 3; ++i) {
        const double scale = std::exp(shots[i][j].log_scale.real());
        wv[i] = shots[i][j].w.real() * scale;
        pv[i] = shots[i][j].p.real() * scale;
      }
      auto extrapolate = [](const double* v) {
        const double r1a = (4.0 * v[1] - v[0]) / 3.0, r1b = (4.0 * v[2] - v[1]) / 3.0;
        return (16.0 * r1b - r1a) / 15.0;
      };
      w.push_back(extrapolate(wv));
      w_xi.push_back(extrapolate(pv) / (constant_coefficients_ ? a0_ : A(XiToX(xi_nodes[j]))));
    }
  }
  double norm_squared = 0.0;
  for (const auto& [begin, end] : leg_ranges) {
    std::vector<double> squares;
    for (std::size_t j = begin; j < end; ++j) squares.push_back(w[j] * w[j]);
    const double h = (data.xi[end - 1] - data.xi[begin]) / static_cast<double>(end - 1 - begin);
    norm_squared += Simpson(squares, h);
  }
  const double inv_norm = 1.0 / std::sqrt(norm_squared);
  for (double& value : w) value *= inv_norm;
  for (double& value : w_xi) value *= inv_norm;
  data.phi = w;
  // The output breakpoint is a node: the first node at ξ_o.
  std::size_t out_index = 0;
  while (out_index + 1 < data.xi.size() && data.xi[out_index] < xi_out_ - 1e-14 * config_.length) {
    ++out_index;
  }
  if (xi_out_ == config_.length) out_index = data.xi.size() - 1;
  data.phi_out = config_.output_type == OutputType::kValue ? w[out_index]
                                                           : Sigma() * w_xi[out_index];
  data.phi_input = w.back();
  data.phi_xi_input = w_xi.back();
  return data;
}

// λ with Re ≥ 0: C φ (the output of φ) and ⟨B, ψ⟩ with ψ = φ, ∫φ² = 1. From
// ⟨A z, ψ⟩ = ⟨z, A ψ⟩ + [a z_x ψ − a z ψ_x]_0^ℓ:
//   flux input z_x = u:  ⟨B, ψ⟩ = σ a(input end) ψ(input end)   (B = ±a δ_end),
//   value input z = u:   ⟨B, ψ⟩ = −a(input end) ψ_ξ(input end).
std::vector<UnstableMode> DiffusionModel::UnstableModes() const {
  std::vector<UnstableMode> modes;
  const double tolerance = 1e-9 * std::abs(a0_) / (config_.length * config_.length);
  for (double lambda : leading_eigenvalues_) {
    if (lambda < -tolerance) break;
    const EigenData data = Eigenfunction(lambda);
    UnstableMode mode;
    // A value in [−tolerance, 0) is a zero eigenvalue up to round-off.
    mode.eigenvalue = lambda < 0.0 ? 0.0 : lambda;
    mode.output_coupling = Eigen::VectorXd::Constant(1, data.phi_out);
    const double coupling = config_.input_type == InputType::kFlux
                                ? Sigma() * a_input_ * data.phi_input
                                : -a_input_ * data.phi_xi_input;
    mode.input_coupling = Eigen::RowVectorXd::Constant(1, coupling);
    mode.description = fmt::format(
        "lambda = {:.12g}: eigenfunction of {} free end / {} input end, normalised so that "
        "int phi^2 = 1 (psi = phi); C phi = {:.12g}, <B, psi> = {:.12g}",
        mode.eigenvalue, ToText(config_.free_end_bc),
        config_.input_type == InputType::kValue ? "dirichlet" : "neumann", data.phi_out,
        coupling);
    modes.push_back(std::move(mode));
  }
  return modes;
}

// ---------------------------------------------------------------------------------------------
// Info
// ---------------------------------------------------------------------------------------------

ModelInfo DiffusionModel::Info() const {
  ModelInfo info;
  info.roles = {Role::kActuator, Role::kSensor};
  const double length = config_.length;
  const double x_input = config_.input_end == End::kRight ? length : 0.0;
  const double x_out = XiToX(xi_out_);
  const std::string input_name =
      fmt::format("{}({})", config_.input_type == InputType::kValue ? "z" : "z_x",
                  Coordinate(x_input));
  const std::string output_name =
      fmt::format("{}({})", config_.output_type == OutputType::kValue ? "z" : "z_x",
                  Coordinate(x_out));
  info.input_names = {input_name};
  info.output_names = {output_name};
  info.stiffness = StiffnessClass::kParabolic;
  info.default_resolution = 200;
  info.declared_order = 2.0;
  const double tolerance = 1e-9 * std::abs(a0_) / (length * length);
  // Conservative fallback: the spectrum of a parabolic operator is bounded by max r plus the
  // Robin gain; only used if no stable eigenvalue was found among the cached ones.
  info.stable_part_abscissa = -1e-6;
  for (double lambda : leading_eigenvalues_) {
    if (lambda < -tolerance) {
      info.stable_part_abscissa = lambda;
      break;
    }
  }
  info.input_admissible = config_.input_type == InputType::kFlux;
  const double x_free = length - x_input;
  std::string free_text;
  switch (config_.free_end_bc) {
    case BoundaryType::kDirichlet: free_text = fmt::format("z({}) = 0", Coordinate(x_free)); break;
    case BoundaryType::kNeumann: free_text = fmt::format("z_x({}) = 0", Coordinate(x_free)); break;
    case BoundaryType::kRobin:
      free_text = fmt::format("{}z_x({}) + {:g} z({}) = 0",
                              config_.input_end == End::kRight ? "-" : "", Coordinate(x_free),
                              config_.robin_coefficient, Coordinate(x_free));
      break;
  }
  info.description = fmt::format(
      "diffusion z_t = (a z_x)_x + r z on (0, {:g}), a = {}, r = {}; {}, {} = u; y = {}",
      length, config_.a, config_.r, free_text, input_name, output_name);
  return info;
}

// ---------------------------------------------------------------------------------------------
// Discrete view
// ---------------------------------------------------------------------------------------------

// Node j of x_j = j h, h = ℓ/N. Interior state rows:
//   z_j' = [a_{j+½}(z_{j+1} − z_j) − a_{j−½}(z_j − z_{j−1})]/h² + r_j z_j;
// a boundary state is a half cell, e.g. at x = 0
//   (h/2) z_0' = a_{½}(z_1 − z_0)/h − a(0) z_x(0) + (h/2) r_0 z_0,
// with z_x(0) = 0 (Neumann), α z_0 (Robin, outward normal) or u (flux input); at x = ℓ the flux
// enters with + a(ℓ) z_x(ℓ). Dirichlet nodes are not states; a Dirichlet input u = z_N enters
// row N−1 through a_{N−½} u/h². With W = diag(h/2 or h), W A_h is symmetric.
DiscreteSystem DiffusionModel::Discretize(int resolution) const {
  PDEODE_THROW_UNLESS(resolution >= 2,
                      "diffusion: resolution N = {} is too small; expected N >= 2", resolution);
  const int n_cells = resolution;
  const double length = config_.length;
  const double h = length / n_cells;

  auto kind_of = [&](End end) {
    if (end == config_.input_end) {
      return config_.input_type == InputType::kValue ? EndKind::kValueInput : EndKind::kFluxInput;
    }
    switch (config_.free_end_bc) {
      case BoundaryType::kDirichlet: return EndKind::kDirichlet;
      case BoundaryType::kNeumann: return EndKind::kNeumann;
      case BoundaryType::kRobin: return EndKind::kRobin;
    }
    return EndKind::kNeumann;
  };
  const EndKind left = kind_of(End::kLeft);
  const EndKind right = kind_of(End::kRight);
  auto is_dirichlet = [](EndKind kind) {
    return kind == EndKind::kDirichlet || kind == EndKind::kValueInput;
  };
  const double alpha = config_.robin_coefficient;

  // State index of each node; −1 for a homogeneous Dirichlet node, −2 for the input node.
  std::vector<int> index(n_cells + 1);
  int states = 0;
  for (int j = 0; j <= n_cells; ++j) {
    const EndKind kind = j == 0 ? left : (j == n_cells ? right : EndKind::kNeumann);
    const bool boundary = j == 0 || j == n_cells;
    if (boundary && is_dirichlet(kind)) {
      index[j] = kind == EndKind::kValueInput ? -2 : -1;
    } else {
      index[j] = states++;
    }
  }

  // Coefficients: a at the midpoints and the ends, r at the nodes.
  std::vector<double> a_half(n_cells), r_node(n_cells + 1);
  for (int j = 0; j < n_cells; ++j) {
    const double x = (j + 0.5) * h;
    a_half[j] = constant_coefficients_ ? a0_ : A(x);
    PDEODE_THROW_UNLESS(a_half[j] > 0.0,
                        "diffusion: {}.a = '{}' is {:g} at x = {:g}; the diffusivity "
                        "must be > 0 on [0, {:g}]",
                        config_.key_path, config_.a, a_half[j], x, length);
  }
  for (int j = 0; j <= n_cells; ++j) r_node[j] = constant_coefficients_ ? r0_ : R(j * h);
  const double a_left = constant_coefficients_ ? a0_ : A(0.0);
  const double a_right = constant_coefficients_ ? a0_ : A(length);

  std::vector<Eigen::Triplet<double>> a_entries, b_entries;
  Eigen::VectorXd weights(states);
  for (int j = 0; j <= n_cells; ++j) {
    const int row = index[j];
    if (row < 0) continue;
    double diagonal = r_node[j];
    // The coupling to neighbour `other` with conductance `coefficient`.
    auto couple = [&](int other, double coefficient) {
      diagonal -= coefficient;
      if (index[other] >= 0) {
        a_entries.emplace_back(row, index[other], coefficient);
      } else if (index[other] == -2) {
        b_entries.emplace_back(row, 0, coefficient);
      }
    };
    const double half_cell = (j == 0 || j == n_cells) ? 2.0 : 1.0;
    if (j > 0) couple(j - 1, half_cell * a_half[j - 1] / (h * h));
    if (j < n_cells) couple(j + 1, half_cell * a_half[j] / (h * h));
    if (j == 0) {
      if (left == EndKind::kRobin) diagonal -= 2.0 * a_left * alpha / h;
      if (left == EndKind::kFluxInput) b_entries.emplace_back(row, 0, -2.0 * a_left / h);
    }
    if (j == n_cells) {
      if (right == EndKind::kRobin) diagonal -= 2.0 * a_right * alpha / h;
      if (right == EndKind::kFluxInput) b_entries.emplace_back(row, 0, 2.0 * a_right / h);
    }
    a_entries.emplace_back(row, row, diagonal);
    weights(row) = (j == 0 || j == n_cells) ? 0.5 * h : h;
  }

  // The output as a combination of node values plus a direct term in u.
  std::map<int, double> node_weights;
  double direct = 0.0;
  const double x_out = XiToX(xi_out_);
  const double position = x_out / h;
  const long nearest = std::lround(position);
  const bool at_node = std::abs(position - static_cast<double>(nearest)) <= 1e-9;
  if (config_.output_type == OutputType::kValue) {
    if (at_node) {
      node_weights[static_cast<int>(nearest)] += 1.0;
    } else {
      // Linear interpolation: second order.
      const int j = std::clamp(static_cast<int>(std::floor(position)), 0, n_cells - 1);
      const double t = position - j;
      node_weights[j] += 1.0 - t;
      node_weights[j + 1] += t;
    }
  } else if (at_node && (nearest == 0 || nearest == n_cells)) {
    const bool at_left = nearest == 0;
    const EndKind kind = at_left ? left : right;
    switch (kind) {
      case EndKind::kNeumann: break;  // refused at construction
      case EndKind::kRobin:
        // Outward normal: z_x(0) = α z(0), z_x(ℓ) = −α z(ℓ).
        node_weights[at_left ? 0 : n_cells] += at_left ? alpha : -alpha;
        break;
      case EndKind::kFluxInput: direct += 1.0; break;
      case EndKind::kDirichlet:
      case EndKind::kValueInput:
        // One-sided second-order difference (∓3 z_b ± 4 z_{b±1} ∓ z_{b±2})/(2h).
        if (at_left) {
          node_weights[0] += -1.5 / h, node_weights[1] += 2.0 / h, node_weights[2] += -0.5 / h;
        } else {
          node_weights[n_cells] += 1.5 / h, node_weights[n_cells - 1] += -2.0 / h;
          node_weights[n_cells - 2] += 0.5 / h;
        }
        break;
    }
  } else {
    // Derivative of the quadratic through x_{j−1}, x_j, x_{j+1} at x_j + t h: second order.
    const int j = std::clamp(static_cast<int>(nearest), 1, n_cells - 1);
    const double t = position - j;
    node_weights[j - 1] += (2.0 * t - 1.0) / (2.0 * h);
    node_weights[j] += -2.0 * t / h;
    node_weights[j + 1] += (2.0 * t + 1.0) / (2.0 * h);
  }
  std::vector<Eigen::Triplet<double>> c_entries;
  for (const auto& [node, weight] : node_weights) {
    if (index[node] >= 0) {
      c_entries.emplace_back(0, index[node], weight);
    } else if (index[node] == -2) {
      direct += weight;
    }
  }

  DiscreteSystem system;
  system.A.resize(states, states);
  system.A.setFromTriplets(a_entries.begin(), a_entries.end());
  system.B.resize(states, 1);
  system.B.setFromTriplets(b_entries.begin(), b_entries.end());
  system.C.resize(1, states);
  system.C.setFromTriplets(c_entries.begin(), c_entries.end());
  system.D.resize(1, 1);
  if (direct != 0.0) system.D.insert(0, 0) = direct;
  system.D.makeCompressed();

  system.nodes.resize(n_cells + 1, 1);  // one column: an interval
  std::vector<Eigen::Triplet<double>> profile_entries, input_entries, gram_entries;
  for (int j = 0; j <= n_cells; ++j) {
    system.nodes(j, 0) = j * h;
    if (index[j] >= 0) profile_entries.emplace_back(j, index[j], 1.0);
    if (index[j] == -2) input_entries.emplace_back(j, 0, 1.0);  // z = u at the input node
  }
  for (int i = 0; i < states; ++i) gram_entries.emplace_back(i, i, weights(i));
  system.gram.resize(states, states);
  system.gram.setFromTriplets(gram_entries.begin(), gram_entries.end());
  ProfileMap profile;
  profile.name = "z";
  profile.map.resize(n_cells + 1, states);
  profile.map.setFromTriplets(profile_entries.begin(), profile_entries.end());
  if (!input_entries.empty()) {
    profile.input_map.resize(n_cells + 1, 1);
    profile.input_map.setFromTriplets(input_entries.begin(), input_entries.end());
  }
  system.profiles.push_back(std::move(profile));
  return system;
}

}  // namespace pdeode::plugins::diffusion
