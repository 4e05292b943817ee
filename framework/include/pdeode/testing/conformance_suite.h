#pragma once
/// @file
/// The installed GoogleTest kit for PDE plugins: one line per plugin configuration.
///
///   #include "pdeode/testing/conformance_suite.h"
///   PDEODE_PLUGIN_CONFORMANCE(DiffusionExample51, "diffusion", {{"input_type", "flux"}});
///   PDEODE_PLUGIN_CONFORMANCE(DiffusionDefaults, "diffusion", {});
///   PDEODE_PLUGIN_CONFORMANCE_AT(MyLag, "/path/to/example_lag.so", "example_lag", {});
///
/// Each line defines the GoogleTest `PluginConformance.<Name>`, which
///  1. loads the plugin through the real PluginRegistry (the folder PDEODE_TEST_PLUGIN_DIR, or
///     the folder / .so file given to the _AT variant), so the host's descriptor, fingerprint,
///     factory and schema checks are part of the test;
///  2. creates the model with the given parameters (strings, exactly as on `--set k=v`) through
///     the host, which checks every result against the plugin contract (pde/contract.h);
///  3. runs the checks of `pdeode plugin-check` (pde/conformance.h): the contract, G_h → G at
///     the declared order, eigenvalues at the declared order, the unstable modes' residue
///     and projection, the spectrum; each failure is one test failure with its reason.
/// The report (with the observed orders) is always printed, so `ctest -V` shows it.
/// Out of tree, `pdeode_add_conformance_test(...)` (the installed CMake package) builds such a
/// test; in this tree, tests/conformance does.
///
/// Header-only: a test needs GoogleTest and pdeode::framework, nothing else. Link gtest_main.

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/pde/conformance.h"
#include "pdeode/pde/operator.h"
#include "pdeode/pde/parameters.h"
#include "pdeode/plugin/registry.h"

namespace pdeode::conformance_suite {

/// Parameter assignments as on the command line: {{"key", "value"}, ...}.
using Assignments = std::vector<std::pair<std::string, std::string>>;

/// One plugin configuration to check.
struct PluginCase {
  std::string plugin;                  ///< the registered plugin name
  Assignments parameters;              ///< user values (strings, validated by the schema)
  std::filesystem::path location;      ///< plugin folder (scanned) or one plugin file
  ConformanceOptions options{};        ///< resolutions, points, slack (defaults as plugin-check)
};

namespace detail {

inline std::string Describe(const PluginCase& c) {
  std::string text = "plugin '" + c.plugin + "'";
  if (c.parameters.empty()) return text + " (defaults)";
  text += " with";
  for (const auto& [key, value] : c.parameters) text += " " + key + "=" + value;
  return text;
}

/// A registry that logs into a string (shown only when something goes wrong).
struct Registry {
  std::ostringstream log;
  std::shared_ptr<spdlog::logger> logger;
  std::unique_ptr<PluginRegistry> registry;
  Registry() {
    logger = std::make_shared<spdlog::logger>(
        "pdeode.conformance", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
    logger->set_level(spdlog::level::debug);
    registry = std::make_unique<PluginRegistry>(logger);
  }
};

inline std::string OrdersLine(const ConformanceReport& report) {
  std::string out = "observed orders (declared " + std::to_string(report.declared_order) + "):";
  for (const auto& check : report.transfer) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.2f", check.observed_order);
    out += "  s=" + std::to_string(check.s.real()) + (check.s.imag() < 0 ? "" : "+") +
           std::to_string(check.s.imag()) + "i: " + (std::isinf(check.observed_order) ? "exact" : buffer);
  }
  return out;
}

}  // namespace detail

/// Everything the kit checks for one configuration, as one line per failure (empty: it passes).
/// `report` (optional) receives plugin-check's report when the model could be created.
inline std::vector<std::string> ConformanceFailures(const PluginCase& c, ConformanceReport* report = nullptr) {
  namespace fs = std::filesystem;
  detail::Registry host;
  std::vector<std::string> failures;
  // 1. Load through the host's registry (descriptor, fingerprint, factory, schema).
  try {
    std::error_code error;
    if (fs::is_directory(c.location, error)) {
      host.registry->ScanFolder(c.location);
    } else if (fs::exists(c.location, error)) {
      host.registry->LoadFile(c.location);
    } else {
      return {"no plugin folder or file " + c.location.string()};
    }
  } catch (const Error& error) {
    return {"loading " + c.location.string() + " failed: " + error.what()};
  }
  if (!host.registry->Has(c.plugin)) {
    return {"no plugin '" + c.plugin + "' in " + c.location.string() + "; registry log:\n" + host.log.str()};
  }
  if (host.registry->Get(c.plugin).Description().empty()) failures.push_back("Description() is empty");

  // 2. The model, through the host (every result checked against the contract).
  std::map<std::string, RawParameter> raw;
  for (const auto& [key, value] : c.parameters) raw[key] = RawParameter{value, "PDEODE_PLUGIN_CONFORMANCE"};
  PdeModelPtr model;
  try {
    model = host.registry->CreateModel(c.plugin, raw, "parameters");
  } catch (const Error& error) {
    failures.push_back(std::string("CreateModel failed: ") + error.what());
    return failures;
  }

  // 3. plugin-check's checks.
  ConformanceReport local;
  ConformanceReport& result = report ? *report : local;
  try {
    result = RunConformance(*model, c.plugin, c.options);
  } catch (const Error& error) {
    failures.push_back(std::string("RunConformance refused: ") + error.what());
    return failures;
  }
  failures.insert(failures.end(), result.failures.begin(), result.failures.end());
  return failures;
}

/// Runs the whole suite on one configuration (what each PDEODE_PLUGIN_CONFORMANCE line calls).
inline void CheckPlugin(const PluginCase& c) {
  SCOPED_TRACE(detail::Describe(c));
  ConformanceReport report;
  const std::vector<std::string> failures = ConformanceFailures(c, &report);
  if (!report.transfer.empty()) {
    std::cout << report.ToText() << "  " << detail::OrdersLine(report) << "\n" << std::flush;
    ::testing::Test::RecordProperty("observed_orders", detail::OrdersLine(report));
  }
  for (const auto& failure : failures) ADD_FAILURE() << detail::Describe(c) << ": " << failure;
}

inline void CheckPlugin(const std::filesystem::path& location, const std::string& plugin,
                        const Assignments& parameters) {
  CheckPlugin(PluginCase{plugin, parameters, location, {}});
}

}  // namespace pdeode::conformance_suite

