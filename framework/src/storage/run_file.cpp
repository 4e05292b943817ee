#include "pdeode/storage/run_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <hdf5.h>

#include <chrono>
#include <sstream>

#include "pdeode/core/error.h"
#include "pdeode/core/version.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/storage/design_record.h"
#include "pdeode/storage/h5_handle.h"
#include "pdeode/storage/text_lines.h"
#include "isolated_read.h"

namespace pdeode {

namespace {

// H5File has no group listing, so the few C calls a batch needs beyond it live here.
using Id = H5Handle;

/// A string attribute (variable- or fixed-length) of the object `object`, or `fallback` when it
/// is absent or not a string.
std::string StringAttribute(hid_t file, const char* object, const char* name, const std::string& fallback = "") {
  if (H5Aexists_by_name(file, object, name, H5P_DEFAULT) <= 0) return fallback;
  Id attribute(H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attribute.valid()) return fallback;
  Id type(H5Aget_type(attribute.get()), H5Tclose);
  std::string value;
  return ReadStringAttribute(attribute.get(), type.get(), &value) ? value : fallback;
}

std::string RootString(hid_t file, const char* name) { return StringAttribute(file, run_layout::kRoot, name); }

herr_t CollectDatasetName(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

/// Reads the last row of a 1-D, 2-D or (a plate's profile) 3-D dataset ("" when it reads): the
/// last chunk written is the one a full disk loses. (Integer index coordinates are read as
/// doubles; HDF5 converts.)
std::string LastRowUnreadable(hid_t dataset, const std::string& path) {
  Id space(H5Dget_space(dataset), H5Sclose);
  hsize_t dims[3] = {0, 1, 1};
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 1 || rank > 3 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0) {
    return path + " has no readable extent";
  }
  const hsize_t width = dims[1] * dims[2];
  if (dims[0] == 0 || width == 0) return "";
  const hsize_t start[3] = {dims[0] - 1, 0, 0};
  const hsize_t count[3] = {1, dims[1], dims[2]};
  Id memory(H5Screate_simple(rank, count, nullptr), H5Sclose);
  std::vector<double> row(width);
  if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
      H5Dread(dataset, H5T_NATIVE_DOUBLE, memory.get(), space.get(), H5P_DEFAULT, row.data()) < 0) {
    return path + " does not read back";
  }
  return "";
}

/// The extent of a dataset's axes (empty when it has none that can be read).
std::vector<hsize_t> Extent(hid_t dataset) {
  Id space(H5Dget_space(dataset), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 1 || rank > 3) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) return {};
  return dims;
}

/// What of the group `path` does not read back, recursively ("" when everything does). In a group
/// with a time axis `t` (/trajectory, /trajectory/z), every dataset of two or more axes has a row
/// per time: a complete run's datasets are as long as its time axis.
std::string UnreadableGroup(hid_t file, const std::string& path) {
  Id group(H5Gopen2(file, path.c_str(), H5P_DEFAULT), H5Gclose);
  if (!group.valid()) return path + " cannot be opened";
  std::vector<std::string> names;
  hsize_t index = 0;
  if (H5Literate(group.get(), H5_INDEX_NAME, H5_ITER_INC, &index, CollectDatasetName, &names) < 0) {
    return path + " cannot be listed";
  }
  const bool timed = std::find(names.begin(), names.end(), "t") != names.end();
  if (path == run_layout::kTrajectory && !timed) return path + " has no time axis t";
  hsize_t times = 0;
  if (timed) {
    Id t(H5Dopen2(file, (path + "/t").c_str(), H5P_DEFAULT), H5Dclose);
    const auto extent = t.valid() ? Extent(t.get()) : std::vector<hsize_t>{};
    // Layout 1 stored t as (T, 1); pdeode still reads it.
    if (extent.empty() || extent.size() > 2 || (extent.size() == 2 && extent[1] != 1)) {
      return path + "/t is not a time axis";
    }
    times = extent[0];
  }
  for (const auto& name : names) {
    const std::string child = path + "/" + name;
    H5O_info_t info;
    if (H5Oget_info_by_name(file, child.c_str(), &info, H5P_DEFAULT) < 0) {
      return child + " cannot be opened";
    }
    if (info.type == H5O_TYPE_GROUP) {
      const std::string inner = UnreadableGroup(file, child);
      if (!inner.empty()) return inner;
      continue;
    }
    Id dataset(H5Dopen2(file, child.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) return child + " cannot be opened";
    if (const auto extent = Extent(dataset.get()); timed && name != "t" && extent.size() >= 2 && extent[0] != times) {
      return fmt::format("{} has {} rows for the {} output times", child, extent[0], times);
    }
    const std::string row = LastRowUnreadable(dataset.get(), child);
    if (!row.empty()) return row;
  }
  return "";
}

/// What of a complete file's data does not read back ("" when everything does): the last row of
/// every /trajectory dataset, and the /metrics group.
std::string UnreadableData(hid_t file) {
  if (H5Lexists(file, run_layout::kTrajectory, H5P_DEFAULT) <= 0) return "it has no /trajectory";
  const std::string trajectory = UnreadableGroup(file, run_layout::kTrajectory);
  if (!trajectory.empty()) return trajectory;
  if (H5Lexists(file, run_layout::kMetrics, H5P_DEFAULT) <= 0) return "it has no /metrics";
  Id metrics(H5Gopen2(file, run_layout::kMetrics, H5P_DEFAULT), H5Gclose);
  if (!metrics.valid()) return "/metrics cannot be opened";
  return "";
}

herr_t CollectScalar(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto& metrics = *static_cast<std::vector<std::pair<std::string, double>>*>(data);
  Id dataset(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) return 0;  // a subgroup or something else: not a metric
  Id space(H5Dget_space(dataset.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return 0;
  double value = 0.0;
  if (H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) < 0) return 0;
  metrics.emplace_back(name, value);
  return 0;
}


struct QuietHdf5 {
  QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }  // pdeode reports errors itself
};

}  // namespace

