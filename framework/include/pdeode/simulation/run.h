#pragma once
/// @file
/// One run: design + closed loop + integration, streamed into one HDF5 file
/// (docs/hdf5-layout.md). The file says `status = running` until the end, then `complete`, or
/// `failed: <reason>`; what was written before a failure or a kill stays readable.

#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "pdeode/analysis/verification.h"
#include "pdeode/pde/driven_inputs.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/simulation/closed_loop.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/integrator.h"
#include "pdeode/simulation/metrics.h"
#include "pdeode/synthesis/design.h"

namespace spdlog {
class logger;
}

namespace pdeode {
struct RunHeader;  // storage/run_file.h
}

namespace pdeode::simulation {

/// The design half of a run: the plugin's model, the PDE as the design sees it, the bound
/// problem and the design (its record, realization and promise).
struct PreparedDesign {
  /// The PDE as the design sees it: with regulation.pde_disturbance a DrivenInputs over the
  /// plugin's model (pde/driven_inputs.h), whose other inputs the loop adds back as exogenous.
  PdeModelPtr model;
  std::optional<InputSplit> inputs;                   ///< set with regulation.pde_disturbance
  const PdeModel* plugin_model{nullptr};              ///< the plugin's model, all its inputs
  std::unique_ptr<synthesis::DesignPde> pde;         ///< refers to *model (declared after it)
  synthesis::CascadeProblem problem;                ///< the scenario's plant and design, bound
  std::optional<synthesis::DesignResult> design;    ///< empty for open-loop runs
  /// The nominal closed loop checked against the promise (analysis/verification.h).
  std::optional<analysis::Verification> verification;
  double design_seconds{0.0};
  /// Set instead of `verification` by PrepareDesign(..., Verify::kAlongside) until
  /// AwaitVerification collects it. Declared last: destroyed first, it waits for its thread,
  /// which reads *pde.
  std::future<analysis::Verification> verifying;
};

/// When PrepareDesign checks the design on its nominal loop.
enum class Verify {
  kNow,        ///< before it returns
  kAlongside,  ///< on a thread of its own while the caller goes on (a run: while it simulates),
               ///< for a loop past the verification's dense limit (600 states); else as kNow
};

/// Loads the scenario's plugin paths, creates the model and runs `design.method`'s design, or,
/// with `stored_design`, reads the design stored in that run or design file instead
/// (storage/stored_design.h) after checking that it was made for this scenario's plugin, PDE,
/// plant and design section (simulation/made_for.h). Either way the design is verified on the
/// nominal loop it drives.
/// @throws InputError / PluginError for bad input (a stored design made for something else names
///         the first key that differs), DesignError for an unsolvable design or a configuration
///         the method does not cover, IoError for a stored design that does not read back.
PreparedDesign PrepareDesign(const Scenario& scenario, PluginRegistry& registry,
                             const std::shared_ptr<spdlog::logger>& logger,
                             const std::filesystem::path& stored_design = {}, Verify verify = Verify::kNow);

/// Waits for a verification started by Verify::kAlongside and stores it in `verification`
/// (nothing to do otherwise). Rethrows what the verification threw.
void AwaitVerification(PreparedDesign& prepared);

/// Logs the verification's verdict and findings (warnings when missed); with `strict` a missed
/// verdict is a DesignError naming the findings.
void ReportVerification(const PreparedDesign& prepared, bool strict, const std::shared_ptr<spdlog::logger>& logger);

/// The header of a design-only file (`pdeode design -o`, a pickled Python Design): the scenario
/// and its `overrides`, no integrator (storage/run_file.h).
RunHeader DesignFileHeader(const Scenario& scenario, const std::vector<std::string>& overrides);

/// The discretised closed loop of the scenario around `prepared`: the plant's PDE is the one of
/// `perturb` (parameters, generator scale), the controller's / observer's copy the nominal one.
/// `simulated` (optional) receives the simulated discrete PDE.
ClosedLoop AssembleScenarioLoop(const Scenario& scenario, const PreparedDesign& prepared,
                                PluginRegistry& registry, DiscreteSystem* simulated = nullptr);

struct RunOptions {
  std::filesystem::path output;  ///< the HDF5 file to write
  bool force{false};             ///< overwrite an existing file
  bool strict{false};            ///< a design that misses its verification is an error
  /// A run whose trajectory would store more than this (uncompressed) is refused before it starts.
  double max_output_bytes{4e9};
  std::vector<std::string> overrides;  ///< recorded in the file (`--set` values)
  /// Called after each output time with (t, t_end).
  std::function<void(double, double)> progress;
  /// A design already made for this scenario (pdeode compare); null: design here.
  const PreparedDesign* prepared{nullptr};
  /// A run or design file whose stored design is reused (`run --design`); empty: design here.
  std::filesystem::path stored_design;
  /// Verify the design (when designed here) on a second thread while the loop is simulated:
  /// on two cores the verification then costs no time. Not with `strict`, whose refusal comes
  /// before anything is written. A batch leaves it off: its runs already fill the cores.
  bool verify_alongside{false};
};

struct RunResult {
  std::string design_method;  ///< e.g. "sylvester" (empty for open-loop runs)
  std::string law;     ///< what the realization realizes (empty for open-loop runs)
  std::optional<analysis::Verification> verification;  ///< empty for open-loop runs
  RunMetrics metrics;
  std::optional<RegulationMetrics> regulation;  ///< a regulating run's metrics of e(t)
  IntegratorStats stats;
  Method method{Method::kBdf};
  double fixed_step{0.0};  ///< rk4: the step (0: adaptive)
  Eigen::Index state_size{0};
  long output_rows{0};
  double design_seconds{0.0};
  double simulation_seconds{0.0};
  /// A plate's run: the XDMF description of its profiles beside the run file (empty otherwise).
  std::filesystem::path xdmf;
};

/// The integration method for the scenario: its `simulation.integrator`, or from the plugin's
/// stiffness class when `auto` (parabolic → BDF + KLU, hyperbolic → explicit Runge–Kutta).
Method ChooseMethod(const Scenario& scenario, StiffnessClass stiffness);

/// @throws InputError before writing anything when the output exists without `force` or the
///         scenario is inconsistent; DesignError for unsolvable designs; IntegrationError (after
///         marking the file failed) when the solver fails.
RunResult RunScenario(const Scenario& scenario, PluginRegistry& registry, const RunOptions& options,
                      const std::shared_ptr<spdlog::logger>& logger);

}  // namespace pdeode::simulation
