// `pdeode compare SCENARIO [-o DIR] [--designs sylvester,backstepping] [--set k=v ...]
// [--no-margin] [--no-plot] [--force]`: the scenario once per design, side by side
// (framework/include/pdeode/analysis/compare.h): run files, DIR/comparison.{md,csv}, overlay PNGs.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "json_summary.h"
#include "plot_script.h"
#include "pdeode/analysis/compare.h"
#include "pdeode/synthesis/design.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"

namespace pdeode::cli {

CommandAction AddCompareCommand(CLI::App& app, HostContext& context) {
  struct Options {
    std::string scenario;
    std::string output;
    std::vector<std::string> designs;
    std::vector<std::string> overrides;
    bool no_margin{false};
    bool no_plot{false};
    bool force{false};
    bool json{false};
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "compare",
      "run a scenario once per design (default: the scenario's compare.designs, i.e. sylvester and "
      "backstepping) with the same plant, PDE, initial data and perturbation; print and write a "
      "comparison table (Markdown and CSV) with decay rates, control effort, time to 1%, "
      "robustness margin and design time; draw overlay plots of |w| and u");
  command->add_option("scenario", options->scenario, "scenario YAML file")->required();
  command->add_option("-o,--output", options->output, "output folder (default out/<scenario name>-compare)");
  std::string registered;
  for (const auto& method : synthesis::DesignMethods()) registered += (registered.empty() ? "" : ", ") + method.name;
  command->add_option("--designs", options->designs,
                      "designs to run, comma-separated (registered methods: " + registered + ")")
      ->delimiter(',');
  command->add_option("--set", options->overrides,
                      "override a scenario value for every design, e.g. --set pde.resolution=50 (repeatable)");
  command->add_flag("--no-margin", options->no_margin, "skip the robustness-margin search");
  command->add_flag("--no-plot", options->no_plot, "do not draw the PNGs");
  command->add_flag("--force", options->force, "overwrite existing outputs");
  command->add_flag("--json", options->json, "print the comparison as one JSON object (docs/json-output.md)");
  return [&context, options]() {
    analysis::CompareOptions compare;
    compare.overrides = options->overrides;
    compare.force = options->force;
    if (options->no_margin) compare.margin = false;
    if (!options->designs.empty()) {
      std::vector<MethodName> methods;
      for (const auto& name : options->designs) {
        for (const auto& listed : methods) {
          if (listed.name == name) throw InputError(fmt::format("--designs: '{}' is listed twice", name));
        }
        methods.push_back(MethodName{name, InputLocation{"--designs"}});
      }
      compare.designs = methods;
    }
    if (options->output.empty()) {
      const Scenario scenario = LoadOneRunScenario(options->scenario, options->overrides);
      compare.output_dir =
          std::filesystem::path("out") / (DefaultOutputStem(scenario.name, options->scenario) + "-compare");
    } else {
      compare.output_dir = options->output;
    }
    compare.progress = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
    // The overlay plots are drawn from the finished run files while the margins are searched
    // (the plot's line comes before the table: the table is printed once it is done).
    std::unique_ptr<BackgroundPlot> plot;
    if (!options->no_plot) {
      compare.on_runs_written = [&](const analysis::Comparison& ran) -> std::function<void()> {
        std::vector<std::string> arguments;
        for (const auto& design : ran.designs) {
          if (!design.file.empty()) arguments.push_back(design.file.string());
        }
        if (arguments.empty()) return nullptr;
        arguments.push_back("-o");
        arguments.push_back((compare.output_dir / ran.scenario_name).string());
        plot = std::make_unique<BackgroundPlot>(PlotScriptPath("PDEODE_PLOT_COMPARE_SCRIPT", "plot_compare.py"),
                                                arguments, options->json);
        return [&plot] { plot->Wait(); };
      };
    }
    const auto comparison =
        analysis::CompareDesigns(options->scenario, context.Registry(), compare, GetLogger("pdeode.compare"));
    if (options->json) {
      std::fputs(ComparisonJson(comparison).c_str(), stdout);
    } else {
      std::fputs(analysis::FormatComparisonMarkdown(comparison).c_str(), stdout);
      std::printf("\nwrote %s and %s\n", comparison.markdown.c_str(), comparison.csv.c_str());
    }
    int complete = 0;
    for (const auto& design : comparison.designs) complete += design.complete() ? 1 : 0;
    // Refused designs are results (the table says why); no design at all is a failure.
    return complete > 0 ? 0 : 1;
  };
}

}  // namespace pdeode::cli
