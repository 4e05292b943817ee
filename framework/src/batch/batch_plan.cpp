#include "pdeode/batch/batch_plan.h"

#include <fmt/format.h>

#include <algorithm>

#include "pdeode/batch/canonical_yaml.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/core/error.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"

namespace pdeode::batch {

namespace {

std::string KeyOf(const std::string& assignment) { return assignment.substr(0, assignment.find('=')); }

/// A `--set` key equal to, inside or around a swept key would be overwritten by the sweep (or
/// overwrite it): refuse rather than guess.
void CheckSetsAgainstSweep(const std::vector<std::string>& sets, const Sweep& sweep,
                           const ScenarioNode& node) {
  for (const auto& set : sets) {
    const std::string key = KeyOf(set);
    for (const auto& swept : sweep.key_paths) {
      const auto within = [](const std::string& outer, const std::string& inner) {
        return inner == outer || (inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
                                  inner[outer.size()] == '.');
      };
      if (within(key, swept) || within(swept, key)) {
        node.Fail(
            fmt::format("--set {} conflicts with the swept key '{}'; change the sweep instead", key, swept));
      }
    }
  }
}

std::string Describe(const SweepRun& run) {
  std::string text;
  for (const auto& assignment : run.assignments) text += (text.empty() ? "" : ", ") + assignment.Override();
  return text;
}

/// Reads one run's scenario strictly and checks its PDE parameters; errors name the run.
void CheckRun(const BatchPlan& plan, const PlannedRun& run, const ScenarioNode& sweep_node,
              PluginRegistry& registry) {
  try {
    const Scenario scenario =
        LoadScenarioText(plan.scenario_text, plan.scenario_file.string(), run.overrides);
    registry.LoadPluginPaths(scenario.pde.plugin_path);  // as the run itself will
    registry.CreateModel(scenario.pde.plugin, scenario.pde.parameters, "pde.parameters");
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: sweep run '{}' ({}): {}", sweep_node.Location(), run.sweep_run.id,
                                 Describe(run.sweep_run), error.what()));
  }
}

/// Keep the run's file, or why not.
std::string Judge(const PlannedRun& run, const BatchPlan& plan, bool force, bool strict) {
  const RunRecord record = ReadRunRecord(run.file);
  switch (record.state) {
    case RunRecord::State::kMissing:
      return "new";
    case RunRecord::State::kUnreadable:
      return "unreadable";
    case RunRecord::State::kRunning:
      return "running";
    case RunRecord::State::kFailed:
      return "failed";
    case RunRecord::State::kComplete:
      break;
  }
  if (force) return "forced";
  // Written before the metrics vocabulary of docs/metrics.md: its summary columns would differ.
  const bool current_metrics = std::any_of(record.metrics.begin(), record.metrics.end(),
                                           [](const auto& metric) { return metric.first == "decay_rate_spectrum"; });
  if (!current_metrics) return "stale";
  // Kept from a run without --strict, it would not have completed with it.
  if (strict && record.verification == "missed") return "missed verification";
  try {
    const std::string current =
        RunFingerprint(plan.scenario_text, plan.scenario_file.string(), run.overrides);
    const std::string stored = RunFingerprint(record.scenario_yaml, record.scenario_file, record.overrides);
    return current == stored ? "complete" : "stale";
  } catch (const InputError&) {
    return "stale";  // the stored scenario does not even parse: not this run
  }
}

}  // namespace

std::size_t BatchPlan::CountToRun() const {
  return static_cast<std::size_t>(
      std::count_if(runs.begin(), runs.end(), [](const auto& run) { return run.run; }));
}

std::string RunFingerprint(const std::string& scenario_yaml, const std::string& source_name,
                           const std::vector<std::string>& overrides) {
  ScenarioNode root = ScenarioNode::LoadString(scenario_yaml, source_name);
  for (const auto& assignment : overrides) root.Override(assignment);
  return CanonicalYaml(root, "sweep");
}

BatchPlan PlanBatch(const BatchOptions& options, PluginRegistry& registry) {
  const Scenario base = LoadScenario(options.scenario_file, options.overrides);
  if (!base.sweep) {
    throw InputError(
        fmt::format("{}: no 'sweep' section: a batch needs one (docs/batch.md); use "
                    "'pdeode run' for a single run",
                    options.scenario_file.string()));
  }
  BatchPlan plan;
  plan.scenario_file = options.scenario_file;
  plan.scenario_text = base.text;
  plan.directory = options.directory;
  plan.strict = options.strict;
  plan.sweep = ExpandSweep(*base.sweep);
  CheckSetsAgainstSweep(options.overrides, plan.sweep, *base.sweep);
  for (const auto& sweep_run : plan.sweep.runs) {
    PlannedRun run;
    run.sweep_run = sweep_run;
    run.overrides = options.overrides;
    for (const auto& assignment : sweep_run.assignments) run.overrides.push_back(assignment.Override());
    run.file = options.directory / (sweep_run.id + ".h5");
    run.log = options.directory / "logs" / (sweep_run.id + ".log");
    CheckRun(plan, run, *base.sweep, registry);
    run.reason = Judge(run, plan, options.force, options.strict);
    run.run = run.reason != "complete";
    plan.runs.push_back(std::move(run));
    if (options.progress) options.progress(plan.runs.size(), plan.sweep.runs.size());
  }
  return plan;
}

}  // namespace pdeode::batch
