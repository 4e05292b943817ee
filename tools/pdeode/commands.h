#pragma once
// The subcommands of the `pdeode` host. Each file command_<name>.cpp adds one subcommand to the
// CLI11 app and returns the function to run when it is chosen.

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pdeode/plugin/registry.h"

namespace pdeode::cli {

/// Options shared by every subcommand and the plugin registry they use.
struct HostContext {
  std::string log_level{"warn"};
  std::vector<std::string> plugin_paths;  ///< --plugin-path, searched after the default path
  /// Scans the default path and --plugin-path folders once; later calls return the same registry.
  PluginRegistry& Registry();

 private:
  std::unique_ptr<PluginRegistry> registry_;
};

using CommandAction = std::function<int()>;

CommandAction AddPluginsCommand(CLI::App& app, HostContext& context);

}  // namespace pdeode::cli
