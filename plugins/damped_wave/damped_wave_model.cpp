#include "plugins/damped_wave/damped_wave_model.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pdeode/core/error.h"

namespace pdeode::plugins::damped_wave {
namespace {

using Triplet = Eigen::Triplet<double>;
constexpr double kPi = 3.14159265358979323846;
// Unstable Kelvin-Voigt modes the design can move into the ODE (each adds a state or two to a
// dense design), and modes scanned for the stable part's abscissa (a loop over them).
constexpr int kMaxUnstableModes = 256;
constexpr double kMaxScannedModes = 1e6;
constexpr double kMaxTravelTime = 40.0;

const char* Name(LeftBoundary b) {
  switch (b) {
    case LeftBoundary::kFree: return "free";
    case LeftBoundary::kFixed: return "fixed";
    case LeftBoundary::kDamped: return "damped";
  }
  return "?";
}
const char* Name(OutputKind o) {
  switch (o) {
    case OutputKind::kDisplacement: return "displacement";
    case OutputKind::kVelocity: return "velocity";
    case OutputKind::kSlope: return "slope";
  }
  return "?";
}

/// The entire functions of q = μ² on (0, ℓ): C(q) = cosh(μℓ), S(q) = sinh(μℓ)/μ and their
/// q-derivatives C' = ℓ S/2, S' = (ℓ C − S)/(2q). Power series near q = 0, where the closed form
/// of S' cancels; both are even in μ, so the branch of √q does not matter.
struct EntirePair {
  Complex c, s, dc, ds;
};

EntirePair EvaluatePair(Complex q, double length) {
  EntirePair p;
  const double l2 = length * length;
  if (std::abs(q) * l2 < 0.5) {
    // C = Σ qⁿ ℓ²ⁿ/(2n)!, S = Σ qⁿ ℓ²ⁿ⁺¹/(2n+1)!, S' = Σ_{n≥1} n qⁿ⁻¹ ℓ²ⁿ⁺¹/(2n+1)!
    Complex term_c = 1.0, term_s = length;   // n = 0 terms of C and S
    Complex term_ds = length * l2 / 6.0;     // qⁿ⁻¹ ℓ²ⁿ⁺¹/(2n+1)! at n = 1
    p.c = term_c;
    p.s = term_s;
    p.ds = 0.0;
    for (int n = 1; n < 30; ++n) {
      term_c *= q * l2 / ((2.0 * n - 1.0) * (2.0 * n));
      term_s *= q * l2 / ((2.0 * n) * (2.0 * n + 1.0));
      p.c += term_c;
      p.s += term_s;
      p.ds += static_cast<double>(n) * term_ds;
      term_ds *= q * l2 / ((2.0 * n + 2.0) * (2.0 * n + 3.0));
    }
  } else {
    const Complex mu = std::sqrt(q);
    p.c = std::cosh(mu * length);
    p.s = std::sinh(mu * length) / mu;
    p.ds = (length * p.c - p.s) / (2.0 * q);
  }
  p.dc = 0.5 * length * p.s;
  return p;
}

/// Sort key of KnownEigenvalues: decreasing real part, then increasing |Im|, then Im > 0 first.
void SortEigenvalues(std::vector<Complex>& values, double scale) {
  const double tie = 1e-10 * scale;
  std::sort(values.begin(), values.end(), [tie](Complex a, Complex b) {
    if (std::abs(a.real() - b.real()) > tie) return a.real() > b.real();
    if (std::abs(std::abs(a.imag()) - std::abs(b.imag())) > tie) {
      return std::abs(a.imag()) < std::abs(b.imag());
    }
    return a.imag() > b.imag();
  });
}

}  // namespace

const ParameterSchema& DampedWaveSchema() {
  static const ParameterSchema schema = [] {
    ParameterSchema s;
    s.AddReal("length", 1.0, "m", "length ℓ of the string (0, ℓ); the ODE sits at x = 0", Range::Above(0.0));
    s.AddReal("speed", 1.0, "m/s", "wave speed c in z_tt = c² z_xx − d z_t", Range::Above(0.0));
    s.AddReal("damping", 0.0, "1/s",
              "viscous damping d in z_tt = c² z_xx + β z_xxt − d z_t; d < 0 (negative damping, a "
              "galloping cable) needs kelvin_voigt β > 0",
              Range::Any());
    s.AddChoice("left_boundary", "damped", {"free", "fixed", "damped"},
                "condition at x = 0: free z_x = 0, fixed z = 0, damped z_x = k z_t");
    s.AddReal("boundary_damping", 1.0, "s/m",
              "k > 0 in the damped end z_x(0) = k z_t(0); c k = 1 absorbs (Example 5.2)",
              Range::Above(0.0));
    s.AddChoice("input", "dirichlet", {"dirichlet", "neumann"},
                "input at x = ℓ: z(ℓ) = u (dirichlet) or z_x(ℓ) = u (neumann)");
    s.AddChoice("output", "displacement", {"displacement", "velocity", "slope"},
                "output at x = 0: z(0), z_t(0) or z_x(0)");
    // ν = 0 (plain central differences) is not offered: its grid modes are almost undamped
    // (max Re σ(A_h) → 0 as N grows), so σ(A_h) would break the declared abscissa of the stable
    // part, which plugin-check --each finds at this range end.
    s.AddReal("numerical_viscosity", 0.5, "",
              "ν > 0: numerical grid-mode damping β_num z_xxt, β_num = ν c h²/ℓ (O(h²) on smooth "
              "modes; added to kelvin_voigt), which keeps the grid's highest modes damped",
              Range::Above(0.0));
    s.AddReal("kelvin_voigt", 0.0, "m²/s",
              "β ≥ 0: physical Kelvin–Voigt damping β z_xxt (added to the numerical one); β > 0 "
              "needs left_boundary = fixed and input = neumann, which is then the force "
              "c² z_x(ℓ) + β z_xt(ℓ) = c² u",
              Range::AtLeast(0.0));
    return s;
  }();
  return schema;
}

DampedWaveConfig ConfigFromParameters(const ParameterSet& parameters) {
  DampedWaveConfig config;
  config.length = parameters.GetReal("length");
  config.speed = parameters.GetReal("speed");
  config.damping = parameters.GetReal("damping");
  config.boundary_damping = parameters.GetReal("boundary_damping");
  config.numerical_viscosity = parameters.GetReal("numerical_viscosity");
  config.kelvin_voigt = parameters.GetReal("kelvin_voigt");
  const std::string& left = parameters.GetString("left_boundary");
  if (left == "free") {
    config.left_boundary = LeftBoundary::kFree;
  } else if (left == "fixed") {
    config.left_boundary = LeftBoundary::kFixed;
  } else if (left == "damped") {
    config.left_boundary = LeftBoundary::kDamped;
  } else {
    throw InputError(fmt::format(
        "damped_wave: parameter 'left_boundary' = '{}' is not supported; expected "
        "free|fixed|damped",
        left));
  }
  const std::string& input = parameters.GetString("input");
  if (input == "dirichlet") {
    config.input = InputKind::kDirichlet;
  } else if (input == "neumann") {
    config.input = InputKind::kNeumann;
  } else {
    throw InputError(fmt::format(
        "damped_wave: parameter 'input' = '{}' is not supported; expected dirichlet|neumann",
        input));
  }
  const std::string& output = parameters.GetString("output");
  if (output == "displacement") {
    config.output = OutputKind::kDisplacement;
  } else if (output == "velocity") {
    config.output = OutputKind::kVelocity;
  } else if (output == "slope") {
    config.output = OutputKind::kSlope;
  } else {
    throw InputError(fmt::format(
        "damped_wave: parameter 'output' = '{}' is not supported; expected "
        "displacement|velocity|slope",
        output));
  }
  return config;
}

DampedWaveModel::DampedWaveModel(const DampedWaveConfig& config) : config_(config) {
  PDEODE_THROW_UNLESS(std::isfinite(config.length) && config.length > 0.0,
                      "damped_wave: parameter 'length' = {:g} is invalid; expected a length > 0",
                      config.length);
  PDEODE_THROW_UNLESS(std::isfinite(config.speed) && config.speed > 0.0,
                      "damped_wave: parameter 'speed' = {:g} is invalid; expected c > 0",
                      config.speed);
  // G(s) is evaluated as a ratio of cosh/sinh-like terms of √q l, which lose precision and then
  // overflow as the travel time l / c grows (measured with the default string at the check
  // point s = -0.3 + 2.5i: dG/ds off by 1e-2 at l / c = 50, G = inf at 70). Refused beyond 40.
  PDEODE_THROW_UNLESS(config.length / config.speed <= kMaxTravelTime,
                      "damped_wave: length / speed = {:g} (the travel time of a wave along the string) is "
                      "too long; expected at most {:g}: G(s) is a ratio of cosh(s length / speed)-like terms "
                      "that overflow double precision; rescale time or length",
                      config.length / config.speed, kMaxTravelTime);
  PDEODE_THROW_UNLESS(std::isfinite(config.kelvin_voigt) && config.kelvin_voigt >= 0.0,
                      "damped_wave: parameter 'kelvin_voigt' = {:g} is invalid; expected "
                      "beta >= 0",
                      config.kelvin_voigt);
  PDEODE_THROW_UNLESS(std::isfinite(config.damping) &&
                          (config.damping >= 0.0 || config.kelvin_voigt > 0.0),
                      "damped_wave: parameter 'damping' = {:g} is invalid with kelvin_voigt = "
                      "{:g}; expected d >= 0, or d < 0 with kelvin_voigt > 0 (without it every "
                      "mode grows: Re lambda = -d/2 > 0)",
                      config.damping, config.kelvin_voigt);
  PDEODE_THROW_UNLESS(std::isfinite(config.numerical_viscosity) &&
                          config.numerical_viscosity >= 0.0,
                      "damped_wave: parameter 'numerical_viscosity' = {:g} is invalid; expected "
                      "nu >= 0",
                      config.numerical_viscosity);
  if (config.left_boundary == LeftBoundary::kDamped) {
    PDEODE_THROW_UNLESS(std::isfinite(config.boundary_damping) && config.boundary_damping > 0.0,
                        "damped_wave: parameter 'boundary_damping' = {:g} is invalid; expected "
                        "k > 0 for left_boundary = damped (k = 0 is the free end)",
                        config.boundary_damping);
  }
  const char* left = Name(config.left_boundary);
  PDEODE_THROW_UNLESS(
      !(config.left_boundary == LeftBoundary::kFixed && config.output != OutputKind::kSlope),
      "damped_wave: output = {} with left_boundary = fixed is not supported: z(0) = 0 makes the "
      "output identically zero; use output = slope (z_x(0)) or another left_boundary",
      Name(config.output));
  PDEODE_THROW_UNLESS(
      !(config.left_boundary == LeftBoundary::kFree && config.output == OutputKind::kSlope),
      "damped_wave: output = slope with left_boundary = free is not supported: z_x(0) = 0 makes "
      "the output identically zero; use output = displacement or velocity");
  PDEODE_THROW_UNLESS(
      !(config.left_boundary == LeftBoundary::kFree && config.input == InputKind::kNeumann),
      "damped_wave: input = neumann with left_boundary = {} is not supported: the string then "
      "has the rigid-body eigenvalue 0 (a Jordan block for d = 0) and no energy norm; use input "
      "= dirichlet, or left_boundary = damped (whose rigid mode is reported as unstable)",
      left);
  // β > 0: the damped end has no closed-form spectrum, and a Dirichlet input would enter the
  // Kelvin–Voigt stencil of node N−1 through u̇, which the input does not provide.
  PDEODE_THROW_UNLESS(
      config.kelvin_voigt == 0.0 || (config.left_boundary != LeftBoundary::kDamped &&
                                     config.input == InputKind::kNeumann),
      "damped_wave: kelvin_voigt = {:g} > 0 with left_boundary = {} and input = {} is not "
      "supported: it needs left_boundary = fixed and input = neumann (the force c^2 z_x(l) + "
      "beta z_xt(l) = c^2 u; a dirichlet input would need du/dt, a damped end has no closed "
      "form)",
      config.kelvin_voigt, left,
      config.input == InputKind::kDirichlet ? "dirichlet" : "neumann");
  if (config.kelvin_voigt > 0.0) {
    // Bounds before the mode loops: the unstable modes are those with κ² < −d/β, and the stable
    // part's abscissa needs every mode up to KelvinVoigtModeCount(). A tiny β makes both huge
    // (β = 1e-12, d = −0.6: 2.5e5 unstable modes and 4.5e11 to scan), which no design can use.
    const double unstable = config.damping < 0.0
                                ? std::sqrt(-config.damping / config.kelvin_voigt) * config.length / kPi
                                : 0.0;
    PDEODE_THROW_UNLESS(unstable <= kMaxUnstableModes,
                        "damped_wave: damping = {:g} with kelvin_voigt = {:g} makes about {:.3g} modes "
                        "unstable (those with kappa^2 < -damping / kelvin_voigt); at most {} can be moved "
                        "into the ODE: raise kelvin_voigt or damping",
                        config.damping, config.kelvin_voigt, unstable, kMaxUnstableModes);
    const double scanned = static_cast<double>(KelvinVoigtModeCountEstimate());
    PDEODE_THROW_UNLESS(scanned <= kMaxScannedModes,
                        "damped_wave: kelvin_voigt = {:g} is too small for speed = {:g} and length = {:g}: "
                        "bounding the stable spectrum would take {:.3g} modes (at most {:g}); use "
                        "kelvin_voigt = 0 (no Kelvin-Voigt damping) or a larger value",
                        config.kelvin_voigt, config.speed, config.length, scanned, kMaxScannedModes);
  }
  for (int n = 0; n < UnstableModeCount(); ++n) {
    const ModalQuadratic mode = Mode(n);
    // A nearly double root is refused too: its two eigenvectors are almost parallel, so the pair's
    // real form (or the two real modes) is ill-conditioned, and a grid splits it at O(h), not
    // O(h²). 1e-6 relative in the discriminant is a gap of 1e-3 |λ| between the two roots.
    PDEODE_THROW_UNLESS(
        std::abs(mode.discriminant) > 1e-6 * (mode.damping * mode.damping + mode.stiffness),
        "damped_wave: damping = {:g} with kelvin_voigt = {:g} gives the unstable mode kappa = "
        "{:g} a (nearly) double eigenvalue near lambda = {:g} ((d + beta kappa^2)^2 = "
        "4 c^2 kappa^2 within 1e-6: a Jordan block or almost one), which cannot be moved into "
        "the ODE reliably; change damping or kelvin_voigt",
        config.damping, config.kelvin_voigt, mode.kappa, -mode.damping / 2.0);
  }
  stable_part_abscissa_ = StablePartAbscissa();  // may need a numerical eigenvalue search
}

DampedWaveModel::Evaluation DampedWaveModel::Evaluate(Complex s) const {
  const double c2 = config_.speed * config_.speed, d = config_.damping;
  const double k = config_.boundary_damping, beta = config_.kelvin_voigt;
  // (s² + d s) ẑ = (c² + β s) ẑ_xx: q = (s² + d s)/(c² + β s).
  const Complex modulus = c2 + beta * s;
  const Complex q = (s * s + d * s) / modulus;
  const Complex dq = (2.0 * s + d - beta * q) / modulus;
  const EntirePair p = EvaluatePair(q, config_.length);
  // φ solves the condition at x = 0; values φ(ℓ), φ'(ℓ), φ(0), φ'(0), and the s-derivatives of
  // φ(ℓ), φ'(ℓ) (the characteristic function's, for Newton steps and residues).
  Complex phi_l, dphi_l, phi_x_l, dphi_x_l, phi_0 = 1.0, phi_x_0 = 0.0;
  switch (config_.left_boundary) {
    case LeftBoundary::kFree:  // φ = Ch
      phi_l = p.c;
      dphi_l = p.dc * dq;
      phi_x_l = q * p.s;
      dphi_x_l = dq * (p.s + q * p.ds);
      break;
    case LeftBoundary::kFixed:  // φ = Sh
      phi_l = p.s;
      dphi_l = p.ds * dq;
      phi_x_l = p.c;
      dphi_x_l = p.dc * dq;
      phi_0 = 0.0;
      phi_x_0 = 1.0;
      break;
    case LeftBoundary::kDamped:  // φ = Ch + k s Sh: φ'(0) = k s φ(0) = k ŝz_t(0)
      phi_l = p.c + k * s * p.s;
      dphi_l = p.dc * dq + k * p.s + k * s * p.ds * dq;
      phi_x_l = q * p.s + k * s * p.c;
      dphi_x_l = dq * (p.s + q * p.ds) + k * p.c + k * s * p.dc * dq;
      phi_x_0 = k * s;
      break;
  }
  Evaluation e;
  if (config_.input == InputKind::kDirichlet) {
    e.denominator = phi_l;
    e.d_denominator = dphi_l;
  } else {
    // The force condition (c² + β s) ẑ_x(ℓ) = c² û.
    e.denominator = phi_x_l;
    e.d_denominator = dphi_x_l;
    e.factor = c2 / modulus;
  }
  switch (config_.output) {
    case OutputKind::kDisplacement:
      e.numerator = phi_0;
      break;
    case OutputKind::kVelocity:
      e.numerator = s * phi_0;
      break;
    case OutputKind::kSlope:
      e.numerator = phi_x_0;
      break;
  }
  return e;
}

Complex DampedWaveModel::Characteristic(Complex s) const { return Evaluate(s).denominator; }

DampedWaveModel::ModalQuadratic DampedWaveModel::Mode(int n) const {
  const bool integer_modes = config_.left_boundary == LeftBoundary::kFixed &&
                             config_.input == InputKind::kDirichlet;
  ModalQuadratic mode;
  mode.kappa = (integer_modes ? n + 1.0 : n + 0.5) * kPi / config_.length;
  const double kappa2 = mode.kappa * mode.kappa;
  mode.damping = config_.damping + config_.kelvin_voigt * kappa2;
  mode.stiffness = config_.speed * config_.speed * kappa2;
  mode.discriminant = mode.damping * mode.damping - 4.0 * mode.stiffness;
  const double b = mode.damping, p = mode.stiffness;
  if (mode.discriminant < 0.0) {
    mode.upper = Complex(-b / 2.0, std::sqrt(-mode.discriminant) / 2.0);
    mode.lower = std::conj(mode.upper);
  } else {
    // Real roots without cancellation: the far one, then p/far (for large κ: −βκ², −c²/β).
    const double far = -(b + std::copysign(std::sqrt(mode.discriminant), b)) / 2.0;
    const double near = far == 0.0 ? 0.0 : p / far;
    mode.upper = std::max(far, near);
    mode.lower = std::min(far, near);
  }
  return mode;
}

double DampedWaveModel::KelvinVoigtModeCountEstimate() const {
  // Complex roots have Re = −b/2, decreasing in κ, left of −c²/β once b > 2c²/β (κ_b); the
  // real roots of large κ tend to −c²/β, from below for d ≤ 0 (then p/b ≥ c²/β). Twice the
  // larger of κ_b and the κ_r where the roots turn real (βκ² − 2cκ + d = 0) covers both.
  const double c = config_.speed, d = config_.damping, beta = config_.kelvin_voigt;
  const double kappa_b = std::sqrt(std::max(0.0, (2.0 * c * c / beta - d) / beta));
  const double kappa_r = (c + std::sqrt(std::max(0.0, c * c - beta * d))) / beta;
  const double kappa_cap = 2.0 * std::max({kappa_b, kappa_r, kPi / config_.length});
  return std::ceil(kappa_cap * config_.length / kPi) + 1.0;
}

int DampedWaveModel::KelvinVoigtModeCount() const {
  return static_cast<int>(KelvinVoigtModeCountEstimate());  // bounded by the constructor
}

int DampedWaveModel::UnstableModeCount() const {
  if (config_.kelvin_voigt == 0.0 || config_.left_boundary == LeftBoundary::kDamped) return 0;
  int n = 0;
  while (Mode(n).damping <= 0.0) ++n;  // b = d + βκ² grows with n
  return n;
}

Eigen::MatrixXcd DampedWaveModel::TransferFunction(Complex s) const {
  const Evaluation e = Evaluate(s);
  Eigen::MatrixXcd g(1, 1);
  g(0, 0) = e.factor * e.numerator / e.denominator;
  return g;
}

std::vector<Complex> DampedWaveModel::KnownEigenvalues(int count) const {
  if (count <= 0) return {};
  const double c = config_.speed, d = config_.damping, l = config_.length;
  const double k = config_.boundary_damping;
  std::vector<Complex> values;
  if (config_.left_boundary != LeftBoundary::kDamped) {
    // λ² + (d + βκ²) λ + c²κ² = 0 for the wave numbers κ of the two homogeneous end
    // conditions. With β > 0 the eigenvalues accumulate at −c²/β: only those right of it are
    // listed (an order by decreasing real part has no next element past the accumulation).
    const double beta = config_.kelvin_voigt;
    const double accumulation =
        beta > 0.0 ? -c * c / beta : -std::numeric_limits<double>::infinity();
    const int modes = beta > 0.0 ? std::max(count, KelvinVoigtModeCount()) : count;
    for (int n = 0; n < modes; ++n) {
      const ModalQuadratic mode = Mode(n);
      for (Complex root : {mode.upper, mode.lower}) {
        if (root.real() > accumulation) values.push_back(root);
      }
    }
  } else if (d == 0.0) {
    const double ck = c * k;
    if (config_.input == InputKind::kNeumann) values.push_back(0.0);  // rigid mode
    if (ck != 1.0) {
      const double re = c / (2.0 * l) * std::log(std::abs((1.0 - ck) / (1.0 + ck)));
      // e^{2w} < 0 (odd multiples of iπ) for Dirichlet with ck < 1 or Neumann with ck > 1.
      const bool odd = (config_.input == InputKind::kDirichlet) == (ck < 1.0);
      for (int n = -count; n <= count; ++n) {
        const double im = c / (2.0 * l) * kPi * (odd ? 2.0 * n + 1.0 : 2.0 * n);
        values.emplace_back(re, im);
      }
    }
  } else {
    values = NumericalEigenvalues(count);
  }
  SortEigenvalues(values, c / l);
  if (static_cast<int>(values.size()) > count) values.resize(count);
  return values;
}

std::vector<Complex> DampedWaveModel::NumericalEigenvalues(int count) const {
  // Seeds: the eigenvalues of A_h at a resolution that resolves |λ| ≤ radius with ≥ 16 points
  // per wavelength; each is refined by Newton on the exact characteristic function D(s).
  const int n = std::max(64, 4 * count + 16);
  const double radius = kPi * config_.speed * n / (8.0 * config_.length);
  const Eigen::MatrixXd a = Eigen::MatrixXd(Discretize(n).A);
  const Eigen::VectorXcd seeds = a.eigenvalues();
  std::vector<Complex> roots;
  for (int i = 0; i < seeds.size(); ++i) {
    if (std::abs(seeds(i)) > radius) continue;
    Complex s = seeds(i);
    bool converged = false;
    for (int iteration = 0; iteration < 60 && !converged; ++iteration) {
      const Evaluation e = Evaluate(s);
      if (e.d_denominator == 0.0) break;
      const Complex step = e.denominator / e.d_denominator;
      s -= step;
      converged = std::abs(step) < 1e-13 * (1.0 + std::abs(s));
    }
    if (!converged || std::abs(s - seeds(i)) > 0.1 * (1.0 + std::abs(seeds(i)))) continue;
    if (std::abs(s.imag()) < 1e-12 * (1.0 + std::abs(s))) s = s.real();
    const bool duplicate = std::any_of(roots.begin(), roots.end(), [&](Complex r) {
      return std::abs(r - s) < 1e-8 * (1.0 + std::abs(s));
    });
    if (!duplicate) roots.push_back(s);
  }
  return roots;
}

double DampedWaveModel::StablePartAbscissa() const {
  const double c = config_.speed, d = config_.damping, l = config_.length;
  const double ck = c * config_.boundary_damping;
  if (config_.left_boundary != LeftBoundary::kDamped && config_.kelvin_voigt == 0.0) {
    return KnownEigenvalues(1).front().real();  // the slowest mode (κ smallest, + root)
  }
  if (config_.left_boundary != LeftBoundary::kDamped) {
    // The rightmost eigenvalue of the modes not reported unstable, and the accumulation point.
    double abscissa = -c * c / config_.kelvin_voigt;
    for (int n = UnstableModeCount(); n < KelvinVoigtModeCount(); ++n) {
      abscissa = std::max(abscissa, Mode(n).upper.real());
    }
    return abscissa;
  }
  // The damped end: never report less than the margin c/(2ℓ). Near ck = 1 the boundary damps
  // arbitrarily fast (ck = 1: σ(A) = ∅, nilpotent), which no grid reproduces (the grid modes of
  // A_h decay at ≈ (2νc/ℓ) sin²(θ/2), ≈ −c/ℓ for the default ν), and −∞ would break the design
  // contour. Any value ≥ the spectral abscissa is a valid bound for the design.
  return std::max(-c / (2.0 * l), SpectralAbscissaOfDampedEnd(c, d, l, ck));
}

double DampedWaveModel::SpectralAbscissaOfDampedEnd(double c, double d, double l,
                                                    double ck) const {
  // High-frequency asymptote of Re λ for the damped end: −d/2 + (c/2ℓ) ln|(1 − ck)/(1 + ck)|
  // (−∞ for ck = 1: no eigenvalues for d = 0, Re λ → −∞ for d > 0).
  const double asymptote = ck == 1.0 ? -std::numeric_limits<double>::infinity()
                                     : -d / 2.0 + c / (2.0 * l) *
                                                      std::log(std::abs((1.0 - ck) / (1.0 + ck)));
  if (d == 0.0) return asymptote;  // every nonzero eigenvalue has exactly this real part
  double abscissa = asymptote;
  for (Complex lambda : NumericalEigenvalues(32)) {
    if (std::abs(lambda) < 1e-9) continue;  // the rigid mode (Neumann input) is removed
    abscissa = std::max(abscissa, lambda.real());
  }
  return abscissa;
}

std::vector<UnstableMode> DampedWaveModel::UnstableModes() const {
  if (config_.kelvin_voigt > 0.0) return KelvinVoigtUnstableModes();
  if (!(config_.left_boundary == LeftBoundary::kDamped && config_.input == InputKind::kNeumann)) {
    // Free/fixed ends with d = 0 have infinitely many eigenvalues on the imaginary axis; they
    // cannot be moved into the ODE (stable_part_abscissa = 0 says so).
    return {};
  }
  // Rigid mode λ = 0, φ = (z, v) = (1, 0): near s = 0, D(s) = φ'(ℓ) ≈ s (dℓ/c² + k), so the
  // displacement transfer function has residue c²/(dℓ + k c²) = (Cφ)·⟨B, ψ⟩ with C φ = 1.
  const double c2 = config_.speed * config_.speed;
  UnstableMode mode;
  mode.eigenvalue = 0.0;
  mode.output_coupling = Eigen::VectorXd::Constant(
      1, config_.output == OutputKind::kDisplacement ? 1.0 : 0.0);  // z_t(0) = z_x(0) = 0 on φ
  mode.input_coupling = Eigen::RowVectorXd::Constant(
      1, c2 / (config_.damping * config_.length + config_.boundary_damping * c2));
  mode.description =
      "lambda = 0, phi = (1, 0): rigid translation of a string with damped end z_x(0) = k z_t(0) "
      "and Neumann input; <B, psi> = c^2/(d l + k c^2)";
  return {mode};
}

std::vector<UnstableMode> DampedWaveModel::KelvinVoigtUnstableModes() const {
  // Fixed end, Neumann input, slope output: φ = (sin κx, λ sin κx)/κ, so C φ = φ_x(0) = 1 and
  // ⟨B, ψ⟩ is the residue of G at the simple pole λ: factor(λ) N(λ)/D'(λ). A pair (b² < 4p) is
  // one entry for λ with Im λ > 0; two real roots (b ≤ −2√p) are two real entries.
  std::vector<UnstableMode> modes;
  for (int n = 0; n < UnstableModeCount(); ++n) {
    const ModalQuadratic mode = Mode(n);
    const bool pair = mode.discriminant < 0.0;
    std::vector<Complex> roots = {mode.upper};
    if (!pair) roots.push_back(mode.lower);
    for (Complex lambda : roots) {
      const Evaluation e = Evaluate(lambda);
      const Complex residue = e.factor * e.numerator / e.d_denominator;
      UnstableMode unstable;
      unstable.eigenvalue = lambda.real();
      unstable.frequency = pair ? lambda.imag() : 0.0;
      unstable.output_coupling = Eigen::VectorXd::Ones(1);
      unstable.input_coupling = Eigen::RowVectorXd::Constant(1, residue.real());
      if (pair) {
        unstable.output_coupling_imag = Eigen::VectorXd::Zero(1);
        unstable.input_coupling_imag = Eigen::RowVectorXd::Constant(1, residue.imag());
      }
      unstable.description = fmt::format(
          "lambda = {:.6g}{} (n = {}, kappa = (n + 1/2) pi/l = {:.6g}): d + beta kappa^2 = {:.6g} "
          "<= 0 (galloping); phi = (sin kappa x, lambda sin kappa x)/kappa, C phi = 1, <B, psi> "
          "= residue of G",
          lambda.real(), pair ? fmt::format(" +- {:.6g}i", lambda.imag()) : std::string(), n,
          mode.kappa, mode.damping);
      modes.push_back(std::move(unstable));
    }
  }
  return modes;
}

ModelInfo DampedWaveModel::Info() const {
  ModelInfo info;
  info.roles = {Role::kActuator, Role::kSensor};
  info.input_names = {fmt::format(config_.input == InputKind::kDirichlet ? "z({:g})" : "z_x({:g})",
                                  config_.length)};
  switch (config_.output) {
    case OutputKind::kDisplacement: info.output_names = {"z(0)"}; break;
    case OutputKind::kVelocity: info.output_names = {"z_t(0)"}; break;
    case OutputKind::kSlope: info.output_names = {"z_x(0)"}; break;
  }
  // The physical Kelvin–Voigt term has eigenvalues ≈ −βκ² up to −4β/h²: stiff.
  info.stiffness =
      config_.kelvin_voigt > 0.0 ? StiffnessClass::kParabolic : StiffnessClass::kHyperbolic;
  info.default_resolution = 200;
  info.declared_order = 2.0;
  info.stable_part_abscissa = stable_part_abscissa_;
  // On H¹ × L² a Neumann input is admissible, a Dirichlet input is not (z = u(t − (ℓ − x)/c)
  // has z_x ∈ L² only for u ∈ H¹): the paper lifts it away in Example 5.2.
  info.input_admissible = config_.input == InputKind::kNeumann;
  std::string left;
  switch (config_.left_boundary) {
    case LeftBoundary::kFree: left = "z_x(0) = 0"; break;
    case LeftBoundary::kFixed: left = "z(0) = 0"; break;
    case LeftBoundary::kDamped:
      left = fmt::format("z_x(0) = {:g} z_t(0)", config_.boundary_damping);
      break;
  }
  const bool undamped = config_.left_boundary != LeftBoundary::kDamped &&
                        config_.damping == 0.0 && config_.kelvin_voigt == 0.0;
  const bool kelvin_voigt = config_.kelvin_voigt > 0.0;
  const std::string kelvin_voigt_term =
      kelvin_voigt ? fmt::format(" + {:g} z_xxt", config_.kelvin_voigt) : std::string();
  const std::string input =
      config_.input == InputKind::kDirichlet ? std::string("(dirichlet) z = u")
      : kelvin_voigt ? fmt::format("(neumann) {:g}^2 z_x + {:g} z_xt = {:g}^2 u", config_.speed,
                                   config_.kelvin_voigt, config_.speed)
                     : std::string("(neumann) z_x = u");
  const int unstable_modes = UnstableModeCount();
  std::string remark;
  if (undamped) {
    remark = "; spectrum on the imaginary axis: NOT exponentially stable (a Sylvester design "
             "needs the damping of a design first)";
  } else if (unstable_modes > 0) {
    remark = fmt::format("; the {} lowest modes are unstable (d + beta kappa^2 <= 0: galloping)",
                         unstable_modes);
  }
  info.description = fmt::format(
      "damped wave z_tt = {:g}^2 z_xx{} {} {:g} z_t on (0, {:g}), {} ({}), input {} at x = {:g}, "
      "output {}{}",
      config_.speed, kelvin_voigt_term, config_.damping < 0.0 ? "+" : "-",
      std::abs(config_.damping), config_.length, left, Name(config_.left_boundary), input,
      config_.length, info.output_names[0], remark);
  return info;
}

DiscreteSystem DampedWaveModel::Discretize(int resolution) const {
  PDEODE_THROW_UNLESS(resolution >= 2,
                      "damped_wave: resolution {} is too small; expected N >= 2 intervals",
                      resolution);
  const int big_n = resolution;
  const double l = config_.length, c = config_.speed, c2 = c * c, d = config_.damping;
  const double h = l / big_n;
  const bool fixed = config_.left_boundary == LeftBoundary::kFixed;
  const bool damped_end = config_.left_boundary == LeftBoundary::kDamped;
  const bool dirichlet = config_.input == InputKind::kDirichlet;
  const int j0 = fixed ? 1 : 0;
  const int j1 = dirichlet ? big_n - 1 : big_n;
  const int n = j1 - j0 + 1;  // displacement states = velocity states
  // Kelvin–Voigt β: the numerical β_num = ν c h²/ℓ plus the physical one.
  const double beta = config_.numerical_viscosity * c * h * h / l + config_.kelvin_voigt;

  auto is_state = [&](int j) { return j >= j0 && j <= j1; };
  auto zi = [&](int j) { return j - j0; };
  auto vi = [&](int j) { return n + j - j0; };
  auto mass = [&](int j) { return (j == 0 || j == big_n) ? h / 2.0 : h; };

  std::vector<Triplet> a_entries, b_entries, gram_entries;
  // ż_j = v_j
  for (int j = j0; j <= j1; ++j) a_entries.emplace_back(zi(j), vi(j), 1.0);
  // m_j v̇_j = Σ_edges c² (z_i − z_j)/h − d m_j v_j − (β/h) Σ_edges (v_j − v_i) + boundary terms.
  for (int e = 0; e < big_n; ++e) {  // edge (e, e+1)
    const int p = e, r = e + 1;
    const double stiffness = c2 / h;
    // Stiffness: contributes to each endpoint that is a state.
    for (int side = 0; side < 2; ++side) {
      const int self = side == 0 ? p : r;
      const int other = side == 0 ? r : p;
      if (!is_state(self)) continue;
      const double inv_m = 1.0 / mass(self);
      a_entries.emplace_back(vi(self), zi(self), -stiffness * inv_m);
      if (is_state(other)) {
        a_entries.emplace_back(vi(self), zi(other), stiffness * inv_m);
      } else if (other == big_n && dirichlet) {
        b_entries.emplace_back(vi(self), 0, stiffness * inv_m);  // z_N = u
      }  // else: the fixed end z_0 = 0
      // Gram: the energy of this edge, c² (z_r − z_p)²/h, on the displacement states.
      gram_entries.emplace_back(zi(self), zi(self), stiffness);
      if (is_state(other)) gram_entries.emplace_back(zi(self), zi(other), -stiffness);
    }
    // Numerical viscosity on the edge if both velocities are known: states, or a fixed end
    // (v_0 = 0). A Dirichlet node's velocity is u̇, not available: that edge is left out.
    const bool p_known = is_state(p) || (p == 0 && fixed);
    const bool r_known = is_state(r);
    if (beta > 0.0 && p_known && r_known) {
      for (int side = 0; side < 2; ++side) {
        const int self = side == 0 ? p : r;
        const int other = side == 0 ? r : p;
        if (!is_state(self)) continue;
        const double inv_m = 1.0 / mass(self);
        a_entries.emplace_back(vi(self), vi(self), -beta / h * inv_m);
        if (is_state(other)) a_entries.emplace_back(vi(self), vi(other), beta / h * inv_m);
      }
    }
  }
  for (int j = j0; j <= j1; ++j) {
    a_entries.emplace_back(vi(j), vi(j), -d);  // −d z_t
    gram_entries.emplace_back(vi(j), vi(j), mass(j));
  }
  if (damped_end) {
    // (h/2) v̇_0 gets the boundary flux −c² z_x(0) = −c² k v_0.
    a_entries.emplace_back(vi(0), vi(0), -c2 * config_.boundary_damping / mass(0));
    // Constants carry no energy when both ends are Neumann-like: add (c²/ℓ) z(0)².
    if (!dirichlet) gram_entries.emplace_back(zi(0), zi(0), c2 / l);
  }
  if (!dirichlet) {
    // (h/2) v̇_N gets the boundary flux +c² z_x(ℓ) = c² u.
    b_entries.emplace_back(vi(big_n), 0, c2 / mass(big_n));
  }

  DiscreteSystem system;
  system.A.resize(2 * n, 2 * n);
  system.A.setFromTriplets(a_entries.begin(), a_entries.end());
  system.B.resize(2 * n, 1);
  system.B.setFromTriplets(b_entries.begin(), b_entries.end());
  system.gram.resize(2 * n, 2 * n);
  system.gram.setFromTriplets(gram_entries.begin(), gram_entries.end());

  std::vector<Triplet> c_entries, d_entries;
  switch (config_.output) {
    case OutputKind::kDisplacement: c_entries.emplace_back(0, zi(0), 1.0); break;
    case OutputKind::kVelocity: c_entries.emplace_back(0, vi(0), 1.0); break;
    case OutputKind::kSlope:
      if (damped_end) {
        c_entries.emplace_back(0, vi(0), config_.boundary_damping);  // z_x(0) = k z_t(0)
      } else {
        // fixed end: z_x(0) ≈ (−3 z_0 + 4 z_1 − z_2)/(2h), z_0 = 0
        c_entries.emplace_back(0, zi(1), 4.0 / (2.0 * h));
        if (is_state(2)) {
          c_entries.emplace_back(0, zi(2), -1.0 / (2.0 * h));
        } else {
          d_entries.emplace_back(0, 0, -1.0 / (2.0 * h));  // N = 2 with a Dirichlet input
        }
      }
      break;
  }
  system.C.resize(1, 2 * n);
  system.C.setFromTriplets(c_entries.begin(), c_entries.end());
  system.D.resize(1, 1);
  system.D.setFromTriplets(d_entries.begin(), d_entries.end());

  system.nodes = Eigen::VectorXd::LinSpaced(big_n + 1, 0.0, l);
  ProfileMap displacement{"displacement", SparseMatrix(big_n + 1, 2 * n), {}};
  ProfileMap velocity{"velocity", SparseMatrix(big_n + 1, 2 * n), {}};
  std::vector<Triplet> z_map, v_map;
  for (int j = j0; j <= j1; ++j) {
    z_map.emplace_back(j, zi(j), 1.0);
    v_map.emplace_back(j, vi(j), 1.0);
  }
  displacement.map.setFromTriplets(z_map.begin(), z_map.end());
  velocity.map.setFromTriplets(v_map.begin(), v_map.end());
  if (config_.input == InputKind::kDirichlet) {
    // z(ℓ) = u. The velocity there is u'(t), which the state does not hold: its row stays 0.
    displacement.input_map.resize(big_n + 1, 1);
    displacement.input_map.insert(big_n, 0) = 1.0;
    displacement.input_map.makeCompressed();
  }
  system.profiles.push_back(std::move(displacement));
  system.profiles.push_back(std::move(velocity));
  return system;
}

}  // namespace pdeode::plugins::damped_wave
