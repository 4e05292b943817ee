#include "pdeode/storage/stored_design.h"

#include <fmt/format.h>

#include "design_checksum.h"
#include "isolated_read.h"

#include <sstream>
#include <variant>

#include "pdeode/core/error.h"
#include "pdeode/core/memory.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/storage/sparse_dataset.h"
#include "pdeode/storage/text_lines.h"

namespace pdeode::stored_design {

namespace {

using synthesis::ControllerRealization;

Eigen::VectorXcd ReadComplexVector(const H5File& file, const std::string& path) {
  const Eigen::MatrixXd pairs = file.ReadMatrix(path);
  if (pairs.size() == 0) return {};
  if (pairs.cols() != 2) throw IoError(fmt::format("{}: {}: expected (n, 2) complex pairs", file.path().string(), path));
  Eigen::VectorXcd values(pairs.rows());
  for (Eigen::Index i = 0; i < pairs.rows(); ++i) values(i) = Complex(pairs(i, 0), pairs(i, 1));
  return values;
}

/// A method's record as stored: replayed entry by entry into any sink, its summary as printed.
class StoredRecord final : public synthesis::DesignRecord {
 public:
  using Value = std::variant<Eigen::MatrixXd, Eigen::VectorXd, Eigen::VectorXcd, std::string, double, std::int64_t>;
  std::string Summary() const override { return summary_; }
  void Store(synthesis::RecordSink& sink) const override {
    for (const auto& [name, value] : entries_) {
      if (const auto* m = std::get_if<Eigen::MatrixXd>(&value)) sink.Matrix(name, *m);
      if (const auto* v = std::get_if<Eigen::VectorXd>(&value)) sink.Vector(name, *v);
      if (const auto* e = std::get_if<Eigen::VectorXcd>(&value)) sink.Eigenvalues(name, *e);
      if (const auto* t = std::get_if<std::string>(&value)) sink.Text(name, *t);
      if (const auto* r = std::get_if<double>(&value)) sink.Real(name, *r);
      if (const auto* i = std::get_if<std::int64_t>(&value)) sink.Integer(name, *i);
    }
  }
  std::string summary_;
  std::vector<std::pair<std::string, Value>> entries_;
};

std::shared_ptr<const synthesis::DesignRecord> ReadRecord(const H5File& file, std::int64_t max_values) {
  const std::string group = run_layout::kDesign;
  auto record = std::make_shared<StoredRecord>();
  record->summary_ = file.GetStringAttribute(group, "record_summary");
  for (const auto& line : SplitLines(file.GetStringAttribute(group, "record_entries"))) {
    const auto space = line.rfind(' ');
    if (space == std::string::npos) throw IoError(fmt::format("{}: /design: bad record entry '{}'", file.path().string(), line));
    const std::string name = line.substr(0, space);
    const std::string kind = line.substr(space + 1);
    const std::string path = group + "/" + name;
    if (kind == "matrix" || kind == "vector" || kind == "eigenvalues") {
      if (file.ElementCount(path) > max_values) {
        throw IoError(fmt::format("{}: {}: {} values, more than a design of this scenario has", file.path().string(), path,
                                  file.ElementCount(path)));
      }
    }
    StoredRecord::Value value;
    if (kind == "matrix") {
      value = file.ReadMatrix(path);
    } else if (kind == "vector") {
      value = Eigen::VectorXd(file.ReadMatrix(path).reshaped());
    } else if (kind == "eigenvalues") {
      value = ReadComplexVector(file, path);
    } else if (kind == "text") {
      value = file.GetStringAttribute(group, name);
    } else if (kind == "real") {
      value = file.GetRealAttribute(group, name);
    } else if (kind == "integer") {
      value = file.GetIntegerAttribute(group, name);
    } else {
      throw IoError(fmt::format("{}: /design: record entry '{}' of unknown kind '{}'", file.path().string(), name, kind));
    }
    record->entries_.emplace_back(name, std::move(value));
  }
  return record;
}

ControllerRealization ReadRealization(const H5File& file, std::int64_t max_states) {
  const std::string group = kRealization;
  const std::int64_t max_nonzeros = max_states * 1024;  // a dense row or column per input or output, and more
  ControllerRealization realization;
  const std::string output = file.GetStringAttribute(group, "output");
  if (output == ToString(ControllerRealization::Output::kControl)) {
    realization.output = ControllerRealization::Output::kControl;
  } else if (output == ToString(ControllerRealization::Output::kPlantEstimate)) {
    realization.output = ControllerRealization::Output::kPlantEstimate;
  } else {
    throw IoError(fmt::format("{}: {}: unknown output '{}'", file.path().string(), group, output));
  }
  realization.law = file.GetStringAttribute(group, "law");
  realization.A = numerics::SparsePlusLowRank(ReadSparseMatrix(file, group + "/A", max_nonzeros, max_states));
  if (file.Exists(group + "/A_left") || file.Exists(group + "/A_right")) {
    realization.A.left = ReadSparseMatrix(file, group + "/A_left", max_nonzeros, max_states);
    realization.A.right = ReadSparseMatrix(file, group + "/A_right", max_nonzeros, max_states);
  }
  realization.C = ReadSparseMatrix(file, group + "/C", max_nonzeros, max_states);
  for (const auto& line : SplitLines(file.GetStringAttribute(group, "blocks"))) {
    std::istringstream fields(line);
    synthesis::StateBlock block;
    if (!(fields >> block.name >> block.offset >> block.size) || block.offset < 0 || block.size < 0 ||
        block.offset + block.size > realization.A.rows()) {
      throw IoError(fmt::format("{}: {}: bad state block '{}'", file.path().string(), group, line));
    }
    realization.blocks.push_back(block);
  }
  const std::int64_t inputs = file.GetIntegerAttribute(group, "inputs");
  if (!(inputs >= 0 && inputs <= 3)) throw IoError(fmt::format("{}: {}: {} inputs", file.path().string(), group, inputs));
  for (int i = 0; i < static_cast<int>(inputs); ++i) {
    const std::string input = fmt::format("{}/input_{}", group, i);
    const std::string signal = file.GetStringAttribute(input, "signal");
    synthesis::RealizationInput port;
    bool known = false;
    for (const auto candidate : {synthesis::Signal::kCascadeState, synthesis::Signal::kMeasurement,
                                 synthesis::Signal::kPlantInput}) {
      if (signal == synthesis::ToString(candidate)) {
        port.signal = candidate;
        known = true;
      }
    }
    if (!known) throw IoError(fmt::format("{}: {}: unknown signal '{}'", file.path().string(), input, signal));
    port.B = ReadSparseMatrix(file, input + "/B", max_nonzeros, max_states);
    port.D = ReadSparseMatrix(file, input + "/D", max_nonzeros, max_states);
    realization.inputs.push_back(std::move(port));
  }
  // The interconnection (simulation/closed_loop.h) checks every size against the cascade; these
  // are the realization's own.
  const auto& a = realization.A;
  const bool consistent = a.rows() == a.cols() && realization.C.cols() == a.rows() && a.left.rows() == a.rows() &&
                          a.right.cols() == a.cols() && a.left.cols() == a.right.rows();
  bool ports = true;
  for (const auto& port : realization.inputs) {
    ports = ports && port.B.rows() == realization.A.rows() && port.D.rows() == realization.C.rows() &&
            port.B.cols() == port.D.cols();
  }
  if (!consistent || !ports) throw IoError(fmt::format("{}: {}: the matrices' sizes do not fit together", file.path().string(), group));
  return realization;
}

synthesis::DesignPromise ReadPromise(const H5File& file, std::int64_t max_values) {
  const std::string group = kPromise;
  synthesis::DesignPromise promise;
  if (file.ElementCount(group + "/targets") > max_values) {
    throw IoError(fmt::format("{}: {}/targets: too many targets", file.path().string(), group));
  }
  const Eigen::VectorXcd targets = ReadComplexVector(file, group + "/targets");
  const auto sources = SplitLines(file.GetStringAttribute(group, "target_sources"));
  if (static_cast<Eigen::Index>(sources.size()) != targets.size()) {
    throw IoError(fmt::format("{}: {}: {} targets but {} sources", file.path().string(), group, targets.size(), sources.size()));
  }
  for (Eigen::Index i = 0; i < targets.size(); ++i) promise.targets.push_back({targets(i), sources[static_cast<std::size_t>(i)]});
  promise.pde_abscissa = file.GetRealAttribute(group, "pde_abscissa");
  promise.pde_what = file.GetStringAttribute(group, "pde_part");
  const std::int64_t agreements = file.GetIntegerAttribute(group, "agreements");
  if (!(agreements >= 0 && agreements <= 64)) throw IoError(fmt::format("{}: {}: {} agreements", file.path().string(), group, agreements));
  for (int i = 0; i < static_cast<int>(agreements); ++i) {
    const std::string path = fmt::format("{}/agreement_{}", group, i);
    if (file.ElementCount(path + "/exact") > max_values || file.ElementCount(path + "/discrete") > max_values) {
      throw IoError(fmt::format("{}: {}: too large", file.path().string(), path));
    }
    promise.agreements.push_back({file.GetStringAttribute(path, "what"), file.ReadMatrix(path + "/exact"),
                                  file.ReadMatrix(path + "/discrete"), file.GetStringAttribute(path, "hint")});
  }
  return promise;
}

synthesis::DesignMadeFor ReadMadeFor(const H5File& file) {
  synthesis::DesignMadeFor made_for;
  for (const auto& key : SplitLines(file.GetStringAttribute(kMadeFor, "keys"))) {
    made_for.emplace_back(key, file.GetStringAttribute(kMadeFor, key));
  }
  return made_for;
}

}  // namespace

const char* ToString(ControllerRealization::Output output) {
  return output == ControllerRealization::Output::kControl ? "control" : "plant_estimate";
}

namespace {

synthesis::DesignResult ReadHere(const std::filesystem::path& path, const synthesis::DesignMadeFor& made_for,
                                 std::int64_t max_states) {
  const H5File file(path, H5File::Mode::kReadOnly);
  if (!file.Exists(run_layout::kDesign)) {
    throw InputError(fmt::format("--design {}: the file has no /design group (an open-loop run, or not a pdeode file)",
                                 path.string()));
  }
  if (!file.Exists(kRealization) || !file.Exists(kMadeFor)) {
    throw InputError(fmt::format("--design {}: the design's realization is not stored (a file from a pdeode before "
                                 "0.1.0's stored designs); make it again with `pdeode design -o`",
                                 path.string()));
  }
  // A record's largest entries are a few rows or columns along the PDE (Pi_h, K_z, L_z): no entry
  // of a design of this scenario holds more than 256 values per state.
  const std::int64_t max_values = (max_states + 64) * 256;
  const std::string group = run_layout::kDesign;
  synthesis::DesignResult design;
  design.method = file.GetStringAttribute(group, "method");
  design.law = file.GetStringAttribute(group, "law");
  const std::string role = file.GetStringAttribute(group, "role");
  design.role = role == ToString(Role::kSensor) ? Role::kSensor : Role::kActuator;
  const std::string type = file.GetStringAttribute(group, "type");
  for (const auto candidate : {DesignType::kState, DesignType::kOutput, DesignType::kObserver}) {
    if (type == ToString(candidate)) design.type = candidate;
  }
  const std::int64_t resolution = file.GetIntegerAttribute(group, "resolution");
  if (resolution < 1 || resolution > kMaxResolution) {
    throw IoError(fmt::format("{}: {}: resolution {} (expected 1 to {})", file.path().string(), group, resolution,
                              kMaxResolution));
  }
  design.resolution = static_cast<int>(resolution);
  design.design_seconds = file.GetRealAttribute(group, "design_seconds");
  design.warnings = SplitLines(file.GetStringAttribute(group, "warnings"));
  design.made_for = ReadMadeFor(file);
  if (const std::string difference = FirstDifference(design.made_for, made_for); !difference.empty()) {
    throw InputError(fmt::format("--design {}: {} (a stored design is reused only for the plugin, PDE, plant and "
                                 "design section it was made for)",
                                 path.string(), difference));
  }
  if (!file.HasAttribute(group, "payload_checksum")) {
    throw InputError(fmt::format("--design {}: the design has no payload_checksum (a file from an earlier pdeode, "
                                 "or a damaged one); make it again with `pdeode design -o`",
                                 path.string()));
  }
  const std::string stored_checksum = file.GetStringAttribute(group, "payload_checksum");
  design.realization = ReadRealization(file, max_states);
  design.promise = ReadPromise(file, max_values);
  design.record = ReadRecord(file, max_values);
  if (const std::string checksum = storage_detail::DesignChecksum(design); checksum != stored_checksum) {
    throw IoError(fmt::format("--design {}: the design reads back with checksum {}, but {} was stored: the file "
                              "is damaged; make it again with `pdeode design -o`",
                              path.string(), checksum, stored_checksum));
  }
  return design;
}

}  // namespace

synthesis::DesignResult Read(const std::filesystem::path& path, const synthesis::DesignMadeFor& made_for,
                             std::int64_t max_states) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(fmt::format("--design {}: no such file", path.string()));
  }
  // A damaged file can make libhdf5 itself crash or loop before any check here sees a value: the
  // file is read once in a child process, and only a file that read back whole there (the same
  // library, the same bytes) is read again here.
  const auto probe = storage_detail::RunIsolated(
      [&]() -> std::string {
        try {
          ReadHere(path, made_for, max_states);
          return "ok";
        } catch (const InputError& error) {
          return std::string("I") + error.what();
        } catch (const std::exception& error) {
          return std::string("O") + error.what();
        }
      },
      std::chrono::seconds(120));
  if (!probe.ok) throw IoError(fmt::format("--design {}: {}", path.string(), probe.failure));
  if (probe.payload != "ok") {
    const std::string message = probe.payload.empty() ? "the design could not be read" : probe.payload.substr(1);
    if (!probe.payload.empty() && probe.payload[0] == 'I') throw InputError(message);
    throw IoError(message);
  }
  return ReadHere(path, made_for, max_states);
}

std::string FirstDifference(const synthesis::DesignMadeFor& stored, const synthesis::DesignMadeFor& expected) {
  for (const auto& [key, value] : expected) {
    std::string found = "(not recorded)";
    for (const auto& [stored_key, stored_value] : stored) {
      if (stored_key == key) found = stored_value;
    }
    if (found != value) return fmt::format("{}: the design was made for {}; the scenario has {}", key, found, value);
  }
  return "";
}

}  // namespace pdeode::stored_design
