#include "pdeode/storage/design_record.h"

#include <fmt/format.h>

#include "design_checksum.h"

#include "pdeode/storage/run_file.h"
#include "pdeode/storage/sparse_dataset.h"
#include "pdeode/storage/stored_design.h"
#include "pdeode/storage/text_lines.h"

namespace pdeode {

void WriteVerificationGroup(H5File& file, const analysis::Verification& verification) {
  const std::string group = run_layout::kVerification;
  file.WriteComplexVector(group + "/eigenvalues", verification.eigenvalues);
  const Eigen::Index k = static_cast<Eigen::Index>(verification.targets.size());
  Eigen::VectorXcd targets(k), nearest(k);
  Eigen::VectorXd distance(k), met(k);
  std::vector<std::string> what;
  for (Eigen::Index i = 0; i < k; ++i) {
    const auto& check = verification.targets[static_cast<std::size_t>(i)];
    targets(i) = check.target;
    nearest(i) = check.nearest;
    distance(i) = check.distance;
    met(i) = check.met ? 1.0 : 0.0;
    what.push_back(check.what);
  }
  file.WriteComplexVector(group + "/targets", targets);
  file.WriteComplexVector(group + "/nearest", nearest);
  file.WriteVector(group + "/distance", distance);
  file.WriteVector(group + "/met", met);
  file.SetAttribute(group, "verdict", verification.verdict);
  file.SetAttribute(group, "target_sources", JoinLines(what));
  file.SetAttribute(group, "spectral_abscissa", verification.spectral_abscissa);
  file.SetAttribute(group, "promised_abscissa", verification.promised_abscissa);
  file.SetAttribute(group, "pde_abscissa", verification.pde_abscissa);
  file.SetAttribute(group, "pde_part", verification.pde_what);
  file.SetAttribute(group, "tolerance", verification.tolerance);
  file.SetAttribute(group, "spectrum_method", verification.spectrum_method);
  file.SetAttribute(group, "findings", JoinLines(verification.findings));
  if (!verification.regulation.empty()) {
    // Regulation: T(i ω_k) from the exogenous signals to e (analysis/regulation_check.h).
    const Eigen::Index count = static_cast<Eigen::Index>(verification.regulation.size());
    Eigen::VectorXd omega(count), norm(count), relative(count);
    for (Eigen::Index i = 0; i < count; ++i) {
      const auto& transfer = verification.regulation[static_cast<std::size_t>(i)];
      omega(i) = transfer.omega;
      norm(i) = transfer.norm;
      relative(i) = transfer.relative;
    }
    file.WriteVector(group + "/regulation_frequencies", omega);
    file.WriteVector(group + "/regulation_transfer", norm);
    file.WriteVector(group + "/regulation_transfer_relative", relative);
  }
}

namespace {

/// The method's record written as datasets and attributes of /design. Each entry's name and
/// kind are listed in the attribute `record_entries` ("name kind" lines), so the record reads
/// back as it was stored (storage/stored_design.h).
class DesignGroupSink final : public synthesis::RecordSink {
 public:
  explicit DesignGroupSink(H5File& file) : file_(file) {}
  void Matrix(const std::string& name, const Eigen::MatrixXd& value) override {
    file_.WriteMatrix(Path(name), value);
    List(name, "matrix");
  }
  void Vector(const std::string& name, const Eigen::VectorXd& value) override {
    file_.WriteVector(Path(name), value);
    List(name, "vector");
  }
  void Eigenvalues(const std::string& name, const Eigen::VectorXcd& value) override {
    file_.WriteComplexVector(Path(name), value);
    List(name, "eigenvalues");
  }
  void Text(const std::string& name, const std::string& value) override {
    file_.SetAttribute(kGroup, name, value);
    List(name, "text");
  }
  void Real(const std::string& name, double value) override {
    file_.SetAttribute(kGroup, name, value);
    List(name, "real");
  }
  void Integer(const std::string& name, std::int64_t value) override {
    file_.SetAttribute(kGroup, name, value);
    List(name, "integer");
  }
  const std::string& entries() const { return entries_; }