std::string run_layout::Trajectory(const std::string& name) { return std::string(kTrajectory) + "/" + name; }
std::string run_layout::Metric(const std::string& name) { return std::string(kMetrics) + "/" + name; }

void PrepareOutputPath(const std::filesystem::path& output, bool force) {
  std::error_code error;
  const auto status = std::filesystem::status(output, error);
  // Too long, a loop of links, no permission; a file where a folder should be is named below.
  if (error && error != std::errc::no_such_file_or_directory && error != std::errc::not_a_directory) {
    throw InputError(fmt::format("{}: {}", output.string(), error.message()));
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(fmt::format("{}: is a folder; name a file in it (e.g. {})", output.string(),
                                 (output / "run.h5").string()));
  }
  if (std::filesystem::exists(status) && !force) {
    throw InputError(fmt::format("{}: output file exists; use --force to overwrite it", output.string()));
  }
  const std::filesystem::path folder = output.parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder, error)) {
    std::filesystem::create_directories(folder, error);
    if (error) {
      throw InputError(fmt::format("{}: cannot create the folder {} ({})", output.string(), folder.string(),
                                   error.message()));
    }
  }
}

RunFileWriter::RunFileWriter(const std::filesystem::path& file, bool overwrite, const RunHeader& header)
    : file_(file, overwrite ? H5File::Mode::kTruncate : H5File::Mode::kCreateNew),
      time_unit_(header.time_unit),
      x_unit_(header.x_unit),
      y_unit_(header.y_unit) {
  const std::string overrides = JoinLines(header.overrides);
  file_.SetAttribute(run_layout::kRoot, run_layout::kStatus, std::string("running"));
  file_.SetRowCompression(header.compress);
  try {
    file_.SetAttribute(run_layout::kRoot, "pdeode_version", std::string(kVersion));
    file_.SetAttribute(run_layout::kRoot, "layout_version", run_layout::kLayoutVersion);
    file_.SetAttribute(run_layout::kRoot, "scenario_yaml", header.scenario_yaml);
    file_.SetAttribute(run_layout::kRoot, "scenario_file", header.scenario_file);
    file_.SetAttribute(run_layout::kRoot, "scenario_name", header.scenario_name);
    file_.SetAttribute(run_layout::kRoot, "overrides", overrides);
    file_.SetAttribute(run_layout::kRoot, "plugin", header.plugin);
    if (!header.integrator.empty()) file_.SetAttribute(run_layout::kRoot, "integrator", header.integrator);
    if (header.integrator_step > 0) file_.SetAttribute(run_layout::kRoot, "integrator_step", header.integrator_step);
  } catch (const std::exception& error) {
    MarkFailed(error.what());  // e.g. a scenario text larger than an HDF5 attribute holds
    throw;
  }
}

void RunFileWriter::WriteDesign(const synthesis::DesignResult& design) { WriteDesignGroup(file_, design); }

void RunFileWriter::WriteVerification(const analysis::Verification& verification) {
  WriteVerificationGroup(file_, verification);
}

std::vector<int> StoredNodes::RowShape() const {
  if (axes.size() == 2) return {static_cast<int>(axes[1].size()), static_cast<int>(axes[0].size())};
  return {static_cast<int>(index.size())};
}

