#include "pdeode/pde/conformance.h"

#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SparseLU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pdeode/core/error.h"
#include "pdeode/core/memory.h"
#include "pdeode/numerics/dense_eigenvalues.h"
#include "pdeode/pde/contract.h"
// The mode check uses the designs' own projection onto the unstable modes (DesignPde), so it
// checks what the designs will use, not a second implementation of it.
#include "pdeode/synthesis/cascade.h"

namespace pdeode {

namespace {

// The largest eigenvalue condition number that may excuse a discrete eigenvalue error as round-off.
constexpr double kMaxEigenvalueCondition = 1e3;

// ‖x‖ ‖y‖ / |yᴴ x| for the right and left eigenvectors of `a` at its eigenvalue `mu`, by two steps
// of inverse iteration each from a shift just off mu (the dense LU of a − σI).
double EigenvalueCondition(const Eigen::MatrixXd& a, Complex mu) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXcd shifted = a.cast<Complex>();
  const Complex sigma = mu + 1e-10 * std::max(1.0, std::abs(mu)) * Complex(1.0, 0.5);
  shifted.diagonal().array() -= sigma;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(shifted);
  Eigen::VectorXcd x = Eigen::VectorXcd::Ones(n), y = Eigen::VectorXcd::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i) x(i) = y(i) = 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(i) + 0.3);
  for (int step = 0; step < 3; ++step) {
    x = lu.solve(x).normalized();
    y = lu.adjoint().solve(y).normalized();
  }
  const double overlap = std::abs(Complex(y.adjoint() * x));
  return overlap > 0.0 && x.allFinite() && y.allFinite() ? 1.0 / overlap : std::numeric_limits<double>::infinity();
}

constexpr double kExactThreshold = 1e-10;

using ComplexSparse = Eigen::SparseMatrix<Complex>;

double RelativeError(const Eigen::MatrixXcd& approx, const Eigen::MatrixXcd& exact) {
  PDEODE_DEMAND(approx.rows() == exact.rows() && approx.cols() == exact.cols());
  double error = 0.0;
  for (Eigen::Index i = 0; i < exact.size(); ++i) {
    error = std::max(error, std::abs(approx(i) - exact(i)) / std::max(std::abs(exact(i)), 1.0));
  }
  return error;
}

std::string FormatComplex(Complex z) {
  return fmt::format("{:g}{:+g}i", z.real(), z.imag());
}

}  // namespace

std::vector<Complex> DefaultConformancePoints() {
  return {Complex(0, 1), Complex(0, -1), Complex(0.05, 3), Complex(1, 0), Complex(2, 1),
          Complex(-0.3, 2.5)};
}

Eigen::MatrixXcd DiscreteTransferFunction(const DiscreteSystem& system, Complex s) {
  const Eigen::Index n = system.A.rows();
  ComplexSparse shifted = -system.A.cast<Complex>();
  ComplexSparse identity(n, n);
  identity.setIdentity();
  shifted += s * identity;
  shifted.makeCompressed();
  Eigen::SparseLU<ComplexSparse> lu;
  lu.compute(shifted);
  if (lu.info() != Eigen::Success) {
    throw InputError(fmt::format("sI - A_h is singular at s = {}", FormatComplex(s)));
  }
  const Eigen::MatrixXcd b = Eigen::MatrixXd(system.B).cast<Complex>();
  const Eigen::MatrixXcd x = lu.solve(b);
  Eigen::MatrixXcd g = system.C.cast<Complex>() * x;
  if (system.D.rows() == g.rows() && system.D.cols() == g.cols()) {
    g += Eigen::MatrixXd(system.D).cast<Complex>();
  }
  return g;
}

