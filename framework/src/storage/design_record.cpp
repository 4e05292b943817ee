#include "pdeode/storage/design_record.h"

#include <fmt/format.h>

namespace pdeode {

namespace {

std::string FormatComplex(Complex z) {
  if (std::abs(z.imag()) < 1e-12 * std::max(1.0, std::abs(z))) return fmt::format("{:.7g}", z.real());
  return fmt::format("{:.7g}{:+.7g}i", z.real(), z.imag());
}

std::string FormatMatrix(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return "[]";
  std::string text = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    text += i ? "; " : "";
    for (Eigen::Index j = 0; j < m.cols(); ++j) text += fmt::format("{}{:.7g}", j ? ", " : "", m(i, j));
  }
  return text + "]";
}

std::string FormatEigenvalues(const Eigen::VectorXcd& values) {
  std::string text = "{";
  for (Eigen::Index i = 0; i < values.size(); ++i) text += (i ? ", " : "") + FormatComplex(values(i));
  return text + "}";
}

}  // namespace

void WriteVerificationGroup(H5File& file, const analysis::Verification& verification) {
  const std::string group = "/verification";
  file.WriteComplexVector(group + "/eigenvalues", verification.eigenvalues);
  const Eigen::Index k = static_cast<Eigen::Index>(verification.targets.size());
  Eigen::VectorXcd targets(k), nearest(k);
  Eigen::VectorXd distance(k), met(k);
  std::string what;
  for (Eigen::Index i = 0; i < k; ++i) {
    const auto& check = verification.targets[static_cast<std::size_t>(i)];
    targets(i) = check.target;
    nearest(i) = check.nearest;
    distance(i) = check.distance;
    met(i) = check.met ? 1.0 : 0.0;
    what += (what.empty() ? "" : "\n") + check.what;
  }
  file.WriteComplexVector(group + "/targets", targets);
  file.WriteComplexVector(group + "/nearest", nearest);
  file.WriteVector(group + "/distance", distance);
  file.WriteVector(group + "/met", met);
  file.SetAttribute(group, "verdict", verification.verdict);
  file.SetAttribute(group, "target_sources", what);
  file.SetAttribute(group, "spectral_abscissa", verification.spectral_abscissa);
  file.SetAttribute(group, "promised_abscissa", verification.promised_abscissa);
  file.SetAttribute(group, "pde_abscissa", verification.pde_abscissa);
  file.SetAttribute(group, "pde_part", verification.pde_what);
  file.SetAttribute(group, "tolerance", verification.tolerance);
  file.SetAttribute(group, "spectrum_method", verification.spectrum_method);
  std::string findings;
  for (const auto& finding : verification.findings) findings += (findings.empty() ? "" : "\n") + finding;
  file.SetAttribute(group, "findings", findings);
}

void WriteDesignGroup(H5File& file, const synthesis::SylvesterDesign& design) {
  const bool actuator = design.role == Role::kActuator;
  file.EnsureGroup("/design");
  file.WriteMatrix("/design/E", design.plant.E);
  file.WriteMatrix("/design/T", design.split.t);
  file.WriteMatrix("/design/E1", design.split.e1);
  file.WriteComplexVector("/design/eig_E1", design.split.eigenvalues1);
  file.WriteVector("/design/margin", design.margins.margins);
  if (actuator) {
    file.WriteMatrix("/design/PiB", design.PiB);
    file.WriteMatrix("/design/PiB_h", design.PiB_h);
    file.WriteMatrix("/design/K_w", design.K_w);
    file.WriteMatrix("/design/K_z", design.K_z);
  } else {
    file.WriteMatrix("/design/CPi", design.CPi);
    file.WriteMatrix("/design/CPi_h", design.PiB_h);
    file.WriteMatrix("/design/Pi2L", design.Pi2L);
  }
  file.WriteMatrix("/design/K", design.K);
  file.WriteMatrix("/design/L", design.L);
  file.WriteMatrix("/design/L_w", design.L_w);
  file.WriteComplexVector("/design/achieved_eigs_K", design.achieved_eigs_K);
  file.WriteComplexVector("/design/achieved_eigs_L", design.achieved_eigs_L);
  file.WriteMatrix("/design/Pi_h", design.Pi_h);
  file.SetAttribute("/design", "method", std::string(ToString(design.method)));
  file.SetAttribute("/design", "law", design.law);
  file.SetAttribute("/design", "type", std::string(ToString(design.type)));
  file.SetAttribute("/design", "role", std::string(ToString(design.role)));
  file.SetAttribute("/design", "projection_error_estimate", design.projection.error_estimate);
  file.SetAttribute("/design", "pi_relative_residual", design.pi_residual);
  file.SetAttribute("/design", "resolution", static_cast<std::int64_t>(design.resolution));
  file.SetAttribute("/design", "design_seconds", design.design_seconds);
  file.SetAttribute("/design", "gain_method_K", design.gain_method_K);
  file.SetAttribute("/design", "gain_method_L", design.gain_method_L);
  std::string warnings;
  for (const auto& warning : design.warnings) warnings += (warnings.empty() ? "" : "\n") + warning;
  file.SetAttribute("/design", "warnings", warnings);
}

