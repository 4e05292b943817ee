// `pdeode plugins [--verbose] [--json]`: every plugin found, with version and file; --verbose adds
// the parameter schema (name, type, default, allowed values, unit, doc); --json prints all of it.

#include <fmt/format.h>

#include <cstdio>

#include "commands.h"
#include "json_summary.h"

namespace pdeode::cli {

CommandAction AddPluginsCommand(CLI::App& app, HostContext& context) {
  auto* command = app.add_subcommand("plugins", "list the PDE plugins found and what they offer");
  auto verbose = std::make_shared<bool>(false);
  command->add_flag("-v,--verbose", *verbose, "also print each plugin's parameter schema");
  auto json = std::make_shared<bool>(false);
  command->add_flag("--json", *json, "print the plugins and their schemas as one JSON object (docs/json-output.md)");
  return [&context, verbose, json]() {
    const auto listing = context.Registry().List();
    if (*json) {
      std::fputs(PluginsJson(listing).c_str(), stdout);
      return listing.empty() ? 1 : 0;
    }
    if (listing.empty()) {
      std::printf("no plugins found (searched %s and PDEODE_PLUGIN_PATH)\n",
                  PluginRegistry::BuiltInFolder().string().c_str());
      return 1;
    }
    for (const auto& plugin : listing) {
      std::printf("%-14s %-8s %s\n", plugin.name.c_str(), plugin.version.c_str(),
                  plugin.file.string().c_str());
      if (!*verbose) continue;
      std::printf("    %s\n", plugin.description.c_str());
      std::printf("    %-20s %-16s %-12s %-28s %-8s %s\n", "parameter", "type", "default",
                  "allowed", "unit", "meaning");
      for (const auto& spec : plugin.schema->specs()) {
        std::printf("    %-20s %-16s %-12s %-28s %-8s %s\n", spec.name.c_str(), ToString(spec.type),
                    spec.DefaultText().c_str(), spec.AllowedText().c_str(),
                    spec.unit.empty() ? "-" : spec.unit.c_str(), spec.doc.c_str());
      }
      std::printf("\n");
    }
    return 0;
  };
}

}  // namespace pdeode::cli