namespace {

/// Observed order from the two finest of `errors` at `resolutions` (inf when exact).
double ObservedOrder(const std::vector<double>& errors, const std::vector<int>& resolutions,
                     double exact_threshold) {
  const std::size_t last = errors.size() - 1;
  if (errors[last] < exact_threshold) return std::numeric_limits<double>::infinity();
  if (last == 0) return 0.0;
  return std::log(errors[last - 1] / errors[last]) /
         std::log(static_cast<double>(resolutions[last]) / resolutions[last - 1]);
}

/// (1/2πi) ∮ G(s) ds on the circle |s − λ| = ρ, by the trapezoidal rule (exponentially accurate
/// for a function analytic in an annulus around the circle). `scale` receives ρ max |G| on the
/// circle, the size of the integrand: the yardstick for a residue that should be 0.
Eigen::MatrixXcd Residue(const PdeModel& model, Complex lambda, double radius, double* scale) {
  constexpr int kPoints = 128;
  const double pi = 3.14159265358979323846;
  Eigen::MatrixXcd sum;
  *scale = 0.0;
  for (int k = 0; k < kPoints; ++k) {
    const Complex unit = std::polar(1.0, 2.0 * pi * (k + 0.5) / kPoints);
    const Eigen::MatrixXcd g = model.TransferFunction(lambda + radius * unit) * (radius * unit);
    *scale = std::max(*scale, g.cwiseAbs().maxCoeff());
    sum = k == 0 ? g : Eigen::MatrixXcd(sum + g);
  }
  return sum / static_cast<double>(kPoints);
}

void Fail(ConformanceReport* report, const std::string& what) { report->failures.push_back(what); }

/// Runs one stage; a throwing plugin call becomes a failure naming the stage.
template <typename Stage>
void Attempt(ConformanceReport* report, const char* stage, Stage run) {
  try {
    run();
  } catch (const std::exception& error) {
    Fail(report, fmt::format("{}: could not be checked: {}", stage, error.what()));
  }
}

}  // namespace

