#pragma once
/// @file
/// What a batch needs from one run file (docs/hdf5-layout.md): its status, its `/metrics`
/// scalars and what it was made from; and the two ways a batch finishes a run file that
/// `RunScenario` could not: a failure record when the run failed before writing anything (a
/// design or input error), and marking `failed` a file that was left at `running`.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pdeode::batch {

struct RunRecord {
  enum class State {
    kMissing,     ///< no file
    kUnreadable,  ///< not an HDF5 run file (message says why)
    kRunning,     ///< `status = running`: a run that is going on or was killed
    kComplete,
    kFailed,  ///< `status = failed: <message>`
  };
  State state{State::kMissing};
  std::string message;  ///< the failure reason (kFailed, kUnreadable)
  /// The `/metrics` scalars in name order (complete runs).
  std::vector<std::pair<std::string, double>> metrics;
  std::string scenario_yaml;  ///< root attributes, for telling what the file was made from
  std::string scenario_file;
  std::vector<std::string> overrides;
};

/// "missing", "unreadable", "running", "complete" or "failed".
const char* ToString(RunRecord::State state);

/// Reads the record of `file`; never throws for a missing or broken file (see `state`).
RunRecord ReadRunRecord(const std::filesystem::path& file);

/// Writes (replacing any file there) a run file with only the root attributes: `status =
/// failed: <message>`, `pdeode_version`, `scenario_yaml`, `scenario_file` and `overrides`.
/// @throws IoError when the file cannot be written.
void WriteFailureRecord(const std::filesystem::path& file, const std::string& scenario_yaml,
                        const std::string& scenario_file, const std::vector<std::string>& overrides,
                        const std::string& message);

/// Sets `status = failed: <message>` in an existing run file, keeping what it holds.
/// @throws IoError when the file cannot be opened for writing.
void MarkFailed(const std::filesystem::path& file, const std::string& message);

}  // namespace pdeode::batch
