// `pdeode plugin-check NAME [--set key=value ...] [--json] [-N n ...]`: the conformance check of
// one plugin configuration (framework/include/pdeode/pde/conformance.h). Exit status 0 when every
// check passes, 1 when one fails, 2 for bad input.

#include <fmt/format.h>

#include <cstdio>

#include "commands.h"
#include "pdeode/core/memory.h"
#include "pdeode/core/error.h"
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

CommandAction AddPluginCheckCommand(CLI::App& app, HostContext& context) {
  struct Options {
    std::string plugin;
    std::vector<std::string> assignments;
    std::vector<int> resolutions;
    bool json{false};
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "plugin-check",
      "check a plugin's discrete view against its exact view: G_h(s) -> G(s) with the observed "
      "order, eigenvalues, spectrum location");
  command->add_option("plugin", options->plugin, "plugin name (see `pdeode plugins`)")->required();
  command->add_option("--set", options->assignments,
                      "parameter value, e.g. --set length=2 --set input_type=value (repeatable)");
  command->add_option("-N,--resolution", options->resolutions,
                      "resolutions to compare (default: N/2, N, 2N of the plugin's default N)");
  command->add_flag("--json", options->json, "print the report as JSON");
  return [&context, options]() {
    const auto model = context.Registry().CreateModel(
        options->plugin, ParseAssignments(options->assignments), "--set");
    ConformanceOptions conformance;
    conformance.resolutions = options->resolutions;
    double nodes = 0;
    for (int n : options->resolutions) nodes += n;
    // Measured: 350 MB for the diffusion plugin's checks at N = 4e5 (0.9 kB a node), doubled
    // for two-state plugins.
    RefuseBeyondMemory(2e3 * nodes, fmt::format("-N {}", nodes), "about 2 kB per grid node of the checked resolutions");
    const auto report = RunConformance(*model, options->plugin, conformance);
    const std::string text = options->json ? report.ToJson() : report.ToText();
    std::fputs(text.c_str(), stdout);
    return report.passed() ? 0 : 1;
  };
}

}  // namespace pdeode::cli
