// `pdeode design SCENARIO [-o FILE.h5] [--set key.path=value ...] [--force]`: the design only. Prints σ(E1), the PBH
// margins, ΠB1 or C1Π, K, L and the achieved eigenvalues (for design.method: backstepping, the
// law of bs.md and its gains); with -o writes the /design group.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/core/version.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/storage/design_record.h"
#include "pdeode/simulation/run.h"

namespace pdeode::cli {

CommandAction AddDesignCommand(CLI::App& app, HostContext& context) {
  struct Options {
    std::string scenario;
    std::string output;
    bool force{false};
    std::vector<std::string> overrides;
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand("design", "run the design of a scenario and print its summary");
  command->add_option("scenario", options->scenario, "scenario YAML file")->required();
  command->add_option("-o,--output", options->output, "write the /design group to this HDF5 file");
  command->add_flag("--force", options->force, "overwrite an existing output file");
  command->add_option("--set", options->overrides,
                      "override a scenario value, e.g. --set design.method=backstepping (repeatable)");
  return [&context, options]() {
    const Scenario scenario = LoadScenario(options->scenario, options->overrides);
    if (!options->output.empty() && std::filesystem::exists(options->output) && !options->force) {
      throw InputError(fmt::format("{}: output file exists; use --force to overwrite it", options->output));
    }
    const auto prepared = simulation::PrepareDesign(scenario, context.Registry(), GetLogger("pdeode.design"));
    if (!prepared.design) {
      throw InputError(fmt::format("{}: simulation.loop is 'open': there is no design to make", scenario.source_name));
    }
    const auto& design = *prepared.design;
    std::fputs(FormatDesignSummary(design).c_str(), stdout);
    if (!options->output.empty()) {
      H5File file(options->output, H5File::Mode::kTruncate);
      file.SetAttribute("/", "status", std::string("running"));
      file.SetAttribute("/", "pdeode_version", std::string(kVersion));
      file.SetAttribute("/", "scenario_yaml", scenario.text);
      file.SetAttribute("/", "scenario_file", scenario.source_name);
      WriteDesignGroup(file, design);
      file.SetAttribute("/", "status", std::string("complete"));
      file.Flush();
      std::printf("wrote %s\n", options->output.c_str());
    }
    return 0;
  };
}

}  // namespace pdeode::cli