ConformanceReport RunConformance(const PdeModel& model, const std::string& plugin_name,
                                 const ConformanceOptions& options) {
  ConformanceReport report;
  report.plugin = plugin_name;
  report.order_slack = options.order_slack;
  report.resolutions = options.resolutions;
  for (std::size_t i = 0; i < report.resolutions.size(); ++i) {
    PDEODE_THROW_UNLESS(report.resolutions[i] >= 2, "plugin-check: resolution {} is below 2", report.resolutions[i]);
    PDEODE_THROW_UNLESS(i == 0 || report.resolutions[i] > report.resolutions[i - 1],
                        "plugin-check: -N {} after -N {}: the resolutions must increase (an order needs two of them)",
                        report.resolutions[i], report.resolutions[i - 1]);
  }
  PDEODE_THROW_UNLESS(report.resolutions.empty() || report.resolutions.size() >= 2,
                      "plugin-check: one resolution (-N {}); an observed order needs at least two", report.resolutions.front());
  ModelInfo info;
  try {
    info = model.Info();
  } catch (const std::exception& error) {
    Fail(&report, fmt::format("Info(): could not be checked: {}", error.what()));
    return report;
  }
  report.description = info.description;
  report.declared_order = info.declared_order;
  report.stable_part_abscissa = info.stable_part_abscissa;
  for (auto& line : InfoViolations(info)) Fail(&report, line);
  if (!report.passed()) {
    report.contract_error = fmt::format("plugin '{}' broke its contract: {}", plugin_name, report.failures.front());
    return report;
  }
  if (report.resolutions.empty()) {
    const int n = std::max(info.default_resolution, 8);
    report.resolutions = {n / 2, n, 2 * n};
  }
  const auto points = options.points.empty() ? DefaultConformancePoints() : options.points;
  const double slack = options.order_slack;

  // 0. The contract: every discrete view and every exact value has the promised shape.
  std::vector<DiscreteSystem> systems;
  Attempt(&report, "Discretize", [&] {
    for (int resolution : report.resolutions) {
      systems.push_back(model.Discretize(resolution));
      for (auto& line : DiscreteViolations(info, systems.back(), resolution)) Fail(&report, line);
    }
  });
  std::vector<Eigen::MatrixXcd> exact(points.size());
  Attempt(&report, "TransferFunction", [&] {
    for (std::size_t i = 0; i < points.size(); ++i) {
      exact[i] = model.TransferFunction(points[i]);
      for (auto& line : TransferViolations(info, exact[i], points[i], "TransferFunction")) Fail(&report, line);
    }
  });
  std::vector<UnstableMode> modes;
  Attempt(&report, "UnstableModes()", [&] {
    modes = model.UnstableModes();
    for (auto& line : UnstableModeViolations(info, modes)) Fail(&report, line);
  });
  std::vector<Complex> known;
  int known_count = options.eigenvalue_count;
  for (const auto& mode : modes) known_count += mode.states();
  Attempt(&report, "KnownEigenvalues", [&] {
    known = model.KnownEigenvalues(known_count);
    for (auto& line : KnownEigenvalueViolations(known, known_count)) Fail(&report, line);
  });
  if (!report.passed()) {  // the checks below index by the promised shapes
    const std::string& first = report.failures.front();
    const auto host = first.find("plugin '" + plugin_name + "' broke its contract");
    report.contract_error = host != std::string::npos
                                ? first.substr(host)  // the host's own message (CheckedModel)
                                : fmt::format("plugin '{}' broke its contract: {}", plugin_name, first);
    return report;
  }

  // 1. G_h(s) -> G(s) at the declared order.
  Attempt(&report, "G_h(s)", [&] {
    for (std::size_t i = 0; i < points.size(); ++i) {
      TransferCheck check;
      check.s = points[i];
      for (const auto& system : systems) {
        check.errors.push_back(RelativeError(DiscreteTransferFunction(system, check.s), exact[i]));
      }
      check.observed_order = ObservedOrder(check.errors, report.resolutions, kExactThreshold);
      check.passed = check.observed_order >= info.declared_order - slack;
      if (!check.passed) {
        const std::size_t last = check.errors.size() - 1;
        Fail(&report, fmt::format(
            "G_h(s) at s = {}: observed order {:.2f} is below the declared {} - slack {} "
            "(errors {:.3e} -> {:.3e} from N = {} to {})",
            FormatComplex(check.s), check.observed_order, info.declared_order, slack,
            check.errors[last > 0 ? last - 1 : last], check.errors[last],
            report.resolutions[last > 0 ? last - 1 : last], report.resolutions[last]));
      }
      report.transfer.push_back(check);
    }
  });

  // 2 and 4 need the spectrum of A_h; dense, which is fine at conformance resolutions. It is
  // computed for Lᵀ A_h L⁻ᵀ with W = L Lᵀ (the Gram matrix): the same eigenvalues, but in the state
  // space's own norm, where a plugin's operator is (close to) normal, so the dense solver's error
  // is ε ‖A_h‖_W instead of that times the eigenvector condition in the Euclidean norm (10⁴ for a
  // beam at N = 200, whose velocity and H² displacement scale apart).
  std::vector<Eigen::VectorXcd> spectra;
  double a_norm = 0.0;    // ‖·‖₁ of the finest matrix whose spectrum was computed
  std::vector<double> a_norms;  // … of each resolution's
  Eigen::MatrixXd finest;  // that matrix (in the Gram norm), for eigenvalue condition numbers
  // Dense spectra cost O(n³): 4 s at 2,000 states, hours at 40,000.
  constexpr Eigen::Index kMaxDenseStates = 4000;
  if (!systems.empty() && systems.back().A.rows() > kMaxDenseStates) {
    throw InputError(fmt::format("plugin-check: N = {} gives {} states; the check computes dense spectra, at most {} "
                                 "states (choose smaller -N)", report.resolutions.back(), systems.back().A.rows(),
                                 kMaxDenseStates));
  }
  if (!systems.empty()) {
    // Measured: 670 MB at 4,001 states (the dense matrix, its Gram-norm copy, the eigensolver's
    // work and the inverse iteration's LU): about 42 bytes per entry of the finest.
    const double states = static_cast<double>(systems.back().A.rows());
    RefuseBeyondMemory(42.0 * states * states, fmt::format("plugin-check -N {}", report.resolutions.back()),
                       "the dense spectrum of the finest resolution, about 42 bytes per entry of its matrix");
  }
  for (const auto& system : systems) {
    try {
      Eigen::MatrixXd a = Eigen::MatrixXd(system.A);
      const Eigen::LLT<Eigen::MatrixXd> cholesky{Eigen::MatrixXd(system.gram)};
      if (cholesky.info() == Eigen::Success) {
        const Eigen::MatrixXd lower = cholesky.matrixL();
        // Lᵀ A L⁻ᵀ = (L⁻¹ (Lᵀ A)ᵀ)ᵀ … written with triangular solves.
        const Eigen::MatrixXd left = lower.transpose() * a;
        a = lower.triangularView<Eigen::Lower>().solve(left.transpose()).transpose();
      }
      a_norm = a.cwiseAbs().colwise().sum().maxCoeff();
      a_norms.push_back(a_norm);
      spectra.push_back(numerics::DenseEigenvalues(a));
      finest = std::move(a);
    } catch (const Error& error) {
      Fail(&report, fmt::format("spectrum of A_h ({} states): {}", system.A.rows(), error.what()));
      return report;
    }
  }
  const auto nearest = [](const Eigen::VectorXcd& spectrum, Complex target, Eigen::Index* where) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < spectrum.size(); ++i) {
      const double distance = std::abs(spectrum(i) - target);
      if (distance < best) {
        best = distance;
        *where = i;
      }
    }
    return best;
  };

  // 2. Eigenvalues at the declared order. A discrete eigenvalue that is exact (the Neumann rod's
  // λ = 0) is found only up to the dense eigensolver's round-off, about ε ‖A_h‖ (backward
  // stable QR; the plugins' A_h are similar to symmetric or close to it): below ten times that,
  // or 1e-12 relative to |λ|, the error counts as round-off. The floor does not grow faster than
  // the round-off itself, so a stiff operator (‖A_h‖ ∝ N⁴) cannot hide an error of its scheme.
  const double round_off = 10.0 * std::numeric_limits<double>::epsilon() * a_norm;
  double leading_error = 0.0;  // discrete error of the known eigenvalue nearest the axis
  double leading_real = -std::numeric_limits<double>::infinity();
  for (std::size_t index = 0; index < known.size(); ++index) {
    const Complex lambda = known[index];
    EigenvalueCheck check;
    check.exact = lambda;
    for (const auto& spectrum : spectra) {
      Eigen::Index where = 0;
      check.errors.push_back(nearest(spectrum, lambda, &where));
    }
    const double fine = check.errors.back();
    const bool unstable_mode = std::any_of(modes.begin(), modes.end(), [&](const UnstableMode& mode) {
      const double tolerance = 1e-9 * std::max(1.0, std::abs(lambda));
      return std::abs(mode.lambda() - lambda) <= tolerance || std::abs(std::conj(mode.lambda()) - lambda) <= tolerance;
    });
    if (!unstable_mode && lambda.real() > leading_real) {  // the leading eigenvalue of the stable part
      leading_real = lambda.real();
      leading_error = fine;
    }
    const double exact_threshold = std::max(1e-12 * std::max(1.0, std::abs(lambda)), round_off);
    check.observed_order = ObservedOrder(check.errors, report.resolutions, exact_threshold);
    check.passed = check.observed_order >= info.declared_order - slack;
    if (!check.passed && fine <= kMaxEigenvalueCondition * round_off) {
      // The solver's error is the round-off times the eigenvalue's condition ‖x‖‖y‖/|yᴴx|, which the
      // Gram norm makes about 1 for most operators but not near a double eigenvalue (a pinned
      // beam's rigid rotation has 0 and −d, condition 10 at d = 0.1). Round-off grows with ‖A_h‖,
      // so each resolution's error must lie below its own floor: an error that does not shrink
      // where the floor does (a wrong eigenvalue) is never excused. The condition is capped.
      Eigen::Index where = 0;
      nearest(spectra.back(), lambda, &where);
      const double condition = std::min(EigenvalueCondition(finest, spectra.back()(where)), kMaxEigenvalueCondition);
      bool within = check.errors.size() == a_norms.size();
      for (std::size_t i = 0; within && i < check.errors.size(); ++i) {
        const double floor_i = 10.0 * std::numeric_limits<double>::epsilon() * a_norms[i] * condition;
        within = check.errors[i] <= std::max(1e-12 * std::max(1.0, std::abs(lambda)), floor_i);
      }
      if (within) {
        check.observed_order = std::numeric_limits<double>::infinity();
        check.passed = true;
      }
    }
    if (!check.passed) {
      const std::size_t last = check.errors.size() - 1;
      Fail(&report, fmt::format(
          "eigenvalue {}: the nearest eigenvalue of A_h converges at order {:.2f}, below the "
          "declared {} - slack {} (distance {:.3e} -> {:.3e} from N = {} to {}); is the "
          "eigenvalue right?",
          FormatComplex(lambda), check.observed_order, info.declared_order, slack,
          check.errors[last > 0 ? last - 1 : last], fine,
          report.resolutions[last > 0 ? last - 1 : last], report.resolutions[last]));
    }
    report.eigenvalues.push_back(check);
  }

  // 3. Unstable modes: the exact residue, and the framework's projection at each resolution.
  for (const auto& mode : modes) {
    UnstableModeCheck check;
    check.eigenvalue = mode.eigenvalue;
    check.frequency = mode.frequency;
    const Complex lambda = mode.lambda();
    const std::string where = mode.pair() ? fmt::format("{:g} +- {:g}i", mode.eigenvalue, mode.frequency)
                                          : fmt::format("{:g}", mode.eigenvalue);
    const Eigen::MatrixXcd claimed = mode.OutputCoupling() * mode.InputCoupling();  // Cφ⟨B, ψ⟩
    Attempt(&report, "unstable mode residue", [&] {
      double gap = std::numeric_limits<double>::infinity();
      const auto closer = [&](Complex other) {
        const double distance = std::abs(other - lambda);
        if (distance > 1e-9 * std::max(1.0, std::abs(lambda))) gap = std::min(gap, distance);
      };
      for (const Complex other : known) closer(other);
      for (const auto& other : modes) {
        closer(other.lambda());
        closer(std::conj(other.lambda()));
      }
      const double radius = std::isfinite(gap) ? 0.25 * gap : 0.1 * std::max(1.0, std::abs(lambda));
      double integrand = 0.0;
      const Eigen::MatrixXcd residue = Residue(model, lambda, radius, &integrand);
      // Relative to the claim, or to the integrand's size where the claim is 0 (Cφ = 0: an output
      // that does not see the mode).
      const double size = std::max({claimed.cwiseAbs().maxCoeff(), integrand, 1e-300});
      check.residue_error = (residue - claimed).cwiseAbs().maxCoeff() / size;
    });
    bool converging = true;
    Attempt(&report, "unstable mode projection", [&] {
      const Role role = info.roles.front();
      for (int resolution : report.resolutions) {
        const synthesis::DesignPde pde(model, role, resolution, synthesis::PdeRequirements{false, false});
        const auto& modes_h = pde.moved_modes();
        const auto it = std::find_if(modes_h.begin(), modes_h.end(),
                                     [&](const UnstableMode& m) { return m.lambda() == lambda; });
        const std::size_t j = static_cast<std::size_t>(it - modes_h.begin());
        // In the real form of UnstableMode (a pair: [2 Re<B, psi>; -2 Im<B, psi>]).
        const Eigen::MatrixXd expected = pde.moved_input_coupling().middleRows(pde.mode_offset(j), mode.states());
        const Eigen::MatrixXd coupling_h =
            pde.mode_left().middleCols(pde.mode_offset(j), mode.states()).transpose() * pde.discrete().B;
        const double size = std::max(expected.cwiseAbs().maxCoeff(), 1.0);
        check.coupling_errors.push_back((coupling_h - expected).cwiseAbs().maxCoeff() / size);
      }
      const double order = ObservedOrder(check.coupling_errors, report.resolutions, 1e-8);
      converging = order >= info.declared_order - slack;
    });
    const bool residue_ok = check.residue_error <= 1e-6;
    check.passed = residue_ok && converging && !check.coupling_errors.empty();
    if (!residue_ok) {
      Fail(&report, fmt::format(
          "unstable mode {}: the residue of G there differs from C phi <B, psi> by {:.3e} "
          "(relative); check the couplings, and that psi is normalised by <phi, psi> = 1 in the "
          "inner product of gram", where, check.residue_error));
    }
    if (!check.coupling_errors.empty() && !converging) {
      Fail(&report, fmt::format(
          "unstable mode {}: the discrete input coupling psi_h^T B_h of A_h's eigenvectors (scaled "
          "so that C_h phi_h = C phi) does not converge to the plugin's <B, psi> at the declared "
          "order (relative errors {:.3e} -> {:.3e})",
          where, check.coupling_errors.front(), check.coupling_errors.back()));
    }
    report.unstable_modes.push_back(check);
  }

  // 4. The stable part of σ(A_h) lies left of the declared abscissa.
  Eigen::VectorXcd spectrum = spectra.back();
  std::vector<bool> removed(static_cast<std::size_t>(spectrum.size()), false);
  for (const auto& mode : modes) {
    for (const Complex lambda : {mode.lambda(), std::conj(mode.lambda())}) {
      Eigen::Index where = 0;
      nearest(spectrum, lambda, &where);
      removed[static_cast<std::size_t>(where)] = true;
      spectrum(where) = Complex(std::numeric_limits<double>::infinity(), 0);  // not matched twice
      if (!mode.pair()) break;
    }
  }
  double max_real = -std::numeric_limits<double>::infinity();
  double radius = 0.0;
  for (Eigen::Index i = 0; i < spectrum.size(); ++i) {
    if (removed[static_cast<std::size_t>(i)]) continue;
    max_real = std::max(max_real, spectrum(i).real());
    radius = std::max(radius, std::abs(spectrum(i)));
  }
  report.max_real_part = max_real;
  // A correct scheme's leading eigenvalue may sit O(h^p) right of the exact one: that error,
  // measured above on the leading known eigenvalue, is allowed on top of the dense solver's
  // round-off (ε times the spectral radius, with a margin of 100), not on top of a fraction of
  // the radius: for a stiff operator that would be O(1).
  report.spectrum_passed = max_real <= info.stable_part_abscissa +
                                           100.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, radius) +
                                           leading_error;
  if (!report.spectrum_passed) {
    Fail(&report, fmt::format(
        "spectrum: max Re sigma(A_h) = {:.6g} at N = {} exceeds the declared abscissa {:.6g} of "
        "the stable part", max_real, report.resolutions.back(), info.stable_part_abscissa));
  }

  // 5. Well-posedness: the abscissa of A_h converges as N grows. An ill-posed operator (a
  // diffusivity or stiffness of the wrong sign) has eigenvalues whose real parts grow like a power
  // of N; a schema that admits such a value must refuse it.
  std::vector<double> abscissae;
  for (const auto& each : spectra) {
    double largest = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < each.size(); ++i) largest = std::max(largest, each(i).real());
    abscissae.push_back(largest);
  }
  double bound = info.stable_part_abscissa;
  for (const auto& mode : modes) bound = std::max(bound, mode.eigenvalue);
  if (abscissae.size() >= 2) {
    const double last = abscissae.back(), previous = abscissae[abscissae.size() - 2];
    const bool growing = last > bound + 1.0 + std::abs(bound) && last > 1.5 * std::max(previous, 0.0) &&
                         last > abscissae.front();
    if (growing) {
      std::string values, at;
      for (std::size_t i = 0; i < abscissae.size(); ++i) {
        values += fmt::format("{}{:.4g}", i == 0 ? "" : ", ", abscissae[i]);
        at += fmt::format("{}{}", i == 0 ? "" : ", ", report.resolutions[i]);
      }
      Fail(&report, fmt::format(
          "well-posedness: max Re sigma(A_h) grows with the resolution ({} at N = {}) instead of converging "
          "below {:.6g}: the operator is ill-posed for these parameters (a coefficient of the wrong sign?); "
          "the plugin's schema or CreateModel should refuse them",
          values, at, bound));
    }
  }
  return report;
}

