#include "pdeode/core/logging.h"

#include <spdlog/cfg/env.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "pdeode/core/error.h"

namespace pdeode {

std::shared_ptr<spdlog::logger> GetLogger(const std::string& name) {
  if (auto existing = spdlog::get(name)) return existing;
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%n] %^%l%$: %v");
  return logger;
}

void SetLogLevel(const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  // from_str maps unknown names to `off`; accept `off` only when it was asked for.
  PDEODE_THROW_UNLESS(parsed != spdlog::level::off || level == "off",
                      "--log-level: unknown level '{}'; expected one of trace, debug, info, "
                      "warn, error, critical, off",
                      level);
  spdlog::set_level(parsed);
}

void LoadLogLevelsFromEnvironment() { spdlog::cfg::load_env_levels(); }

}  // namespace pdeode
