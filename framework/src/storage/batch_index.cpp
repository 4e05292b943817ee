// DIR/index.h5: the summary table as HDF5 columns (docs/hdf5-layout.md, "Batch index"), layout 2:
// every column a dataset of the root group on one dimension scale `run`, so that xarray
// (h5netcdf) opens the file as one Dataset with real dimensions; swept values that are all
// numbers are stored as numbers. Strings are variable-length UTF-8, which H5File does not write,
// hence the C API here.

#include <fmt/format.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <map>

#include "pdeode/storage/text_lines.h"
#include "pdeode/batch/summary.h"
#include "pdeode/core/error.h"
#include "pdeode/core/version.h"
#include "pdeode/storage/h5_handle.h"

namespace pdeode::batch {

namespace {

using Id = H5Handle;

class IndexWriter {
 public:
  explicit IndexWriter(const std::filesystem::path& file)
      : path_(file), file_(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose) {
    if (!file_.valid()) Fail("/", "cannot create the file");
  }

  void Strings(const std::string& path, const std::vector<std::string>& values) {
    Id type(StringType(), H5Tclose);
    std::vector<const char*> pointers;
    for (const auto& value : values) pointers.push_back(value.c_str());
    const hsize_t size = values.size();
    Id space(H5Screate_simple(1, &size, nullptr), H5Sclose);
    Id dataset(
        H5Dcreate2(file_.get(), path.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
    if (!dataset.valid() || (size > 0 && H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                                  pointers.data()) < 0)) {
      Fail(path, "cannot write the dataset");
    }
  }

  void Numbers(const std::string& path, const std::vector<double>& values) {
    Column(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(), values.data());
  }

  void Integers(const std::string& path, const std::vector<long long>& values) {
    Column(path, H5T_STD_I64LE, H5T_NATIVE_LLONG, values.size(), values.data());
  }

  /// Makes `path` the dimension scale `name` and attaches it to axis 0 of every dataset in `columns`.
  void Dimension(const std::string& path, const std::string& name, const std::vector<std::string>& columns) {
    Id scale(H5Dopen2(file_.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!scale.valid() || H5DSset_scale(scale.get(), name.c_str()) < 0) Fail(path, "cannot make a dimension scale");
    for (const auto& column : columns) {
      Id dataset(H5Dopen2(file_.get(), column.c_str(), H5P_DEFAULT), H5Dclose);
      if (!dataset.valid() || H5DSattach_scale(dataset.get(), scale.get(), 0) < 0) {
        Fail(column, "cannot attach the dimension scale " + path);
      }
    }
  }

  void Attribute(const std::string& name, const std::string& value) { Attribute("/", name, value); }
  void Attribute(const std::string& name, long long value) { Attribute("/", name, value); }

  void Attribute(const std::string& object, const std::string& name, const std::string& value) {
    Id type(StringType(), H5Tclose);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id target(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
    Id attribute(H5Acreate2(target.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
    const char* pointer = value.c_str();
    if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &pointer) < 0) {
      Fail(object, "cannot write attribute " + name);
    }
  }

  void Attribute(const std::string& object, const std::string& name, long long value) {
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id target(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
    Id attribute(H5Acreate2(target.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
    if (!attribute.valid() || H5Awrite(attribute.get(), H5T_NATIVE_LLONG, &value) < 0) {
      Fail(object, "cannot write attribute " + name);
    }
  }

 private:
  void Column(const std::string& path, hid_t file_type, hid_t memory_type, hsize_t size, const void* data) {
    Id space(H5Screate_simple(1, &size, nullptr), H5Sclose);
    Id dataset(H5Dcreate2(file_.get(), path.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose);
    if (!dataset.valid() ||
        (size > 0 && H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)) {
      Fail(path, "cannot write the dataset");
    }
  }

  static hid_t StringType() {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    return type;
  }
  [[noreturn]] void Fail(const std::string& object, const std::string& what) const {
    throw IoError(fmt::format("{}: {}: {}", path_.string(), object, what));
  }

  std::filesystem::path path_;
  Id file_;
};

/// What the metrics of docs/metrics.md are, for the columns' long_name (others get their name).
std::string MetricLongName(const std::string& name) {
  static const std::map<std::string, std::string> names = {
      {"decay_rate_spectrum", "decay rate: -max Re of the simulated closed loop's spectrum"},
      {"decay_rate_fit", "decay rate: least-squares fit of log |s(t)| over [fit_start, fit_end]"},
      {"fit_start", "start of the decay-rate fit window"},
      {"fit_end", "end of the decay-rate fit window"},
      {"control_energy", "control energy: integral of |u|^2 dt"},
      {"peak_control", "peak control: max |u|"},
      {"time_to_1pct", "last time with |s| >= 1 % of |s(0)|"},
      {"final_norm", "|s(t_end)|"},
      {"initial_norm", "|s(0)|"},
      {"steady_state_error", "steady-state regulation error"},
      {"error_energy", "regulation error energy: integral of |e|^2 dt"},
      {"peak_error", "peak regulation error: max |e|"},
      {"time_to_1pct_peak", "last time with |e| >= 1 % of its peak"},
      {"envelope_decay_rate", "decay rate of the regulation error's envelope"},
      {"regulation_transfer", "max |T(i omega_k)| from the exogenous signals to e"}};
  const auto found = names.find(name);
  return found == names.end() ? name : found->second;
}

}  // namespace

void WriteSummaryIndex(const SummaryTable& table, const std::string& scenario_file,
                       const std::filesystem::path& file) {
  const auto temporary = std::filesystem::path(file.string() + fmt::format(".tmp-{}", getpid()));
  {
    IndexWriter index(temporary);
    index.Attribute("layout_version", kSummaryIndexLayout);
    index.Attribute("pdeode_version", std::string(kVersion));
    index.Attribute("scenario_file", scenario_file);
    index.Attribute("sweep_mode", table.sweep_mode);
    index.Attribute("runs", static_cast<long long>(table.rows.size()));
    index.Attribute("complete", static_cast<long long>(table.CountWithStatus("complete")));
    index.Attribute("failed", static_cast<long long>(table.CountWithStatus("failed")));
    index.Attribute("swept_keys", JoinLines(table.key_paths));
    index.Attribute("metric_names", JoinLines(table.metric_names));

    std::vector<long long> numbers;
    std::vector<std::string> ids, files, statuses, messages, verdicts;
    for (const auto& row : table.rows) {
      numbers.push_back(static_cast<long long>(numbers.size()));
      ids.push_back(row.id);
      files.push_back(row.id + ".h5");
      statuses.push_back(row.status);
      messages.push_back(row.message);
      verdicts.push_back(row.verification);
    }
    index.Integers("/run", numbers);
    index.Attribute("/run", "long_name", "run index: the row of summary.csv, in the sweep's order");
    std::vector<std::string> columns;
    const auto text_column = [&](const std::string& name, const std::vector<std::string>& values,
                                 const std::string& long_name) {
      index.Strings("/" + name, values);
      index.Attribute("/" + name, "long_name", long_name);
      columns.push_back("/" + name);
    };
    text_column("run_id", ids, "stable run id");
    text_column("file", files, "the run's file, beside index.h5");
    text_column("status", statuses, "run status");
    text_column("message", messages, "why the run failed");
    text_column("verification", verdicts, "verification verdict of the run's design");
    // Swept keys are key paths (letters, digits, '_', '.', '-'; a dot in every one but a
    // top-level key, and no top-level key is named like a column or a metric): no clash.
    for (std::size_t k = 0; k < table.key_paths.size(); ++k) {
      const std::string path = "/" + table.key_paths[k];
      const std::vector<std::string> texts = SweptColumn(table, k);
      switch (SweptColumnType(texts)) {
        case ColumnType::kInteger: {
          std::vector<long long> values;
          for (const auto& text : texts) values.push_back(SweptInteger(text));
          index.Integers(path, values);
          break;
        }
        case ColumnType::kReal: {
          std::vector<double> values;
          for (const auto& text : texts) values.push_back(SweptReal(text));
          index.Numbers(path, values);
          break;
        }
        case ColumnType::kText:
          index.Strings(path, texts);
          break;
      }
      index.Attribute(path, "long_name", "swept value of " + table.key_paths[k]);
      columns.push_back(path);
    }
    for (std::size_t m = 0; m < table.metric_names.size(); ++m) {
      std::vector<double> values;
      for (const auto& row : table.rows) {
        values.push_back(row.metrics[m].value_or(std::numeric_limits<double>::quiet_NaN()));
      }
      const std::string path = "/" + table.metric_names[m];
      index.Numbers(path, values);
      // No `units`: a metric's unit is the model's (1/time, u^2 time, ...), which pdeode is not told.
      index.Attribute(path, "long_name", MetricLongName(table.metric_names[m]));
      columns.push_back(path);
    }
    index.Dimension("/run", "run", columns);
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) throw IoError(fmt::format("{}: cannot write ({})", file.string(), error.message()));
}

}  // namespace pdeode::batch
