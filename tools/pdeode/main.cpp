// pdeode: the command line host. Every user error ends here as one line on stderr and a non-zero
// exit code; internal invariants abort with their location (framework/include/pdeode/core/error.h).

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include "commands.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/core/version.h"

namespace pdeode::cli {

PluginRegistry& HostContext::Registry() {
  if (!registry_) {
    registry_ = std::make_unique<PluginRegistry>(GetLogger("pdeode.plugins"));
    registry_->ScanDefaultPath();
    for (const auto& folder : plugin_paths) {
      if (std::filesystem::is_directory(folder)) {
        registry_->ScanFolder(folder);
      } else {
        registry_->LoadFile(folder);
      }
    }
  }
  return *registry_;
}

}  // namespace pdeode::cli

int main(int argc, char** argv) {
  using namespace pdeode;
  cli::HostContext context;
  CLI::App app{"pdeode: PDE-ODE cascades -- PDE plugins, Sylvester and backstepping designs, "
               "closed-loop simulation",
               "pdeode"};
  app.set_version_flag("--version", std::string("pdeode ") + kVersion);
  app.require_subcommand(1);
  app.add_option("--log-level", context.log_level,
                 "trace|debug|info|warn|error|critical|off (SPDLOG_LEVEL also works, e.g. "
                 "SPDLOG_LEVEL=pdeode.plugins=debug)")
      ->capture_default_str();
  app.add_option("--plugin-path", context.plugin_paths,
                 "extra plugin folder or file, searched after the build folder and "
                 "PDEODE_PLUGIN_PATH (repeatable)");

  std::map<const CLI::App*, cli::CommandAction> actions;
  const auto add = [&](cli::CommandAction action) {
    actions.emplace(app.get_subcommands({}).back(), std::move(action));
  };
  add(cli::AddPluginsCommand(app, context));
  add(cli::AddPluginCheckCommand(app, context));
  add(cli::AddDesignCommand(app, context));
  add(cli::AddRunCommand(app, context));
  add(cli::AddCompareCommand(app, context));
  add(cli::AddBatchCommand(app, context));
  add(cli::AddReportCommand(app, context));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }

  try {
    SetLogLevel(context.log_level);
    LoadLogLevelsFromEnvironment();  // SPDLOG_LEVEL refines --log-level per logger
    for (const auto& [subcommand, action] : actions) {
      if (subcommand->parsed()) return action();
    }
  } catch (const Error& error) {
    std::fprintf(stderr, "pdeode: error: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pdeode: unexpected failure: %s\n", error.what());
    return 3;
  }
  return 1;
}