std::string ConformanceReport::ToText() const {
  std::string text = fmt::format("plugin-check {}: {}\n", plugin, description);
  text += fmt::format("  declared order of G_h: {} (slack {})\n", declared_order, order_slack);
  text += "  transfer function, relative error |G_h - G| / max(|G|, 1):\n";
  text += fmt::format("    {:<16}", "s");
  for (int n : resolutions) text += fmt::format(" {:>11}", fmt::format("N={}", n));
  text += "    order\n";
  for (const auto& check : transfer) {
    text += fmt::format("    {:<16}", FormatComplex(check.s));
    for (double e : check.errors) text += fmt::format(" {:>11.3e}", e);
    text += std::isinf(check.observed_order) ? "    exact"
                                             : fmt::format(" {:>8.2f}", check.observed_order);
    text += check.passed ? "  ok\n" : "  FAIL\n";
  }
  if (!eigenvalues.empty()) {
    text += "  eigenvalues of A_h, distance to the known ones:\n";
    for (const auto& check : eigenvalues) {
      text += fmt::format("    {:<16}", FormatComplex(check.exact));
      for (double e : check.errors) text += fmt::format(" {:>11.3e}", e);
      text += std::isinf(check.observed_order) ? "    exact"
                                               : fmt::format(" {:>8.2f}", check.observed_order);
      text += check.passed ? "  ok\n" : "  FAIL\n";
    }
  }
  for (const auto& check : unstable_modes) {
    text += fmt::format("  unstable mode {}: residue of G vs C phi <B, psi>: {:.3e}; discrete <B, psi>:",
                        check.frequency > 0 ? fmt::format("{:g} +- {:g}i", check.eigenvalue, check.frequency)
                                            : fmt::format("{:g}", check.eigenvalue),
                        check.residue_error);
    for (double e : check.coupling_errors) text += fmt::format(" {:.3e}", e);
    text += check.passed ? "  ok\n" : "  FAIL\n";
  }
  if (!transfer.empty()) {
    text += fmt::format("  spectrum: max Re sigma(A_h) = {:.6g} (declared abscissa {:.6g})  {}\n",
                        max_real_part, stable_part_abscissa, spectrum_passed ? "ok" : "FAIL");
  }
  if (passed()) {
    text += "  PASSED\n";
  } else {
    text += fmt::format("  FAILED ({} {}):\n", failures.size(), failures.size() == 1 ? "check" : "checks");
    for (const auto& line : failures) text += "    - " + line + "\n";
  }
  return text;
}

