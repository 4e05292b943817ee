#pragma once
/// @file
/// Named loggers. The host creates them (`pdeode.host`, `pdeode.plugin.<name>`, ...) in the one
/// spdlog registry that lives in the shared framework library, and hands them to plugins through
/// `HostServices`. Plugins never create loggers or look them up by name.

#include <spdlog/logger.h>

#include <memory>
#include <string>

namespace pdeode {

/// Returns the logger `name`, creating it (stderr sink, the current global level) if needed.
/// Levels come from `SetLogLevel` and from `SPDLOG_LEVEL` (e.g. `SPDLOG_LEVEL=pdeode.host=debug`).
std::shared_ptr<spdlog::logger> GetLogger(const std::string& name);

/// Sets the level of every pdeode logger: trace, debug, info, warn, error, critical, off.
/// @throws InputError for an unknown level name.
void SetLogLevel(const std::string& level);

/// Reads `SPDLOG_LEVEL` once (call from main before creating loggers).
void LoadLogLevelsFromEnvironment();

/// What the host gives a plugin when it creates a model.
struct HostServices {
  std::shared_ptr<spdlog::logger> logger;  ///< never null: `pdeode.plugin.<name>`
};

}  // namespace pdeode
