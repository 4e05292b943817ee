#pragma once
/// @file
/// `pdeode compare`: one scenario, each listed design (compare.designs; default Sylvester and
/// backstepping), the same plant, PDE, initial data and perturbation. Per design: one run file
/// (simulation/run.h) with an added `/analysis` group (the discretised closed-loop spectrum and
/// the robustness margin, docs/hdf5-layout.md), and one column of the comparison table.
///
/// Every number of the table can be recomputed from the run files:
///  - decay rate (trajectory): the least-squares slope of −log‖w‖ over the second half of the
///    horizon (simulation/metrics.h), from /trajectory/t and /trajectory/w (or the observer
///    error /trajectory/error);
///  - decay rate (spectrum): −max Re λ of /analysis/eigenvalues (the whole loop for actuators,
///    the observer block for sensors: an uncontrolled plant's own σ(E) is not the observer's);
///  - ∫|u|², peak |u|, time to 1%: /trajectory/u (the PDE's boundary input) and ‖w‖;
///  - robustness margin: attributes of /analysis (analysis/robustness.h for the search); not for
///    observers, whose error dynamics use the nominal PDE copy whatever the simulated PDE is;
///  - design time: /design attribute design_seconds.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pdeode/analysis/robustness.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/metrics.h"

namespace spdlog {
class logger;
}

namespace pdeode::analysis {

struct Comparison;

struct CompareOptions {
  std::filesystem::path output_dir;          ///< created if missing
  std::vector<std::string> overrides;        ///< `--set` assignments, applied to every design
  std::optional<std::vector<MethodName>> designs;  ///< replaces compare.designs
  std::optional<bool> margin;                ///< replaces compare.margin.enabled
  bool force{false};                         ///< overwrite existing run files and tables
  bool strict{false};                        ///< a design that misses its verification is an error
  std::function<void(const std::string&)> progress;  ///< one line per step
  /// Called once every design's run file (DesignColumn::file) is written and closed, before the
  /// robustness margins; the files are the reader's until the function it returns is called,
  /// before /analysis is added to them (the command draws the overlay plots meanwhile).
  std::function<std::function<void()>(const Comparison&)> on_runs_written;
};

/// One design's column.
struct DesignColumn {
  std::string method;  ///< the design method, e.g. "sylvester"
  std::string status;  ///< `complete`, `refused: <why>` (the design does not apply) or `failed: <why>`
  std::string law;     ///< what was designed (theorem or docs/backstepping.md law)
  std::filesystem::path file;  ///< empty when refused
  simulation::RunMetrics metrics;
  Eigen::Index states{0};
  double spectral_abscissa{0.0};
  std::string verdict;  ///< the design's verification on its nominal loop ("ok" / "missed")
  std::optional<MarginResult> margin;
  double design_seconds{0.0};
  double simulation_seconds{0.0};
  int resolution{0};  ///< the discretisation N the design was made and simulated on
  bool complete() const { return status == "complete"; }
};

struct Comparison {
  std::string scenario_name;
  std::string scenario_file;
  Role role{Role::kActuator};
  std::string tracked_signal;    ///< "w" or "error = w - w_hat"
  std::string margin_parameter;  ///< the family of the margin search
  MarginOptions margin_options;
  std::vector<DesignColumn> designs;
  std::filesystem::path markdown, csv;  ///< the table files written
  // What the table was made from, so it can be made again: the `--set` overrides, the horizon
  // and the version of pdeode (N is per design: DesignColumn::resolution).
  std::vector<std::string> overrides;
  double t_end{0.0};
  std::string pdeode_version;
};

/// Runs the comparison and writes the run files and DIR/comparison.{md,csv}.
/// @throws InputError before anything is written for bad input or, without `force`, existing
///         outputs; a design that does not apply or a run that fails becomes a column with its
///         status, and the other designs go on.
Comparison CompareDesigns(const std::filesystem::path& scenario_file, PluginRegistry& registry,
                          const CompareOptions& options, const std::shared_ptr<spdlog::logger>& logger);

/// The table, metrics as rows and designs as columns, with the notes (refusals, definitions).
std::string FormatComparisonMarkdown(const Comparison& comparison);
/// One row per design, full precision (%.12g), for scripts.
std::string FormatComparisonCsv(const Comparison& comparison);

/// The run file of `method` for the scenario `name` in `dir`: DIR/<name>_<method>.h5.
std::filesystem::path RunFileFor(const std::filesystem::path& dir, const std::string& name, const std::string& method);

}  // namespace pdeode::analysis
