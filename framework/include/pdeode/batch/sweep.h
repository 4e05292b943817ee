#pragma once
/// @file
/// The `sweep` section of a scenario (docs/batch.md): which key paths vary, over which values,
/// combined as a grid (every combination) or zipped (the i-th value of every key together).
///
///     sweep:
///       mode: grid                      # or zip; default grid
///       values:
///         pde.parameters.length: [1.0, 1.5, 2.0]               # a list of values
///         design.controller.poles: [[-0.5, -1, -1.5], [-1, -2, -3]]   # values may be lists
///         simulation.rtol: {from: 1.0e-8, to: 1.0e-6, count: 3}   # a range of numbers
///         pde.resolution: {from: 50, to: 200, step: 50}
///
/// A run is the base scenario plus one `key.path=value` override per swept key, exactly as
/// `pdeode run --set` would apply it.

#include <cstddef>
#include <string>
#include <vector>

#include "pdeode/scenario/yaml_document.h"

namespace pdeode::batch {

/// One swept key of one run. `value` is YAML text in canonical form (batch/canonical_yaml.h).
struct SweepAssignment {
  std::string key_path;
  std::string value;
  /// `key.path=value`, the `--set` form.
  std::string Override() const { return key_path + "=" + value; }
};

struct SweepRun {
  std::string id;                            ///< batch/run_id.h
  std::vector<SweepAssignment> assignments;  ///< one per swept key, in the sweep's key order
};

enum class SweepMode { kGrid, kZip };

struct Sweep {
  SweepMode mode{SweepMode::kGrid};
  std::vector<std::string> key_paths;  ///< in the order of the file
  /// Grid: the first key varies slowest (nested loops in file order). Zip: value i of each key.
  std::vector<SweepRun> runs;
};

/// The largest number of runs a sweep may generate (a guard against a mistyped count).
constexpr std::size_t kMaxSweepRuns = 1000000;

/// Reads and expands a `sweep` node. Range values are rounded to 12 significant digits (so that
/// 0.1 + 2 * 0.1 is written 0.3) and written in the shortest form that reads back exactly.
/// @throws InputError at the offending key (file:line:col): unknown keys, an empty or missing
///         `values`, a key path that is empty, starts with `sweep` or lies inside another swept
///         key, a value that is neither a non-empty list nor a range, a bad range, zipped lists of
///         different lengths, more than kMaxSweepRuns runs, or two runs with the same id.
Sweep ExpandSweep(const ScenarioNode& sweep);

}  // namespace pdeode::batch