void RunFileWriter::WriteGrid(const StoredNodes& nodes, std::int64_t plugin_nodes, bool with_index) {
  if (!nodes.axes.empty()) file_.WriteVector(run_layout::kGridX, nodes.axes[0]);
  if (nodes.axes.size() == 2) file_.WriteVector(run_layout::kGridY, nodes.axes[1]);
  if (with_index) file_.WriteIndexVector(run_layout::kGridNodeIndex, nodes.index);
  file_.SetAttribute(run_layout::kGrid, "plugin_nodes", plugin_nodes);
}

namespace {
/// CF attributes: `long_name` always; `units` where pdeode knows it (the axes). The signals' units
/// (w, u, y, z) are the user's model's, which pdeode is not told: they get none rather than a guess.
void Describe(H5File& file, const std::string& path, const std::string& long_name, const std::string& units = {}) {
  if (!units.empty()) file.SetAttribute(path, "units", units);
  file.SetAttribute(path, "long_name", long_name);
}
}  // namespace

std::unique_ptr<H5File::RowAppender> RunFileWriter::TimeAxis() {
  const std::string path = run_layout::Trajectory("t");
  auto stream = std::make_unique<H5File::RowAppender>(file_, path, 1, 0, /*one_dimensional=*/true);
  file_.MakeDimensionScale(path, "t");
  Describe(file_, path, "time", time_unit_);
  return stream;
}

std::unique_ptr<H5File::RowAppender> RunFileWriter::Trajectory(const std::string& name, int columns,
                                                               const std::string& index,
                                                               const std::string& long_name) {
  const std::string path = run_layout::Trajectory(name), axis = run_layout::Trajectory(index);
  auto stream = std::make_unique<H5File::RowAppender>(file_, path, columns);
  if (!file_.Exists(axis)) {
    std::vector<std::int64_t> indices(static_cast<std::size_t>(columns));
    for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::int64_t>(i);
    file_.WriteIndexVector(axis, indices);
    file_.MakeDimensionScale(axis, index);
    file_.SetAttribute(axis, "long_name", index + " index (from 0)");
  }
  file_.AttachDimensionScale(path, run_layout::Trajectory("t"), 0);
  file_.AttachDimensionScale(path, axis, 1);
  Describe(file_, path, long_name);
  return stream;
}

std::unique_ptr<H5File::RowAppender> RunFileWriter::ProfileAxes(const StoredNodes& nodes, std::int64_t every) {
  const std::string t = run_layout::Trajectory("z/t");
  auto stream = std::make_unique<H5File::RowAppender>(file_, t, 1, 0, /*one_dimensional=*/true);
  file_.MakeDimensionScale(t, "t");
  Describe(file_, t, every == 1 ? "time" : fmt::format("time of output rows 0, k, 2k, ... (k = {})", every),
           time_unit_);
  const char* names[2] = {"x", "y"};
  const char* meanings[2] = {"position along the PDE domain", "second coordinate of the plate"};
  if (nodes.axes.size() == 2) meanings[0] = "first coordinate of the plate";
  for (std::size_t i = 0; i < nodes.axes.size() && i < 2; ++i) {
    const std::string axis = run_layout::Trajectory(std::string("z/") + names[i]);
    file_.WriteVector(axis, nodes.axes[i]);
    file_.MakeDimensionScale(axis, names[i]);
    Describe(file_, axis, meanings[i], i == 0 ? x_unit_ : y_unit_);
  }
  return stream;
}

std::optional<XdmfMesh> RunFileWriter::WriteXdmfMesh(const std::vector<std::string>& profiles) {
  return pdeode::WriteXdmfMesh(file_, profiles);
}

std::unique_ptr<H5File::RowAppender> RunFileWriter::Profile(const std::string& name, const StoredNodes& nodes,
                                                            std::int64_t every) {
  const std::string path = run_layout::Trajectory("z/" + name);
  auto stream = std::make_unique<H5File::RowAppender>(file_, path, nodes.RowShape());
  file_.AttachDimensionScale(path, run_layout::Trajectory("z/t"), 0);
  const bool plate = nodes.axes.size() == 2;
  if (plate) file_.AttachDimensionScale(path, run_layout::Trajectory("z/y"), 1);
  file_.AttachDimensionScale(path, run_layout::Trajectory("z/x"), plate ? 2 : 1);
  file_.SetAttribute(path, "every", every);
  Describe(file_, path, "PDE profile " + name + (plate ? "(x, y, t)" : "(x, t)"));
  return stream;
}

