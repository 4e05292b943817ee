#include "pdeode/pde/conformance.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pdeode/core/error.h"

namespace pdeode {

namespace {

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

ConformanceReport RunConformance(const PdeModel& model, const std::string& plugin_name,
                                 const ConformanceOptions& options) {
  const ModelInfo info = model.Info();
  ConformanceReport report;
  report.plugin = plugin_name;
  report.description = info.description;
  report.declared_order = info.declared_order;
  report.order_slack = options.order_slack;
  report.stable_part_abscissa = info.stable_part_abscissa;
  report.resolutions = options.resolutions;
  if (report.resolutions.empty()) {
    const int n = std::max(info.default_resolution, 8);
    report.resolutions = {n / 2, n, 2 * n};
  }
  for (int resolution : report.resolutions) {
    PDEODE_THROW_UNLESS(resolution >= 2, "plugin-check: resolution {} is below 2", resolution);
  }
  const auto points = options.points.empty() ? DefaultConformancePoints() : options.points;

  std::vector<DiscreteSystem> systems;
  for (int resolution : report.resolutions) systems.push_back(model.Discretize(resolution));

  // 1. G_h(s) -> G(s).
  for (const Complex s : points) {
    TransferCheck check;
    check.s = s;
    const Eigen::MatrixXcd exact = model.TransferFunction(s);
    for (const auto& system : systems) {
      check.errors.push_back(RelativeError(DiscreteTransferFunction(system, s), exact));
    }
    const std::size_t last = check.errors.size() - 1;
    const double fine = check.errors[last];
    const double coarse = last > 0 ? check.errors[last - 1] : fine;
    const double ratio = static_cast<double>(report.resolutions[last]) /
                         static_cast<double>(report.resolutions[last > 0 ? last - 1 : last]);
    if (fine < kExactThreshold) {
      check.observed_order = std::numeric_limits<double>::infinity();
      check.passed = true;
    } else {
      check.observed_order = last > 0 ? std::log(coarse / fine) / std::log(ratio) : 0.0;
      check.passed = check.observed_order >= info.declared_order - options.order_slack;
    }
    if (!check.passed) {
      report.failures.push_back(fmt::format(
          "G_h(s) at s = {}: observed order {:.2f} is below the declared {} - slack {} "
          "(errors {:.3e} -> {:.3e})",
          FormatComplex(s), check.observed_order, info.declared_order, options.order_slack,
          coarse, fine));
    }
    report.transfer.push_back(check);
  }

  // 2 and 3 need the spectrum of A_h; dense, which is fine at conformance resolutions.
  std::vector<Eigen::VectorXcd> spectra;
  for (const auto& system : systems) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(Eigen::MatrixXd(system.A), false);
    PDEODE_DEMAND(solver.info() == Eigen::Success);
    spectra.push_back(solver.eigenvalues());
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

  // A discrete eigenvalue that is exact (the Neumann rod's λ = 0) is found only up to the dense
  // eigensolver's round-off, which grows with ‖A_h‖: below this it counts as exact.
  const double a_norm = Eigen::MatrixXd(systems.back().A).cwiseAbs().colwise().sum().maxCoeff();
  const double exact_threshold = std::max(1e-10, 1e3 * std::numeric_limits<double>::epsilon() * a_norm);
  double leading_error = 0.0;  // discrete error of the known eigenvalue nearest the axis
  double leading_real = -std::numeric_limits<double>::infinity();
  for (const Complex lambda : model.KnownEigenvalues(options.eigenvalue_count)) {
    EigenvalueCheck check;
    check.exact = lambda;
    for (const auto& spectrum : spectra) {
      Eigen::Index where = 0;
      check.errors.push_back(nearest(spectrum, lambda, &where));
    }
    const double fine = check.errors.back();
    if (lambda.real() > leading_real) {
      leading_real = lambda.real();
      leading_error = fine;
    }
    const bool decreasing = check.errors.size() < 2 || fine <= check.errors.front() || fine < exact_threshold;
    check.passed = decreasing && fine <= 1e-2 * std::max(1.0, std::abs(lambda));
    if (!check.passed) {
      report.failures.push_back(fmt::format(
          "eigenvalue {}: nearest eigenvalue of A_h is {:.3e} away at N = {} (errors must "
          "decrease with N and end below 1e-2 max(1, |lambda|))",
          FormatComplex(lambda), fine, report.resolutions.back()));
    }
    report.eigenvalues.push_back(check);
  }

  Eigen::VectorXcd spectrum = spectra.back();
  std::vector<bool> removed(static_cast<std::size_t>(spectrum.size()), false);
  for (const auto& mode : model.UnstableModes()) {
    Eigen::Index where = 0;
    nearest(spectrum, mode.eigenvalue, &where);
    removed[static_cast<std::size_t>(where)] = true;
    spectrum(where) = Complex(std::numeric_limits<double>::infinity(), 0);  // not matched twice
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
  // measured above on the leading known eigenvalue, is allowed on top of round-off.
  report.spectrum_passed =
      max_real <= info.stable_part_abscissa + 1e-8 * std::max(1.0, radius) + leading_error;
  if (!report.spectrum_passed) {
    report.failures.push_back(fmt::format(
        "spectrum: max Re sigma(A_h) = {:.6g} at N = {} exceeds the declared abscissa {:.6g} of "
        "the stable part",
        max_real, report.resolutions.back(), info.stable_part_abscissa));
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
      text += check.passed ? "  ok\n" : "  FAIL\n";
    }
  }
  text += fmt::format("  spectrum: max Re sigma(A_h) = {:.6g} (declared abscissa {:.6g})  {}\n",
                      max_real_part, stable_part_abscissa, spectrum_passed ? "ok" : "FAIL");
  text += passed() ? "  PASSED\n" : fmt::format("  FAILED ({} checks)\n", failures.size());
  return text;
}

std::string ConformanceReport::ToJson() const {
  const auto number = [](double x) {
    return std::isfinite(x) ? fmt::format("{:.17g}", x) : std::string("null");
  };
  const auto escape = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    return out;
  };
  std::string json = fmt::format("{{\"plugin\": \"{}\", \"passed\": {}, \"declared_order\": {}, "
                                 "\"order_slack\": {}, \"resolutions\": [",
                                 escape(plugin), passed() ? "true" : "false",
                                 number(declared_order), number(order_slack));
  for (std::size_t i = 0; i < resolutions.size(); ++i) {
    json += (i ? ", " : "") + std::to_string(resolutions[i]);
  }
  json += "], \"transfer\": [";
  for (std::size_t i = 0; i < transfer.size(); ++i) {
    const auto& check = transfer[i];
    json += fmt::format("{}{{\"s\": [{}, {}], \"errors\": [", i ? ", " : "", number(check.s.real()),
                        number(check.s.imag()));
    for (std::size_t j = 0; j < check.errors.size(); ++j) {
      json += (j ? ", " : "") + number(check.errors[j]);
    }
    json += fmt::format("], \"observed_order\": {}, \"passed\": {}}}", number(check.observed_order),
                        check.passed ? "true" : "false");
  }
  json += "], \"eigenvalues\": [";
  for (std::size_t i = 0; i < eigenvalues.size(); ++i) {
    const auto& check = eigenvalues[i];
    json += fmt::format("{}{{\"exact\": [{}, {}], \"errors\": [", i ? ", " : "",
                        number(check.exact.real()), number(check.exact.imag()));
    for (std::size_t j = 0; j < check.errors.size(); ++j) {
      json += (j ? ", " : "") + number(check.errors[j]);
    }
    json += fmt::format("], \"passed\": {}}}", check.passed ? "true" : "false");
  }
  json += fmt::format("], \"max_real_part\": {}, \"stable_part_abscissa\": {}, "
                      "\"spectrum_passed\": {}, \"failures\": [",
                      number(max_real_part), number(stable_part_abscissa),
                      spectrum_passed ? "true" : "false");
  for (std::size_t i = 0; i < failures.size(); ++i) {
    json += fmt::format("{}\"{}\"", i ? ", " : "", escape(failures[i]));
  }
  json += "]}\n";
  return json;
}

}  // namespace pdeode
