// pdeode: the command line host. Every user error ends here as one line on stderr and a non-zero
// exit code; internal invariants abort with their location (framework/include/pdeode/core/error.h).

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <new>
#include <string>

#include "commands.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/core/version.h"
#include "pdeode/plugin/call_limit.h"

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

namespace {

/// Messages are printed as one line: control characters (a newline or ESC in an echoed value)
/// become spaces.
std::string OneLine(const std::string& text) {
  std::string line = text;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  for (char& c : line) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pdeode;
  cli::HostContext context;
  CLI::App app{"pdeode: PDE-ODE cascades -- PDE plugins, Sylvester and backstepping designs, "
               "closed-loop simulation",
               "pdeode"};
  app.set_version_flag("--version", std::string("pdeode ") + kVersion);
  app.require_subcommand(1);
  // Global options (--log-level, --plugin-path) are accepted after the subcommand too.
  app.fallthrough();
  app.add_option("--log-level", context.log_level,
                 "trace|debug|info|warn|error|critical|off (SPDLOG_LEVEL also works, e.g. "
                 "SPDLOG_LEVEL=pdeode.plugins=debug)")
      ->capture_default_str();
  app.add_option("--plugin-path", context.plugin_paths,
                 "extra plugin folder or file, searched after the build folder and "
                 "PDEODE_PLUGIN_PATH (repeatable)");
  app.add_option("--plugin-timeout", context.plugin_timeout,
                 "seconds one call into a plugin (loading it, a discretization, a transfer function "
                 "value) may take before pdeode ends with an error naming the plugin; 0: no limit")
      ->check(cli::FiniteNumberAbove(0.0, true, "seconds (0 for no limit)", "SECONDS"))
      ->capture_default_str();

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
    if (error.get_exit_code() == 0) return app.exit(error);  // --help, --version
    if (dynamic_cast<const CLI::RequiredError*>(&error) != nullptr && app.get_subcommands().empty()) {
      // No command was recognised: name what was given instead, and the commands there are.
      std::string given;
      for (int i = 1; i < argc && given.empty(); ++i) {
        const std::string word = argv[i];
        if (word.empty() || word[0] != '-') {
          given = word;
          continue;
        }
        // An option followed by its value (--log-level info): the value is not a command.
        const CLI::Option* option = word.find('=') == std::string::npos ? app.get_option_no_throw(word) : nullptr;
        if (option != nullptr && option->get_type_size() > 0) ++i;
      }
      std::string commands;
      for (const auto* subcommand : app.get_subcommands({})) {
        commands += (commands.empty() ? "" : ", ") + subcommand->get_name();
      }
      std::fprintf(stderr, "pdeode: error: %s; the commands are %s (see 'pdeode --help')\n",
                   given.empty() ? "no command given" : OneLine("unknown command '" + given + "'").c_str(),
                   commands.c_str());
      return 2;
    }
    // A command-line error is bad input like any other: one line, exit 2.
    std::fprintf(stderr, "pdeode: error: %s (see 'pdeode --help')\n", OneLine(error.what()).c_str());
    return 2;
  }

  try {
    SetLogLevel(context.log_level);
    SetPluginCallLimit(context.plugin_timeout);
    LoadLogLevelsFromEnvironment();  // SPDLOG_LEVEL refines --log-level per logger
    for (const auto& [subcommand, action] : actions) {
      if (!subcommand->parsed()) continue;
      // `-o ""` is a mistake, not a request for the default name.
      const CLI::Option* output = subcommand->get_option_no_throw("--output");
      if (output != nullptr && output->count() > 0 && output->as<std::string>().empty()) {
        throw InputError("-o: the output name is empty (leave -o out for the default)");
      }
      const CLI::Option* design = subcommand->get_option_no_throw("--design");
      if (design != nullptr && design->count() > 0 && design->as<std::string>().empty()) {
        throw InputError("--design: the file name is empty (leave --design out to design again)");
      }
      return action();
    }
  } catch (const Error& error) {
    std::fprintf(stderr, "pdeode: error: %s\n", OneLine(error.what()).c_str());
    return 2;
  } catch (const std::filesystem::filesystem_error& error) {
    // A path the system refuses (too long, a symlink loop, no permission): the user's input.
    std::fprintf(stderr, "pdeode: error: %s\n", OneLine(error.what()).c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "pdeode: error: out of memory: the request needs more memory than this machine "
                         "has (lower pde.resolution or -N)\n");
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pdeode: unexpected failure: %s\n", error.what());
    return 3;
  } catch (...) {
    // Only plugin code throws what is no std::exception (the host wraps its calls into models and
    // factories; this catches the rest, e.g. a schema that throws when asked again).
    std::fprintf(stderr, "pdeode: error: a plugin threw something that is not a std::exception (a defect of the "
                         "plugin; `pdeode plugins -v` lists the loaded ones)\n");
    return 2;
  }
  return 1;
}
