// `pdeode run SCENARIO [-o FILE.h5] [--set key.path=value ...] [--force] [--strict]`: design, simulate and
// store one run. A progress bar on a terminal (plain lines every 10% otherwise), a summary table
// at the end.

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "json_summary.h"
#include "pdeode/batch/sweep.h"
#include "pdeode/core/logging.h"
#include "pdeode/simulation/run.h"

namespace pdeode::cli {

std::string DefaultOutputStem(const std::string& scenario_name, const std::string& scenario_file) {
  if (!scenario_name.empty()) return scenario_name;
  const std::string stem = std::filesystem::path(scenario_file).stem().string();
  return stem.empty() || stem == "." || stem == ".." ? std::string("scenario") : stem;
}

Scenario LoadOneRunScenario(const std::string& file, const std::vector<std::string>& overrides) {
  Scenario scenario = LoadScenario(file, overrides);
  if (scenario.sweep) batch::ExpandSweep(*scenario.sweep);
  return scenario;
}

namespace {

/// Draws progress on stderr: a bar on a terminal, a line every 10% otherwise. A run that ends
/// within its first second (Example 5.1 takes a twentieth of one) shows none: ten lines of
/// progress around a summary of a run that was over at once only hide the summary.
class Progress {
 public:
  Progress() : terminal_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
  void operator()(double t, double t_end) {
    const double fraction = t_end > 0 ? t / t_end : 1.0;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < kQuietSeconds) return;
    if (terminal_) {
      const int width = 40;
      const int filled = static_cast<int>(std::lround(fraction * width));
      std::fprintf(stderr, "\r  [%s%s] %5.1f%%  t = %-8.3g %6.1fs", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), 100 * fraction, t, elapsed);
      if (fraction >= 1.0) std::fprintf(stderr, "\n");
    } else {
      const int decile = static_cast<int>(std::floor(fraction * 10 + 1e-9));
      if (decile > last_decile_) {
        last_decile_ = decile;
        std::fprintf(stderr, "  progress %3d%%  t = %.4g  (%.2f s)\n", decile * 10, t, elapsed);
      }
    }
  }

 private:
  static constexpr double kQuietSeconds = 1.0;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  int last_decile_{0};
};

/// The tracked signal's decay (|w|, or an observer's |w - w_hat|): norms, rates, time to 1 %.
void PrintDecayMetrics(const Scenario& scenario, const simulation::RunResult& result, bool observer) {
  const auto& m = result.metrics;
  const char* tracked = observer ? "|w - w_hat|" : "|w|";
  std::printf("%-28s %.6g -> %.6g\n", fmt::format("{} at t = 0 -> t_end", tracked).c_str(), m.initial_norm, m.final_norm);
  if (std::isnan(m.decay_rate_spectrum)) {
    const bool characteristic = result.method == simulation::Method::kCharacteristic &&
                                scenario.simulation.loop != SimulationSection::Loop::kOpen;
    std::printf("%-28s n/a (%s)\n", "decay rate, spectrum",
                characteristic ? "stepped along the characteristics, not the semi-discrete loop whose spectrum "
                                 "was verified"
                               : "open loop: no design to verify");
  } else {
    std::printf("%-28s %.6g\n", "decay rate, spectrum", m.decay_rate_spectrum);
  }
  const double floor = std::max(100.0 * scenario.simulation.atol, 1e-12 * m.initial_norm);
  if (std::isnan(m.decay_rate_fit)) {
    std::printf("%-28s n/a (%s)\n", "decay rate, fit",
                m.initial_norm <= floor
                    ? fmt::format("{} at t = 0 is at or below the integration floor 100 atol = {:.3g}; lower "
                                  "simulation.atol", tracked, floor).c_str()
                    : fmt::format("fewer than two output times in the second half of the interval where {} "
                                  "stays above 100 atol = {:.3g}; lower simulation.atol or dt_output",
                                  tracked, floor).c_str());
  } else {
    std::printf("%-28s %.6g (fit of log%s over t in [%.4g, %.4g])\n", "decay rate, fit", m.decay_rate_fit, tracked,
                m.fit_start, m.fit_end);
  }
  if (std::isnan(m.time_to_1pct)) {
    std::printf("%-28s not reached by t_end\n", "time to 1%");
  } else {
    std::printf("%-28s %.6g\n", "time to 1%", m.time_to_1pct);
  }
}

/// A regulating run's metrics of e = y_reg - r (simulation/metrics.h).
void PrintRegulationMetrics(const simulation::RegulationMetrics& r, const simulation::RunMetrics& m) {
  std::printf("%-28s %.6g -> %.6g (peak %.6g)\n", "|e| at t = 0 -> t_end", m.initial_norm, m.final_norm, r.peak_error);
  // The window is the last period of the slowest sinusoid (at most the second half of the run):
  // a run shorter than a few periods still holds its transient there, which the window shows.
  std::printf("%-28s %.6g (max over t >= %.4g)\n", "steady-state |e|", r.steady_state_error,
              r.steady_from);
  std::printf("%-28s %.6g\n", "decay rate, spectrum", m.decay_rate_spectrum);
  if (std::isnan(r.envelope_decay_rate)) {
    std::printf("%-28s n/a (fewer than 4 windows of |e| above the integration floor after its peak)\n",
                "decay rate, |e| envelope");
  } else {
    std::printf("%-28s %.6g (fit of the window maxima of |e| over t in [%.4g, %.4g])\n", "decay rate, |e| envelope",
                r.envelope_decay_rate, r.fit_start, r.fit_end);
  }
  if (std::isnan(r.time_to_1pct_peak)) {
    std::printf("%-28s not reached by t_end\n", "time to 1% of peak |e|");
  } else {
    std::printf("%-28s %.6g\n", "time to 1% of peak |e|", r.time_to_1pct_peak);
  }
  std::printf("%-28s %.6g\n", "integral of |e|^2", r.error_energy);
}

