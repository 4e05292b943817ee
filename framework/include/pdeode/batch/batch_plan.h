#pragma once
/// @file
/// What a `pdeode batch` invocation has to do: every run of the sweep, its overrides and its
/// file, and whether this invocation runs it or keeps the file of an earlier one. A run is kept
/// when its file says `complete` and was made from the same scenario (the same document without
/// its `sweep` section, and the same overrides); everything else is (re)done.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pdeode/batch/sweep.h"

namespace pdeode {
class PluginRegistry;
}

namespace pdeode::batch {

struct PlannedRun {
  SweepRun sweep_run;
  std::vector<std::string> overrides;  ///< the batch's `--set` values, then the sweep's
  std::filesystem::path file;          ///< DIR/<id>.h5
  std::filesystem::path log;           ///< DIR/logs/<id>.log (removed when the run logs nothing)
  bool run{true};                      ///< false: its complete file is kept
  /// Why it is run: new, failed, running (left by a killed run), unreadable, stale (made from a
  /// different scenario), forced; or, when kept, "complete".
  std::string reason;
};

struct BatchPlan {
  std::filesystem::path scenario_file;
  std::string scenario_text;
  std::filesystem::path directory;
  Sweep sweep;
  std::vector<PlannedRun> runs;
  bool strict{false};  ///< a run whose design misses its verification fails (`--strict`)
  std::size_t CountToRun() const;
};

struct BatchOptions {
  std::filesystem::path scenario_file;
  std::vector<std::string> overrides;  ///< `--set`, applied to every run before the sweep's
  std::filesystem::path directory;
  bool force{false};  ///< redo every run
  bool strict{false};  ///< fail runs whose design misses its verification; redo kept ones that did
  /// Called after each run is checked (checked so far, all runs): a sweep of 10⁵ runs and more
  /// takes seconds to minutes to check, about 0.2 ms a run.
  std::function<void(std::size_t checked, std::size_t runs)> progress;
};

/// Reads the scenario, expands its sweep and checks every generated run before anything runs:
/// each run's scenario is read strictly and its PDE parameters are checked against the plugin's
/// schema, so a bad key path or value stops the batch at once instead of failing run by run.
/// Does not write anything.
/// @throws InputError: no `sweep` section, a bad sweep (at its file:line), a `--set` key that is
///         also swept, or a run whose scenario is invalid (the sweep's location, the run id and
///         values, then the reader's message); PluginError for an unknown plugin.
BatchPlan PlanBatch(const BatchOptions& options, PluginRegistry& registry);

/// The canonical text of a scenario document with `overrides` applied and without its `sweep`
/// section: two runs with the same fingerprint compute the same thing.
/// @throws InputError when the text does not parse or an override is malformed.
std::string RunFingerprint(const std::string& scenario_yaml, const std::string& source_name,
                           const std::vector<std::string>& overrides);

}  // namespace pdeode::batch