std::string ConformanceReport::ToJson() const {
  using json = nlohmann::ordered_json;  // keys in the order written: plugin and verdict first
  // JSON has no NaN or infinity: a value that does not exist (an exact eigenvalue's order) is null.
  const auto number = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  const auto numbers = [&](const std::vector<double>& values) {
    json list = json::array();
    for (const double x : values) list.push_back(number(x));
    return list;
  };
  const auto complex = [&](Complex z) { return json::array({number(z.real()), number(z.imag())}); };
  json report = {{"plugin", plugin},
                 {"description", description},
                 {"passed", passed()},
                 {"declared_order", number(declared_order)},
                 {"order_slack", number(order_slack)},
                 {"resolutions", resolutions},
                 {"transfer", json::array()},
                 {"eigenvalues", json::array()},
                 {"unstable_modes", json::array()},
                 {"max_real_part", number(max_real_part)},
                 {"stable_part_abscissa", number(stable_part_abscissa)},
                 {"spectrum_passed", spectrum_passed},
                 {"contract_error", contract_error},
                 {"failures", failures}};
  for (const auto& check : transfer) {
    report["transfer"].push_back({{"s", complex(check.s)},
                                  {"errors", numbers(check.errors)},
                                  {"observed_order", number(check.observed_order)},
                                  {"passed", check.passed}});
  }
  for (const auto& check : eigenvalues) {
    report["eigenvalues"].push_back({{"exact", complex(check.exact)},
                                     {"errors", numbers(check.errors)},
                                     {"observed_order", number(check.observed_order)},
                                     {"passed", check.passed}});
  }
  for (const auto& check : unstable_modes) {
    report["unstable_modes"].push_back({{"eigenvalue", number(check.eigenvalue)},
                                        {"frequency", number(check.frequency)},
                                        {"residue_error", number(check.residue_error)},
                                        {"coupling_errors", numbers(check.coupling_errors)},
                                        {"passed", check.passed}});
  }
  // A plugin's message is not necessarily UTF-8: invalid bytes become U+FFFD, never an exception.
  return report.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace pdeode