/// PDEODE_PLUGIN_CONFORMANCE(TestName, "plugin", {{"key", "value"}, ...});  ({} = defaults)
/// Loads the plugin from the build's plugin folder (PDEODE_TEST_PLUGIN_DIR).
#define PDEODE_PLUGIN_CONFORMANCE(TestName, plugin_name, ...)                             \
  TEST(PluginConformance, TestName) {                                                     \
    ::pdeode::conformance_suite::CheckPlugin(PDEODE_CONFORMANCE_DEFAULT_DIR, plugin_name, \
                                             ::pdeode::conformance_suite::Assignments     \
                                             __VA_ARGS__);                                \
  }                                                                                       \
  static_assert(true, "")

/// PDEODE_PLUGIN_CONFORMANCE_AT(TestName, folder_or_file, "plugin", {{"key", "value"}, ...});
#define PDEODE_PLUGIN_CONFORMANCE_AT(TestName, location, plugin_name, ...)                \
  TEST(PluginConformance, TestName) {                                                     \
    ::pdeode::conformance_suite::CheckPlugin(location, plugin_name,                       \
                                             ::pdeode::conformance_suite::Assignments     \
                                             __VA_ARGS__);                                \
  }                                                                                       \
  static_assert(true, "")

#ifdef PDEODE_TEST_PLUGIN_DIR
#define PDEODE_CONFORMANCE_DEFAULT_DIR ::std::filesystem::path(PDEODE_TEST_PLUGIN_DIR)
#else
#define PDEODE_CONFORMANCE_DEFAULT_DIR                                                      \
  ([]() -> ::std::filesystem::path {                                                        \
    static_assert(sizeof(int) == 0,                                                         \
                  "define PDEODE_TEST_PLUGIN_DIR or use PDEODE_PLUGIN_CONFORMANCE_AT"); \
    return {};                                                                              \
  }())
#endif
