#pragma once
/// @file
/// The summary of a batch, one row per run of its sweep: the run id, the swept values, the
/// status and failure message, and the `/metrics` scalars of the run file. Collected from the
/// run files themselves (so a rerun's summary covers the runs of earlier invocations too) and
/// written as DIR/summary.csv and DIR/index.h5 (docs/batch.md, docs/hdf5-layout.md). Both are
/// written to a temporary file and renamed: a reader never sees half a summary.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pdeode::batch {

struct BatchPlan;

struct SummaryTable {
  std::vector<std::string> key_paths;     ///< the swept keys, in the sweep's order
  std::string sweep_mode;                 ///< grid or zip (empty when read back from a CSV)
  std::vector<std::string> metric_names;  ///< every metric found in any run file, sorted
  struct Row {
    std::string id;
    std::vector<std::string> values;             ///< per key path, canonical YAML text
    std::string status;                          ///< complete, failed, running, missing, unreadable
    std::string message;                         ///< the failure reason
    std::string verification;                    ///< the design's verdict: ok, missed, or empty
    std::vector<std::optional<double>> metrics;  ///< per metric name; empty when absent
  };
  std::vector<Row> rows;

  std::size_t CountWithStatus(const std::string& status) const;
};

/// How a swept key's column is stored as data (DIR/index.h5, `--json`): int64 when every value
/// is an integer literal, float64 when every value is a number, the canonical YAML text otherwise.
enum class ColumnType { kInteger, kReal, kText };

/// The type of a column of canonical YAML values (framework/src/batch/swept_values.cpp).
ColumnType SweptColumnType(const std::vector<std::string>& values);

/// The values of the column of `key` (its index in key_paths).
std::vector<std::string> SweptColumn(const SummaryTable& table, std::size_t key);

/// A value of a kInteger or kReal column as a number; only for values SweptColumnType accepted.
long long SweptInteger(const std::string& value);
double SweptReal(const std::string& value);

/// Reads the record of every run file of the plan.
SummaryTable CollectSummary(const BatchPlan& plan);

/// The CSV (RFC 4180 quoting): `run_id, <key paths...>, status, message, <metrics...>`; numbers
/// in the shortest form that reads back exactly, absent metrics empty.
/// @throws IoError when the file cannot be written.
void WriteSummaryCsv(const SummaryTable& table, const std::filesystem::path& file);

/// The largest summary ReadSummaryCsv reads: 10^6 runs (the most a sweep has) of 1 kB rows.
inline constexpr std::uintmax_t kMaxSummaryBytes = std::uintmax_t{1} << 30;

/// Reads a summary CSV back (`pdeode report`). @throws InputError "file:line: ..." when it is not
/// one, or larger than kMaxSummaryBytes or the memory available.
SummaryTable ReadSummaryCsv(const std::filesystem::path& file);

/// The layout of DIR/index.h5 (its root attribute `layout_version`): 2 puts every column in the
/// root group on the dimension scale `run`, with numeric swept values as numbers; layout 1 (no
/// attribute) had text values under /values and the metrics under /metrics, without dimensions.
inline constexpr long long kSummaryIndexLayout = 2;

/// The same table as HDF5 (docs/hdf5-layout.md, "Batch index"); written by
/// framework/src/storage/batch_index.cpp, with the rest of pdeode's HDF5.
/// @throws IoError when the file cannot be written.
void WriteSummaryIndex(const SummaryTable& table, const std::string& scenario_file,
                       const std::filesystem::path& file);

}  // namespace pdeode::batch
