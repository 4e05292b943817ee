#include "pdeode/storage/design_record.h"

#include <fmt/format.h>

#include "pdeode/storage/run_file.h"

namespace pdeode {

void WriteVerificationGroup(H5File& file, const analysis::Verification& verification) {
  const std::string group = run_layout::kVerification;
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

namespace {

/// The method's record written as datasets and attributes of /design.
class DesignGroupSink final : public synthesis::RecordSink {
 public:
  explicit DesignGroupSink(H5File& file) : file_(file) {}
  void Matrix(const std::string& name, const Eigen::MatrixXd& value) override { file_.WriteMatrix(Path(name), value); }
  void Vector(const std::string& name, const Eigen::VectorXd& value) override { file_.WriteVector(Path(name), value); }
  void Eigenvalues(const std::string& name, const Eigen::VectorXcd& value) override {
    file_.WriteComplexVector(Path(name), value);
  }
  void Text(const std::string& name, const std::string& value) override { file_.SetAttribute(kGroup, name, value); }
  void Real(const std::string& name, double value) override { file_.SetAttribute(kGroup, name, value); }
  void Integer(const std::string& name, std::int64_t value) override { file_.SetAttribute(kGroup, name, value); }

 private:
  static constexpr const char* kGroup = run_layout::kDesign;
  static std::string Path(const std::string& name) { return std::string(kGroup) + "/" + name; }
  H5File& file_;
};

}  // namespace

void WriteDesignGroup(H5File& file, const synthesis::DesignResult& design) {
  const char* group = run_layout::kDesign;
  file.EnsureGroup(group);
  file.SetAttribute(group, "method", design.method);
  file.SetAttribute(group, "law", design.law);
  file.SetAttribute(group, "type", std::string(ToString(design.type)));
  file.SetAttribute(group, "role", std::string(ToString(design.role)));
  file.SetAttribute(group, "resolution", static_cast<std::int64_t>(design.resolution));
  file.SetAttribute(group, "design_seconds", design.design_seconds);
  std::string warnings;
  for (const auto& warning : design.warnings) warnings += (warnings.empty() ? "" : "\n") + warning;
  file.SetAttribute(group, "warnings", warnings);
  if (design.record) {
    DesignGroupSink sink(file);
    design.record->Store(sink);
  }
}

}  // namespace pdeode
