// `pdeode design SCENARIO [-o FILE.h5] [--set key.path=value ...] [--force] [--strict]`: the design only. Prints σ(E1), the PBH
// margins, ΠB1 or C1Π, K, L and the achieved eigenvalues (for design.method: backstepping, the
// law and its gains) and the verification of the nominal closed loop; with -o writes the /design
// and /verification groups.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "json_summary.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/synthesis/design.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/simulation/run.h"

namespace pdeode::cli {

CommandAction AddDesignCommand(CLI::App& app, HostContext& context) {
  struct Options {
    std::string scenario;
    std::string output;
    bool force{false};
    bool strict{false};
    bool json{false};
    std::vector<std::string> overrides;
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand("design", "run the design of a scenario and print its summary");
  command->add_option("scenario", options->scenario, "scenario YAML file")->required();
  command->add_option("-o,--output", options->output, "write the /design group to this HDF5 file");
  command->add_flag("--force", options->force, "overwrite an existing output file");
  command->add_flag("--strict", options->strict,
                    "refuse (exit 2) a design whose closed loop misses the eigenvalues it promised");
  command->add_option("--set", options->overrides,
                      "override a scenario value, e.g. --set design.method=backstepping (repeatable)");
  command->add_flag("--json", options->json, "print the design as one JSON object (docs/json-output.md)");
  return [&context, options]() {
    const Scenario scenario = LoadOneRunScenario(options->scenario, options->overrides);
    if (!options->output.empty()) PrepareOutputPath(options->output, options->force);
    const auto prepared = simulation::PrepareDesign(scenario, context.Registry(), GetLogger("pdeode.design"));
    if (!prepared.design) {
      throw InputError(fmt::format("{}: simulation.loop is 'open': there is no design to make", scenario.source_name));
    }
    const auto& design = *prepared.design;
    if (options->json) {
      std::fputs(DesignJson(scenario, design, prepared.verification ? &*prepared.verification : nullptr).c_str(),
                 stdout);
    } else {
      std::fputs(synthesis::FormatDesignSummary(design).c_str(), stdout);
      if (prepared.verification) {
        std::printf("  verification: %s\n", prepared.verification->Summary().c_str());
        for (const auto& finding : prepared.verification->findings) std::printf("    %s\n", finding.c_str());
      }
    }
    std::fflush(stdout);
    simulation::ReportVerification(prepared, options->strict, GetLogger("pdeode.design"));
    if (!options->output.empty()) {
      RunFileWriter file(options->output, /*overwrite=*/true,
                         simulation::DesignFileHeader(scenario, options->overrides));
      file.WriteDesign(design);
      if (prepared.verification) file.WriteVerification(*prepared.verification);
      file.MarkComplete();
      std::fprintf(options->json ? stderr : stdout, "wrote %s\n", options->output.c_str());
    }
    return 0;
  };
}

}  // namespace pdeode::cli