std::string FormatDesignSummary(const synthesis::SylvesterDesign& design) {
  const bool actuator = design.role == Role::kActuator;
  std::string text;
  text += fmt::format("design: {}, {} ({} cascade)\n", ToString(design.method), ToString(design.type),
                      ToString(design.role));
  if (design.method == DesignMethod::kBackstepping) {
    text += fmt::format("  law                {}\n", design.law);
    text += fmt::format("  sigma(E1)          {}\n", FormatEigenvalues(design.split.eigenvalues1));
    if (actuator) {
      text += fmt::format("  K on w1 ({})   {}\n", design.gain_method_K, FormatMatrix(design.K));
      text += fmt::format("  sigma(E + F K)     {}\n", FormatEigenvalues(design.achieved_eigs_K));
      text += fmt::format("  law: u = K_w w + K_z z, K_w = {}, |K_z| = {:.6g} (N = {})\n",
                          FormatMatrix(design.K_w), design.K_z.norm(), design.K_z.cols());
    }
    if (design.role == Role::kSensor) {
      text += fmt::format("  L on w1 ({})   {}\n", design.gain_method_L, FormatMatrix(design.L.transpose()));
      text += fmt::format("  sigma(E - L_bs G)  {}   (L_bs = -T [L; 0], bs.md sign)\n",
                          FormatEigenvalues(design.achieved_eigs_L));
      text += fmt::format("  injection: ODE {} , |PDE| = {:.6g}\n", FormatMatrix(design.L_w.transpose()),
                          design.Pi2L.norm());
    } else if (design.L_w.size() > 0) {
      text += fmt::format("  L ({})   {}\n", design.gain_method_L, FormatMatrix(design.L_w.transpose()));
      text += fmt::format("  sigma(E + L G)  {}\n", FormatEigenvalues(design.achieved_eigs_L));
    }
    for (const auto& warning : design.warnings) text += "  note: " + warning + "\n";
    text += fmt::format("  design time {:.3f} s\n", design.design_seconds);
    return text;
  }
  text += fmt::format("  plant after moving unstable PDE modes: n = {} ({} moved)\n",
                      design.plant.E.rows(), design.plant.E.rows() - design.plant.original_states);
  text += fmt::format("  sigma(E1)          {}\n", FormatEigenvalues(design.split.eigenvalues1));
  text += fmt::format("  PBH margins        {}\n", FormatMatrix(design.margins.margins.transpose()));
  if (actuator) {
    text += fmt::format("  PiB1 (exact)       {}   (contour error estimate {:.1e})\n",
                        FormatMatrix(design.PiB.transpose()), design.projection.error_estimate);
    text += fmt::format("  Pi_h B_h (N = {})  {}   (Sylvester residual {:.1e})\n", design.resolution,
                        FormatMatrix(design.PiB_h.transpose()), design.pi_residual);
    text += fmt::format("  K ({})   {}\n", design.gain_method_K, FormatMatrix(design.K));
    text += fmt::format("  sigma(E1 + (PiB1 + J1) K)  {}\n", FormatEigenvalues(design.achieved_eigs_K));
  } else {
    text += fmt::format("  C1Pi (exact)       {}   (contour error estimate {:.1e})\n",
                        FormatMatrix(design.CPi), design.projection.error_estimate);
    text += fmt::format("  C_h Pi_h (N = {})  {}   (Sylvester residual {:.1e})\n", design.resolution,
                        FormatMatrix(design.PiB_h), design.pi_residual);
  }
  if (design.L.size() > 0) {
    text += fmt::format("  L ({})   {}\n", design.gain_method_L, FormatMatrix(design.L.transpose()));
    text += fmt::format("  sigma({})  {}\n", actuator ? "E + L G" : "E1 + L (C1Pi + J1)",
                        FormatEigenvalues(design.achieved_eigs_L));
  }
  for (const auto& warning : design.warnings) text += "  warning: " + warning + "\n";
  text += fmt::format("  design time {:.3f} s\n", design.design_seconds);
  return text;
}

}  // namespace pdeode
