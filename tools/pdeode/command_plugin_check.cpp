// `pdeode plugin-check NAME [--set key=value ...] [--each] [--json] [-N n ...]`: the conformance
// check of one plugin configuration, or with --each of every choice value, every pair of choice
// changes, and each real or integer parameter off its default, sign-changed and at its range ends
// (framework/include/pdeode/pde/conformance.h). Exit status 0 when every
// check passes, 1 when one fails, 2 for bad input or a plugin that breaks the contract.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "commands.h"
#include "pdeode/core/error.h"
#include "pdeode/core/memory.h"
#include "pdeode/pde/conformance.h"

namespace pdeode::cli {

std::map<std::string, RawParameter> ParseAssignments(const std::vector<std::string>& assignments) {
  std::map<std::string, RawParameter> raw;
  for (const auto& assignment : assignments) {
    const auto equals = assignment.find('=');
    PDEODE_THROW_UNLESS(equals != std::string::npos && equals > 0,
                        "--set '{}': expected key=value", assignment);
    raw[assignment.substr(0, equals)] = RawParameter{assignment.substr(equals + 1), "--set"};
  }
  return raw;
}

namespace {

/// A value of a real parameter away from its default and inside its range: 1.5 times the
/// default (0.5 for a zero default), pulled halfway back toward the default at a bound; for a
/// default on its upper bound (a sensor at the tip, 1 in (0, 1]), the default over 1.5.
double OffDefault(const ParameterSpec& spec, double value) {
  const auto pulled_in = [&](double candidate) {
    if (spec.maximum && candidate > *spec.maximum) candidate = 0.5 * (value + *spec.maximum);
    const bool below = spec.minimum && (spec.minimum_exclusive ? candidate <= *spec.minimum : candidate < *spec.minimum);
    if (below) candidate = 0.5 * (value + *spec.minimum);
    return candidate;
  };
  const double candidate = pulled_in(value != 0.0 ? 1.5 * value : 0.5);
  return candidate != value ? candidate : pulled_in(value != 0.0 ? value / 1.5 : -0.5);
}

/// Whether `value` is inside the spec's range.
bool Allowed(const ParameterSpec& spec, double value) {
  if (spec.minimum && (spec.minimum_exclusive ? value <= *spec.minimum : value < *spec.minimum)) return false;
  return !(spec.maximum && value > *spec.maximum);
}

/// The values --each tries for a real parameter with default `value`: one off the default, the
/// sign change of each of the two (a branch for negative values, e.g. a damping of either sign),
/// and the finite ends of the range the schema allows (a range end is where an ill-posed or
/// degenerate operator hides when the schema is too wide). Integers: their range ends. Ends more
/// than 100 times the default's size (or 100 for a zero default) away are left out: they test the
/// arithmetic of the check (G_h at round-off), not the plugin's contract.
std::vector<double> TriedValues(const ParameterSpec& spec, double value) {
  std::vector<double> tried;
  const double reach = 100.0 * std::max(1.0, std::abs(value));
  const auto add = [&](double candidate) {
    if (!std::isfinite(candidate) || candidate == value || !Allowed(spec, candidate)) return;
    if (std::abs(candidate - value) > reach) return;
    if (std::find(tried.begin(), tried.end(), candidate) == tried.end()) tried.push_back(candidate);
  };
  if (spec.type != ParameterType::kInteger) {
    const double off = OffDefault(spec, value);
    add(off);
    add(-value);
    add(-off);
  }
  if (spec.minimum && !spec.minimum_exclusive) add(*spec.minimum);
  if (spec.maximum) add(*spec.maximum);
  return tried;
}

/// One configuration of --each: the user's --set values plus the varied ones.
struct Configuration {
  std::vector<std::string> assignments;
  std::vector<std::vector<std::string>> fallbacks;  ///< tried in order if the plugin refuses
};

/// Every choice value, then each real parameter (and each expression that is a plain number) off
/// its default, with the choice changes as fallbacks for a value that only applies with some
/// choice; one change away from the user's configuration. Parameters the user set stay as set.
std::vector<Configuration> EachConfiguration(const ParameterSchema& schema,
                                             const std::vector<std::string>& base, bool pairs) {
  const auto set_by_user = [&base](const std::string& name) {
    for (const auto& assignment : base) {
      if (assignment.rfind(name + "=", 0) == 0) return true;
    }
    return false;
  };
  const auto with = [&base](std::vector<std::string> extra) {
    std::vector<std::string> all = base;
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  std::vector<Configuration> configurations{{base, {}}};
  std::vector<std::pair<std::string, std::string>> choice_changes;  // (parameter, assignment)
  for (const auto& spec : schema.specs()) {
    if (spec.type != ParameterType::kChoice || set_by_user(spec.name)) continue;
    for (const auto& choice : spec.choices) {
      if (choice != spec.DefaultText()) choice_changes.emplace_back(spec.name, spec.name + "=" + choice);
    }
  }
  // A choice value the plugin refuses with the other defaults (an output that is identically
  // zero at that boundary) is tried with each change of another choice.
  for (const auto& [name, change] : choice_changes) {
    Configuration configuration{with({change}), {}};
    for (const auto& [other_name, other] : choice_changes) {
      if (other_name != name) configuration.fallbacks.push_back(with({change, other}));
    }
    configurations.push_back(std::move(configuration));
  }
  // Every pair of changes of two different choices: a branch that only two changes reach (the
  // input at the other end with a flux output there) is exercised too.
  for (std::size_t i = 0; pairs && i < choice_changes.size(); ++i) {
    for (std::size_t j = i + 1; j < choice_changes.size(); ++j) {
      if (choice_changes[i].first == choice_changes[j].first) continue;
      configurations.push_back({with({choice_changes[i].second, choice_changes[j].second}), {}});
    }
  }
  for (const auto& spec : schema.specs()) {
    if (set_by_user(spec.name)) continue;
    // Reals, and expressions whose default is a plain number (a constant coefficient).
    double value = 0.0;
    if (spec.type == ParameterType::kReal) {
      value = std::get<double>(spec.default_value);
    } else if (spec.type == ParameterType::kInteger) {
      value = static_cast<double>(std::get<long long>(spec.default_value));
    } else if (spec.type == ParameterType::kExpression) {
      const std::string text = spec.DefaultText();
      char* end = nullptr;
      value = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) continue;
    } else {
      continue;
    }
    for (const double tried : TriedValues(spec, value)) {
      const std::string assignment = fmt::format("{}={:.10g}", spec.name, tried);
      Configuration configuration{with({assignment}), {}};
      for (const auto& change : choice_changes) configuration.fallbacks.push_back(with({assignment, change.second}));
      configurations.push_back(std::move(configuration));
    }
  }
  return configurations;
}

std::string Joined(const std::vector<std::string>& assignments) {
  std::string text;
  for (const auto& a : assignments) text += (text.empty() ? "" : " ") + a;
  return text.empty() ? "defaults" : text;
}

}  // namespace

CommandAction AddPluginCheckCommand(CLI::App& app, HostContext& context) {
  struct Options {
    std::string plugin;
    std::vector<std::string> assignments;
    std::vector<int> resolutions;
    bool each{false};
    bool no_pairs{false};
    bool json{false};
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "plugin-check",
      "check a plugin against its contract and its discrete view against its exact view: shapes, "
      "G_h(s) -> G(s) and eigenvalues at the declared order, the unstable modes' residue "
      "and projection, the spectrum");
  command->add_option("plugin", options->plugin, "plugin name (see `pdeode plugins`)")->required();
  command->add_option("--set", options->assignments,
                      "parameter value, e.g. --set length=2 --set input_type=value (repeatable)");
  command->add_option("-N,--resolution", options->resolutions,
                      "resolutions to compare (default: N/2, N, 2N of the plugin's default N)");
  command->add_flag("--each", options->each,
                    "also check every choice value, every pair of changes of two choices, and each "
                    "real or integer parameter off its default, with its sign changed and at the ends "
                    "of its range (from the --set configuration)");
  command->add_flag("--no-pairs", options->no_pairs,
                    "with --each, leave out the pairs of choice changes (a plugin with many choices, "
                    "e.g. heat_plate's 282 configurations, checks in a fifth of the time)");
  command->add_flag("--json", options->json, "print the report as JSON (one object per line with --each)");
  return [&context, options]() {
    ConformanceOptions conformance;
    conformance.resolutions = options->resolutions;
    double nodes = 0;
    for (int n : options->resolutions) nodes += n;
    // The sparse part (the dense spectra are bounded where they are computed, pde/conformance.cpp):
    // 0.9 kB a node for the diffusion plugin, doubled for two-state plugins.
    RefuseBeyondMemory(2e3 * nodes, fmt::format("-N {}", nodes), "about 2 kB per grid node of the checked resolutions");

    std::vector<Configuration> configurations{{options->assignments, {}}};
    if (options->each) {
      configurations = EachConfiguration(context.Registry().Get(options->plugin).Schema(), options->assignments,
                                         !options->no_pairs);
    }
    int passed = 0, failed = 0, unsupported = 0;
    std::string contract_error;
    for (std::size_t k = 0; k < configurations.size(); ++k) {
      std::vector<std::vector<std::string>> attempts{configurations[k].assignments};
      attempts.insert(attempts.end(), configurations[k].fallbacks.begin(), configurations[k].fallbacks.end());
      PdeModelPtr model;
      std::vector<std::string> used;
      std::string refusal;
      for (const auto& attempt : attempts) {
        try {
          model = context.Registry().CreateModel(options->plugin, ParseAssignments(attempt), "--set");
          used = attempt;
          break;
        } catch (const InputError& error) {
          // The user's own configuration must be valid; a varied one may not be supported.
          if (k == 0) throw;
          if (refusal.empty()) refusal = error.what();
        }
      }
      if (!model) {
        ++unsupported;
        if (!options->json) {
          std::printf("plugin-check %s with %s: not supported by the plugin (%s)\n", options->plugin.c_str(),
                      Joined(configurations[k].assignments).c_str(), refusal.c_str());
        }
        continue;
      }
      const auto report = RunConformance(*model, options->plugin, conformance);
      std::string text = options->json ? report.ToJson() : report.ToText();
      if (options->each && !options->json) {
        text = fmt::format("[{}/{}] parameters: {}\n", k + 1, configurations.size(), Joined(used)) + text;
      }
      std::fputs(text.c_str(), stdout);
      report.passed() ? ++passed : ++failed;
      if (contract_error.empty()) contract_error = report.contract_error;
    }
    if (options->each && !options->json) {
      std::printf("plugin-check %s --each: %zu configurations: %d passed, %d failed, %d not supported by the plugin\n",
                  options->plugin.c_str(), configurations.size(), passed, failed, unsupported);
    }
    std::fflush(stdout);
    if (!contract_error.empty()) throw PluginError(contract_error);
    return failed == 0 ? 0 : 1;
  };
}

}  // namespace pdeode::cli
