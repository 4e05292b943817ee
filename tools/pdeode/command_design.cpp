// `pdeode design SCENARIO [-o FILE.h5] [--force]`: the design only. Prints σ(E1), the PBH
// margins, ΠB1 or C1Π, K, L and the achieved eigenvalues; with -o writes the /design group.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/core/version.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/storage/design_record.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace pdeode::cli {

CommandAction AddDesignCommand(CLI::App& app, HostContext& context) {
  struct Options {
    std::string scenario;
    std::string output;
    bool force{false};
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand("design", "run the design of a scenario and print its summary");
  command->add_option("scenario", options->scenario, "scenario YAML file")->required();
  command->add_option("-o,--output", options->output, "write the /design group to this HDF5 file");
  command->add_flag("--force", options->force, "overwrite an existing output file");
  return [&context, options]() {
    const Scenario scenario = LoadScenario(options->scenario);
    if (!options->output.empty() && std::filesystem::exists(options->output) && !options->force) {
      throw InputError(fmt::format("{}: output file exists; use --force to overwrite it", options->output));
    }
    if (scenario.design.method != DesignMethod::kSylvester) {
      throw InputError(fmt::format("{}: design.method '{}' is not available yet; use 'sylvester'",
                                   scenario.source_name, ToString(scenario.design.method)));
    }
    auto& registry = context.Registry();
    for (const auto& path : scenario.pde.plugin_path) {
      if (std::filesystem::is_directory(path)) registry.ScanFolder(path); else registry.LoadFile(path);
    }
    const auto model = registry.CreateModel(scenario.pde.plugin, scenario.pde.parameters, "pde.parameters");
    const synthesis::DesignPde pde(*model, scenario.pde.role, scenario.pde.resolution);
    const auto design = synthesis::DesignSylvester(scenario.plant, pde, scenario.design,
                                                   scenario.pde.role, GetLogger("pdeode.design"));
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