// `pdeode run SCENARIO [-o FILE.h5] [--set key.path=value ...] [--force] [--strict]`: design, simulate and
// store one run. A progress bar on a terminal (plain lines every 10% otherwise), a summary table
// at the end.

}  // namespace

std::filesystem::path DefaultOutput(const Scenario& scenario) {
  return std::filesystem::path("out") / (DefaultOutputStem(scenario.name, scenario.source_name) + ".h5");
}

CommandAction AddRunCommand(CLI::App& app, HostContext& context) {
  struct Options {
    std::string scenario;
    std::string output;
    std::vector<std::string> overrides;
    bool force{false};
    bool strict{false};
    double max_output_gb{4.0};
    bool json{false};
    std::string design;  ///< --design FILE.h5
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand("run", "design, simulate and store one scenario run (HDF5)");
  command->add_option("scenario", options->scenario, "scenario YAML file")->required();
  command->add_option("-o,--output", options->output, "HDF5 file to write (default out/<name>.h5)");
  command->add_option("--set", options->overrides,
                      "override a scenario value, e.g. --set simulation.t_end=5 (repeatable)");
  command->add_flag("--force", options->force, "overwrite an existing output file");
  command->add_option("--max-output-gb", options->max_output_gb,
                      "refuse a run whose trajectory would store more than this many GB (uncompressed)")
      ->check(FiniteNumberAbove(0.0, false, "a number of GB above 0", "GB > 0"))
      ->capture_default_str();
  command->add_flag("--strict", options->strict,
                    "refuse (exit 2, nothing written) a design whose closed loop misses the eigenvalues it promised");
  command->add_flag("--json", options->json, "print the summary as one JSON object (docs/json-output.md)");
  command->add_option("--design", options->design,
                      "reuse the design stored in this run or design file (pdeode design -o) instead of "
                      "designing again; it must have been made for this plugin, PDE, plant and design section");
  return [&context, options]() {
    const Scenario scenario = LoadOneRunScenario(options->scenario, options->overrides);
    simulation::RunOptions run;
    run.strict = options->strict;
    run.output = options->output.empty() ? DefaultOutput(scenario) : std::filesystem::path(options->output);
    run.force = options->force;
    run.max_output_bytes = options->max_output_gb * 1e9;
    run.overrides = options->overrides;
    run.stored_design = options->design;
    run.verify_alongside = true;  // one run on the machine: its second core verifies
    if (run.output.has_parent_path() && !std::filesystem::exists(run.output.parent_path()) &&
        options->output.empty()) {
      std::filesystem::create_directories(run.output.parent_path());
    }
    Progress progress;
    run.progress = [&progress](double t, double t_end) { progress(t, t_end); };
    std::fprintf(stderr, "pdeode run %s -> %s\n", options->scenario.c_str(), run.output.c_str());
    const auto result = simulation::RunScenario(scenario, context.Registry(), run, GetLogger("pdeode.run"));
    if (options->json) {
      std::fputs(RunJson(scenario, run.output, result).c_str(), stdout);
      return 0;
    }
    const auto& m = result.metrics;
    const bool observer = scenario.pde.role == Role::kSensor;
    std::printf("\n%-28s %s\n", "run", scenario.name.empty() ? scenario.source_name.c_str() : scenario.name.c_str());
    std::printf("%-28s %s\n", "file", run.output.c_str());
    if (!result.xdmf.empty()) std::printf("%-28s %s (ParaView: the plate's profiles)\n", "xdmf", result.xdmf.c_str());
    if (!result.design_method.empty()) {
      std::printf("%-28s %s: %s\n", "design", result.design_method.c_str(), result.law.c_str());
    }
    if (result.verification) {
      std::printf("%-28s %s\n", "verification", result.verification->Summary().c_str());
      for (const auto& finding : result.verification->findings) std::printf("%-28s %s\n", "", finding.c_str());
    }
    std::printf("%-28s %s, %ld states, %ld steps, %ld RHS, %ld factorizations%s%s\n", "integrator",
                ToString(result.method), static_cast<long>(result.state_size), result.stats.steps,
                result.stats.rhs_evaluations, result.stats.linear_setups,
                result.stats.linear_iterations > 0
                    ? fmt::format(", {} GMRES iterations (low-rank loop)", result.stats.linear_iterations).c_str()
                    : "",
                result.fixed_step > 0 ? fmt::format(", fixed step {:.4g}", result.fixed_step).c_str() : "");
    std::printf("%-28s %.3f s design, %.3f s simulation\n", "time", result.design_seconds, result.simulation_seconds);
    if (result.regulation) {
      PrintRegulationMetrics(*result.regulation, m);
    } else {
      PrintDecayMetrics(scenario, result, observer);
    }
    if (!observer) {
      std::printf("%-28s %.6g\n", "integral of |u|^2", m.control_energy);
      std::printf("%-28s %.6g\n", "peak |u|", m.peak_control);
    }
    return 0;
  };
}

}  // namespace pdeode::cli