void RunFileWriter::WriteMetrics(const RunMetricsRecord& metrics) {
  for (const auto& [name, value] : metrics.scalars) file_.WriteScalar(run_layout::Metric(name), value);
  file_.SetAttribute(run_layout::kMetrics, "tracked_signal", metrics.tracked_signal);
  for (const auto& [name, value] : metrics.counts) file_.SetAttribute(run_layout::kMetrics, name, value);
  for (const auto& [name, value] : metrics.seconds) file_.SetAttribute(run_layout::kMetrics, name, value);
}

void RunFileWriter::MarkComplete() {
  file_.Flush();  // the data first: a status `complete` is only written over data on disk
  file_.SetAttribute(run_layout::kRoot, run_layout::kStatus, std::string("complete"));
  file_.Flush();
}

void RunFileWriter::MarkFailed(const std::string& reason) noexcept {
  try {
    file_.SetAttribute(run_layout::kRoot, run_layout::kStatus, std::string("failed: ") + reason);
    file_.Flush();
  } catch (const std::exception&) {
    // The file cannot take the status (disk full, closed): the caller reports the failure.
  }
}

void RunFileWriter::Flush() { file_.Flush(); }

void RunFileWriter::FlushCompleted() { file_.FlushCompleted(); }

void WriteAnalysis(const std::filesystem::path& path, const AnalysisRecord& analysis) {
  H5File file(path, H5File::Mode::kReadWrite);
  const char* group = run_layout::kAnalysis;
  file.WriteComplexVector(std::string(group) + "/eigenvalues", analysis.eigenvalues);
  file.SetAttribute(group, "spectral_abscissa", analysis.spectral_abscissa);
  file.SetAttribute(group, "margin_parameter", analysis.margin_parameter);
  if (analysis.has_margin) {
    file.SetAttribute(group, "margin", analysis.margin);
    file.SetAttribute(group, "margin_plus", analysis.margin_plus);
    file.SetAttribute(group, "margin_minus", analysis.margin_minus);
    file.SetAttribute(group, "margin_plus_capped", static_cast<std::int64_t>(analysis.margin_plus_capped));
    file.SetAttribute(group, "margin_minus_capped", static_cast<std::int64_t>(analysis.margin_minus_capped));
    file.SetAttribute(group, "margin_threshold", analysis.margin_threshold);
    file.SetAttribute(group, "margin_evaluations", analysis.margin_evaluations);
  }
  file.Flush();
}

const char* ToString(RunRecord::State state) {
  switch (state) {
    case RunRecord::State::kMissing:
      return "missing";
    case RunRecord::State::kUnreadable:
      return "unreadable";
    case RunRecord::State::kRunning:
      return "running";
    case RunRecord::State::kComplete:
      return "complete";
    case RunRecord::State::kFailed:
      return "failed";
  }
  return "?";
}

namespace {

// The record, read in this process (ReadRunRecord runs it in a child).
RunRecord ReadRunRecordHere(const std::filesystem::path& file) {
  static const QuietHdf5 quiet;
  RunRecord record;
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return record;
  if (!std::filesystem::is_regular_file(file, error)) {  // HDF5 would wait on a FIFO forever
    record.state = RunRecord::State::kUnreadable;
    record.message = "not a regular file (a folder, FIFO or device)";
    return record;
  }
  Id h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!h5.valid()) {
    record.state = RunRecord::State::kUnreadable;
    record.message = "not a readable HDF5 file";
    return record;
  }
  const std::string status = RootString(h5.get(), "status");
  record.scenario_yaml = RootString(h5.get(), "scenario_yaml");
  record.scenario_file = RootString(h5.get(), "scenario_file");
  record.overrides = SplitLines(RootString(h5.get(), "overrides"));
  const std::string failed = "failed: ";
  if (status == "complete") {
    record.state = RunRecord::State::kComplete;
  } else if (status == "running") {
    record.state = RunRecord::State::kRunning;
  } else if (status.rfind(failed, 0) == 0) {
    record.state = RunRecord::State::kFailed;
    record.message = status.substr(failed.size());
  } else {
    record.state = RunRecord::State::kUnreadable;
    record.message = status.empty() ? "no status attribute (not a pdeode run file)"
                                    : fmt::format("unknown status '{}'", status);
    return record;
  }
  if (record.state == RunRecord::State::kComplete) {
    // `complete` is a claim about the data: every trajectory dataset and the metrics must open and
    // read (a full disk can leave a status written but the data's last chunks lost).
    const std::string unreadable = UnreadableData(h5.get());
    if (!unreadable.empty()) {
      record.state = RunRecord::State::kUnreadable;
      record.message = "marked complete, but " + unreadable;
      return record;
    }
  }
  if (H5Lexists(h5.get(), run_layout::kVerification, H5P_DEFAULT) > 0) {
    record.verification = StringAttribute(h5.get(), run_layout::kVerification, "verdict");
  }
  if (H5Lexists(h5.get(), run_layout::kMetrics, H5P_DEFAULT) > 0) {
    Id metrics(H5Gopen2(h5.get(), run_layout::kMetrics, H5P_DEFAULT), H5Gclose);
    if (metrics.valid()) {
      hsize_t index = 0;
      H5Literate(metrics.get(), H5_INDEX_NAME, H5_ITER_INC, &index, CollectScalar, &record.metrics);
    }
  }
  return record;
}