 private:
  static constexpr const char* kGroup = run_layout::kDesign;
  static std::string Path(const std::string& name) { return std::string(kGroup) + "/" + name; }
  void List(const std::string& name, const char* kind) { entries_ += (entries_.empty() ? "" : "\n") + name + " " + kind; }
  H5File& file_;
  std::string entries_;
};

/// /design/realization: the linear system the closed loop is built from (synthesis/realization.h).
void WriteRealization(H5File& file, const synthesis::ControllerRealization& realization) {
  const std::string group = stored_design::kRealization;
  file.EnsureGroup(group);
  file.SetAttribute(group, "output", std::string(stored_design::ToString(realization.output)));
  file.SetAttribute(group, "law", realization.law);
  // A = A_sparse + A_left A_right: the low-rank part is stored factored (an observer's gains).
  WriteSparseMatrix(file, group + "/A", realization.A.sparse);
  if (realization.A.rank() > 0) {
    WriteSparseMatrix(file, group + "/A_left", realization.A.left);
    WriteSparseMatrix(file, group + "/A_right", realization.A.right);
  }
  WriteSparseMatrix(file, group + "/C", realization.C);
  std::vector<std::string> blocks;
  for (const auto& block : realization.blocks) blocks.push_back(fmt::format("{} {} {}", block.name, block.offset, block.size));
  file.SetAttribute(group, "blocks", JoinLines(blocks));
  file.SetAttribute(group, "inputs", static_cast<std::int64_t>(realization.inputs.size()));
  for (std::size_t i = 0; i < realization.inputs.size(); ++i) {
    const std::string input = fmt::format("{}/input_{}", group, i);
    file.EnsureGroup(input);
    file.SetAttribute(input, "signal", std::string(synthesis::ToString(realization.inputs[i].signal)));
    WriteSparseMatrix(file, input + "/B", realization.inputs[i].B);
    WriteSparseMatrix(file, input + "/D", realization.inputs[i].D);
  }
}

/// /design/promise: what the verification checks the loop against (analysis/verification.h).
void WritePromise(H5File& file, const synthesis::DesignPromise& promise) {
  const std::string group = stored_design::kPromise;
  file.EnsureGroup(group);
  Eigen::VectorXcd targets(static_cast<Eigen::Index>(promise.targets.size()));
  std::vector<std::string> sources;
  for (std::size_t i = 0; i < promise.targets.size(); ++i) {
    targets(static_cast<Eigen::Index>(i)) = promise.targets[i].value;
    sources.push_back(promise.targets[i].what);
  }
  file.WriteComplexVector(group + "/targets", targets);
  file.SetAttribute(group, "target_sources", JoinLines(sources));
  file.SetAttribute(group, "pde_abscissa", promise.pde_abscissa);
  file.SetAttribute(group, "pde_part", promise.pde_what);
  file.SetAttribute(group, "agreements", static_cast<std::int64_t>(promise.agreements.size()));
  for (std::size_t i = 0; i < promise.agreements.size(); ++i) {
    const auto& agreement = promise.agreements[i];
    const std::string path = fmt::format("{}/agreement_{}", group, i);
    file.WriteMatrix(path + "/exact", agreement.exact);
    file.WriteMatrix(path + "/discrete", agreement.discrete);
    file.SetAttribute(path, "what", agreement.what);
    file.SetAttribute(path, "hint", agreement.hint);
  }
}

/// /design/made_for: one attribute per key path, their order in `keys`.
void WriteMadeFor(H5File& file, const synthesis::DesignMadeFor& made_for) {
  const std::string group = stored_design::kMadeFor;
  file.EnsureGroup(group);
  std::vector<std::string> keys;
  for (const auto& [key, value] : made_for) {
    file.SetAttribute(group, key, value);
    keys.push_back(key);
  }
  file.SetAttribute(group, "keys", JoinLines(keys));
}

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
  file.SetAttribute(group, "warnings", JoinLines(design.warnings));
  DesignGroupSink sink(file);
  if (design.record) design.record->Store(sink);
  file.SetAttribute(group, "record_entries", sink.entries());
  file.SetAttribute(group, "record_summary", design.record ? design.record->Summary() : std::string());
  WriteRealization(file, design.realization);
  WritePromise(file, design.promise);
  if (!design.made_for.empty()) WriteMadeFor(file, design.made_for);
  file.SetAttribute(group, "payload_checksum", storage_detail::DesignChecksum(design));
}

}  // namespace pdeode
