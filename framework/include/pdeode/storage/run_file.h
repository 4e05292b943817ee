#pragma once
/// @file
/// The run file (docs/hdf5-layout.md), written and read in one place:
///  - `RunFileWriter`: what `pdeode run` and `pdeode design -o` write — the root attributes, the
///    /design, /verification, /grid, /trajectory, /metrics and /analysis groups — with the
///    status `running` until MarkComplete() or MarkFailed();
///  - what a batch and `pdeode compare` read back: status, `/metrics` scalars and what the
///    file was made from (`ReadRunRecord`);
///  - the two ways a batch finishes a run file that `RunScenario` could not: a failure record
///    when the run failed before writing anything (a design or input error), and marking
///    `failed` a file that was left at `running`.
/// Every HDF5 path of the layout is spelled in `run_layout` below and nowhere else.

#include <Eigen/Dense>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pdeode/storage/h5_file.h"
#include "pdeode/storage/xdmf.h"

namespace pdeode {

namespace analysis {
struct Verification;
}
namespace synthesis {
struct DesignResult;
}

/// The paths of the run-file layout.
namespace run_layout {
inline constexpr const char* kRoot = "/";
inline constexpr const char* kStatus = "status";
inline constexpr const char* kGrid = "/grid";
inline constexpr const char* kGridX = "/grid/x";
inline constexpr const char* kGridY = "/grid/y";
inline constexpr const char* kGridNodeIndex = "/grid/node_index";
inline constexpr const char* kTrajectory = "/trajectory";
inline constexpr const char* kMetrics = "/metrics";
inline constexpr const char* kDesign = "/design";
inline constexpr const char* kVerification = "/verification";
inline constexpr const char* kAnalysis = "/analysis";
/// Root attribute `layout_version`: 2 since t is 1-D, the trajectories carry dimension scales
/// and every string is variable-length UTF-8 (docs/hdf5-layout.md).
inline constexpr std::int64_t kLayoutVersion = 2;
/// `/trajectory/<name>`.
std::string Trajectory(const std::string& name);
/// `/metrics/<name>`.
std::string Metric(const std::string& name);
}  // namespace run_layout

/// What the root of every run file says it was made from.
struct RunHeader {
  std::string scenario_yaml;
  std::string scenario_file;
  std::vector<std::string> overrides;  ///< `--set` assignments
  std::string plugin;
  std::string integrator;  ///< empty for a design-only file
  double integrator_step{0.0};  ///< rk4: its fixed step (0: adaptive)
  bool compress{true};          ///< the trajectory's filter (storage.compression)
  std::string scenario_name;    ///< the scenario's `name` (titles of figures and tables)
  /// CF `units` of the axes (docs/hdf5-layout.md): t in `simulation.time_unit`; x (and a plate's
  /// y) in the plugin's length unit, empty when it declares none (then no `units` is written).
  std::string time_unit{"s"};
  std::string x_unit, y_unit;
};

/// The scalars of `/metrics` and their attributes.
struct RunMetricsRecord {
  std::vector<std::pair<std::string, double>> scalars;  ///< decay_rate_spectrum, decay_rate_fit, ... (docs/metrics.md)
  std::string tracked_signal;
  std::vector<std::pair<std::string, std::int64_t>> counts;  ///< steps, rhs_evaluations, ...
  std::vector<std::pair<std::string, double>> seconds;      ///< simulation_seconds, design_seconds
};

/// The robustness analysis `pdeode compare` adds to a run file.
struct AnalysisRecord {
  Eigen::VectorXcd eigenvalues;
  double spectral_abscissa{0.0};
  std::string margin_parameter;
  bool has_margin{false};
  double margin{0.0}, margin_plus{0.0}, margin_minus{0.0};
  bool margin_plus_capped{false}, margin_minus_capped{false};
  double margin_threshold{0.0};
  std::int64_t margin_evaluations{0};
};

/// The profile nodes a run stores (storage.profiles.nodes): the plugin's node indices in stored
/// order and the axes they lie on, {x} for an interval or {x, y} for a plate, whose stored
/// profiles are n_y × n_x arrays with x varying fastest (index = i_x + n_x·i_y in the plugin's
/// structured grid, DiscreteSystem::grid).
struct StoredNodes {
  std::vector<std::int64_t> index;
  std::vector<Eigen::VectorXd> axes;
  /// The shape of one stored profile: {n} or {n_y, n_x}.
  std::vector<int> RowShape() const;
};

/// Before anything is computed: refuses an output that names a folder, or an existing file
/// without `force`, and creates the folders it is to be written in (as `mkdir -p`).
/// @throws InputError naming the path.
void PrepareOutputPath(const std::filesystem::path& output, bool force);

class RunFileWriter {
 public:
  /// Creates the file (refusing an existing one unless `overwrite`) with `status = running` and
  /// the header. @throws IoError when it cannot be created.
  RunFileWriter(const std::filesystem::path& file, bool overwrite, const RunHeader& header);
  void WriteDesign(const synthesis::DesignResult& design);
  void WriteVerification(const analysis::Verification& verification);
  /// `/grid/x` (and `/grid/y` for a plate) = the axes of the stored profile nodes, `/grid/node_index`
  /// = their indices into the plugin's nodes (only when `with_index`: profiles are stored),
  /// attribute `plugin_nodes`.
  void WriteGrid(const StoredNodes& nodes, std::int64_t plugin_nodes, bool with_index);
  /// The output times `/trajectory/t`: 1-D, the dimension scale `t` of every trajectory.
  std::unique_ptr<H5File::RowAppender> TimeAxis();
  /// A row stream `/trajectory/<name>` of `columns` values per output time, with a `long_name`
  /// (no `units`: a signal's unit is the model's); axis 0 is `t`, axis 1 the integer coordinate `/trajectory/<index>` (0, 1, ...:
  /// created by the first stream that names it). TimeAxis() first.
  std::unique_ptr<H5File::RowAppender> Trajectory(const std::string& name, int columns, const std::string& index,
                                                  const std::string& long_name);
  /// The profiles' own axes: `/trajectory/z/t` (the output times of the stored rows, every
  /// `every`-th: appended by the caller), `/trajectory/z/x` and for a plate `/trajectory/z/y`,
  /// all dimension scales.
  std::unique_ptr<H5File::RowAppender> ProfileAxes(const StoredNodes& nodes, std::int64_t every);
  /// A profile stream `/trajectory/z/<name>` on the axes (z/t, z/x) or, for a plate, (z/t, z/y,
  /// z/x); attribute `every`. Append takes the stored nodes' values in their order.
  std::unique_ptr<H5File::RowAppender> Profile(const std::string& name, const StoredNodes& nodes,
                                               std::int64_t every);
  /// A plate's mesh and row views for XDMF readers (storage/xdmf.h), after the last profile row;
  /// nullopt (nothing written) beyond kMaxXdmfFrames rows.
  std::optional<XdmfMesh> WriteXdmfMesh(const std::vector<std::string>& profiles);
  void WriteMetrics(const RunMetricsRecord& metrics);
  void MarkComplete();
  /// Records the failure and flushes what was written; never throws (it runs while unwinding).
  void MarkFailed(const std::string& reason) noexcept;
  void Flush();
  /// H5File::FlushCompleted: what is compressed goes to disk; the integrator does not wait.
  void FlushCompleted();

 private:
  H5File file_;
  std::string time_unit_, x_unit_, y_unit_;
};

/// Adds (or replaces) the `/analysis` group of an existing run file.
/// @throws IoError when the file cannot be opened for writing.
void WriteAnalysis(const std::filesystem::path& file, const AnalysisRecord& analysis);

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
  std::string verification;  ///< `/verification` verdict ("ok", "missed"); empty without one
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

}  // namespace pdeode