std::string Serialized(const RunRecord& record) {
  using storage_detail::PutNumber;
  using storage_detail::PutString;
  std::string out;
  PutNumber(&out, static_cast<double>(record.state));
  PutString(&out, record.message);
  PutString(&out, record.verification);
  PutNumber(&out, static_cast<double>(record.metrics.size()));
  for (const auto& [name, value] : record.metrics) {
    PutString(&out, name);
    PutNumber(&out, value);
  }
  PutString(&out, record.scenario_yaml);
  PutString(&out, record.scenario_file);
  PutNumber(&out, static_cast<double>(record.overrides.size()));
  for (const auto& text : record.overrides) PutString(&out, text);
  return out;
}

bool Deserialized(const std::string& in, RunRecord* record) {
  using storage_detail::GetNumber;
  using storage_detail::GetString;
  std::size_t at = 0;
  double state = 0.0, count = 0.0;
  if (!GetNumber(in, &at, &state) || !GetString(in, &at, &record->message) ||
      !GetString(in, &at, &record->verification) || !GetNumber(in, &at, &count)) {
    return false;
  }
  record->state = static_cast<RunRecord::State>(static_cast<int>(state));
  for (int i = 0; i < static_cast<int>(count); ++i) {
    std::string name;
    double value = 0.0;
    if (!GetString(in, &at, &name) || !GetNumber(in, &at, &value)) return false;
    record->metrics.emplace_back(std::move(name), value);
  }
  if (!GetString(in, &at, &record->scenario_yaml) || !GetString(in, &at, &record->scenario_file) ||
      !GetNumber(in, &at, &count)) {
    return false;
  }
  for (int i = 0; i < static_cast<int>(count); ++i) {
    std::string text;
    if (!GetString(in, &at, &text)) return false;
    record->overrides.push_back(std::move(text));
  }
  return at == in.size();
}

}  // namespace

RunRecord ReadRunRecord(const std::filesystem::path& file) {
  RunRecord record;
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return record;
  // The file may be damaged so that libhdf5 crashes or loops on it (a batch folder after a full
  // disk): it is read in a child process, and such a file is unreadable, not the end of the batch.
  const auto isolated = storage_detail::RunIsolated([&] { return Serialized(ReadRunRecordHere(file)); },
                                                    std::chrono::seconds(60));
  if (isolated.ok && Deserialized(isolated.payload, &record)) return record;
  record = RunRecord{};
  record.state = RunRecord::State::kUnreadable;
  record.message = isolated.ok ? "its record could not be passed back from the reading process" : isolated.failure;
  return record;
}

void WriteFailureRecord(const std::filesystem::path& file, const std::string& scenario_yaml,
                        const std::string& scenario_file, const std::vector<std::string>& overrides,
                        const std::string& message) {
  const std::string joined = JoinLines(overrides);
  H5File h5(file, H5File::Mode::kTruncate);
  h5.SetAttribute("/", "status", "failed: " + message);
  h5.SetAttribute("/", "pdeode_version", std::string(kVersion));
  h5.SetAttribute("/", "layout_version", run_layout::kLayoutVersion);
  h5.SetAttribute("/", "scenario_yaml", scenario_yaml);
  h5.SetAttribute("/", "scenario_file", scenario_file);
  h5.SetAttribute("/", "overrides", joined);
  h5.Flush();
}

void MarkFailed(const std::filesystem::path& file, const std::string& message) {
  static const QuietHdf5 quiet;
  Id h5(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  if (!h5.valid()) throw IoError(fmt::format("{}: cannot open the HDF5 file for writing", file.string()));
  const std::string status = "failed: " + message;
  if (H5Aexists(h5.get(), "status") > 0) H5Adelete(h5.get(), "status");
  Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);  // as H5File writes its strings
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id attribute(H5Acreate2(h5.get(), "status", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* text = status.c_str();
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &text) < 0) {
    throw IoError(fmt::format("{}: /: cannot write attribute status", file.string()));
  }
}

}  // namespace pdeode
