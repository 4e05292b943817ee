#pragma once
/// @file
/// Carries out one run of a batch in the calling process and makes sure it leaves a finished
/// file: `complete`, or `failed: <message>` — also when the run failed before `RunScenario`
/// wrote anything (input and design errors), in which case a failure record is written
/// (batch/run_record.h). Never throws for a failing run: a batch goes on.

#include <filesystem>
#include <string>
#include <vector>

namespace pdeode {
class PluginRegistry;
}

namespace pdeode::batch {

/// Everything a process needs to carry out one run (an MPI rank receives exactly this).
struct RunTask {
  std::string id;
  std::filesystem::path scenario_file;
  std::vector<std::string> overrides;
  std::filesystem::path output;  ///< replaced if it exists
  std::filesystem::path log;     ///< the run's log; its folder must exist; removed if empty
  bool strict{false};            ///< a design that misses its verification fails the run
  /// The scenario file's text as the batch planned it; empty: read `scenario_file`. A batch
  /// passes the text, so that a file edited or removed while the batch runs changes no run.
  std::string scenario_text;
};

struct RunOutcome {
  bool complete{false};
  std::string message;  ///< the failure reason
  double seconds{0.0};  ///< wall-clock time of the run
};

RunOutcome ExecuteRun(const RunTask& task, PluginRegistry& registry);

/// Makes sure `output` holds a finished failure when a run ended without finishing it (an
/// exception, or a worker process that died): writes a failure record when the file is missing
/// or unreadable, marks a `running` file failed, and leaves a `failed` or `complete` file alone.
/// @returns the failure message the file now holds (or "" when it is complete).
std::string FinishFailedRun(const RunTask& task, const std::string& message);

}  // namespace pdeode::batch
