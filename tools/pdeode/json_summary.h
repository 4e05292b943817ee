#pragma once
/// @file
/// What `pdeode design --json`, `run --json`, `compare --json`, `plugins --json`, `batch --json` and `report --json` print: the summary table of
/// the text output as one JSON object (docs/json-output.md), for scripts. Numbers that do not
/// exist (NaN: an open loop's decay rate, an unreached time to 1 %) are null.

#include <filesystem>
#include <string>

#include "pdeode/analysis/compare.h"
#include "pdeode/analysis/verification.h"
#include "pdeode/batch/summary.h"
#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/run.h"
#include "pdeode/synthesis/design.h"

namespace pdeode::cli {

/// The design: method, law, type, role, resolution, warnings, the method's record (K, L, ΠB or
/// CΠ, spectra: what /design stores) and the verification.
std::string DesignJson(const Scenario& scenario, const synthesis::DesignResult& design,
                       const analysis::Verification* verification);

/// The run: scenario, file, design, verification, integrator statistics, times and metrics.
std::string RunJson(const Scenario& scenario, const std::filesystem::path& file,
                    const simulation::RunResult& result);

/// The comparison: one entry per design with its status, metrics and margin.
std::string ComparisonJson(const analysis::Comparison& comparison);

/// The plugins found: name, version, file, description and the parameter schema of each.
std::string PluginsJson(const std::vector<PluginListing>& plugins);

/// What one `pdeode batch` invocation did (the text summary's "this time" line).
struct BatchInvocation {
  std::size_t done{0};     ///< runs carried out this time
  std::size_t failed{0};   ///< of them, the ones that did not complete
  std::size_t skipped{0};  ///< complete runs kept from earlier invocations
  double seconds{0};
};

/// The batch: scenario, folder, summary files, the counts by status and of this invocation, and
/// one row per run (its id, file, swept values, status, message, verification and metrics).
std::string BatchJson(const batch::SummaryTable& table, const std::string& scenario_file,
                      const std::filesystem::path& directory, const std::filesystem::path& csv,
                      const std::filesystem::path& index, const BatchInvocation& invocation);

/// The report: the summary's rows, as in BatchJson.
std::string ReportJson(const batch::SummaryTable& table, const std::filesystem::path& csv);

}  // namespace pdeode::cli
