#pragma once
// The subcommands of the `pdeode` host. Each file command_<name>.cpp adds one subcommand to the
// CLI11 app and returns the function to run when it is chosen.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"

namespace pdeode::cli {

/// Options shared by every subcommand and the plugin registry they use.
struct HostContext {
  std::string log_level{"warn"};
  std::vector<std::string> plugin_paths;  ///< --plugin-path, searched after the default path
  /// --plugin-timeout: seconds one call into plugin code may take (plugin/call_limit.h); 0: none.
  double plugin_timeout = 600.0;
  /// Scans the default path and --plugin-path folders once; later calls return the same registry.
  PluginRegistry& Registry();

 private:
  std::unique_ptr<PluginRegistry> registry_;
};

using CommandAction = std::function<int()>;

/// A check of a finite number above `floor` (or at it, with `floor_allowed`), with its own
/// message "got 'TEXT', expected EXPECTED" (CLI::PositiveNumber prints DBL_MAX's 309 digits and
/// lets "nan" through); `name` is the value's name in --help.
inline CLI::Validator FiniteNumberAbove(double floor, bool floor_allowed, std::string expected, std::string name) {
  return CLI::Validator(
      [floor, floor_allowed, expected](std::string& text) {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool number = !text.empty() && end == text.c_str() + text.size();
        const bool above = floor_allowed ? value >= floor : value > floor;
        return number && std::isfinite(value) && above ? std::string() : "got '" + text + "', expected " + expected;
      },
      std::move(name));
}

CommandAction AddPluginsCommand(CLI::App& app, HostContext& context);
CommandAction AddPluginCheckCommand(CLI::App& app, HostContext& context);
CommandAction AddDesignCommand(CLI::App& app, HostContext& context);
CommandAction AddRunCommand(CLI::App& app, HostContext& context);
CommandAction AddCompareCommand(CLI::App& app, HostContext& context);
CommandAction AddBatchCommand(CLI::App& app, HostContext& context);
CommandAction AddReportCommand(CLI::App& app, HostContext& context);

/// Parses `key=value` strings (from --set) into raw parameters for a schema.
std::map<std::string, RawParameter> ParseAssignments(const std::vector<std::string>& assignments);

/// The stem of a command's default output under out/: the scenario's name (one file name, as the
/// loader checks) or else its file's stem, never "", "." or ".." (a file named "...yaml"), so
/// that the default output stays in out/.
std::string DefaultOutputStem(const std::string& scenario_name, const std::string& scenario_file);

/// The scenario of a one-run command (design, run, compare), its overrides applied. A `sweep`
/// section is not used by these commands, but it is checked as `batch` would check it: a mistake
/// in it is found now, not when the batch starts.
Scenario LoadOneRunScenario(const std::string& file, const std::vector<std::string>& overrides);

}  // namespace pdeode::cli
