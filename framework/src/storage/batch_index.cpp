// DIR/index.h5: the summary table as HDF5 columns (docs/hdf5-layout.md, "Batch index").
// Strings are variable-length UTF-8, which H5File does not write, hence the C API here.

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <limits>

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

  void Group(const std::string& path) {
    Id group(H5Gcreate2(file_.get(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!group.valid()) Fail(path, "cannot create the group");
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
    const hsize_t size = values.size();
    Id space(H5Screate_simple(1, &size, nullptr), H5Sclose);
    Id dataset(H5Dcreate2(file_.get(), path.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT),
               H5Dclose);
    if (!dataset.valid() || (size > 0 && H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                                  H5P_DEFAULT, values.data()) < 0)) {
      Fail(path, "cannot write the dataset");
    }
  }

  void Attribute(const std::string& name, const std::string& value) {
    Id type(StringType(), H5Tclose);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id attribute(H5Acreate2(file_.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
    const char* pointer = value.c_str();
    if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &pointer) < 0) {
      Fail("/", "cannot write attribute " + name);
    }
  }

  void Attribute(const std::string& name, long long value) {
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id attribute(H5Acreate2(file_.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
    if (!attribute.valid() || H5Awrite(attribute.get(), H5T_NATIVE_LLONG, &value) < 0) {
      Fail("/", "cannot write attribute " + name);
    }
  }

 private:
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

}  // namespace

void WriteSummaryIndex(const SummaryTable& table, const std::string& scenario_file,
                       const std::filesystem::path& file) {
  const auto temporary = std::filesystem::path(file.string() + fmt::format(".tmp-{}", getpid()));
  {
    IndexWriter index(temporary);
    index.Attribute("pdeode_version", std::string(kVersion));
    index.Attribute("scenario_file", scenario_file);
    index.Attribute("runs", static_cast<long long>(table.rows.size()));
    index.Attribute("complete", static_cast<long long>(table.CountWithStatus("complete")));
    index.Attribute("failed", static_cast<long long>(table.CountWithStatus("failed")));
    index.Attribute("swept_keys", JoinLines(table.key_paths));

    std::vector<std::string> ids, statuses, messages, verdicts;
    for (const auto& row : table.rows) {
      ids.push_back(row.id);
      statuses.push_back(row.status);
      messages.push_back(row.message);
      verdicts.push_back(row.verification);
    }
    index.Strings("/run_id", ids);
    index.Strings("/status", statuses);
    index.Strings("/message", messages);
    index.Strings("/verification", verdicts);
    index.Group("/values");
    for (std::size_t k = 0; k < table.key_paths.size(); ++k) {
      std::vector<std::string> values;
      for (const auto& row : table.rows) values.push_back(row.values[k]);
      index.Strings("/values/" + table.key_paths[k], values);
    }
    index.Group("/metrics");
    for (std::size_t m = 0; m < table.metric_names.size(); ++m) {
      std::vector<double> values;
      for (const auto& row : table.rows) {
        values.push_back(row.metrics[m].value_or(std::numeric_limits<double>::quiet_NaN()));
      }
      index.Numbers("/metrics/" + table.metric_names[m], values);
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) throw IoError(fmt::format("{}: cannot write ({})", file.string(), error.message()));
}

}  // namespace pdeode::batch
