#pragma once
/// @file
/// What `pdeode design --json`, `run --json`, `compare --json` and `plugins --json` print: the summary table of
/// the text output as one JSON object (docs/json-output.md), for scripts. Numbers that do not
/// exist (NaN: an open loop's decay rate, an unreached time to 1 %) are null.

#include <filesystem>
#include <string>

#include "pdeode/analysis/compare.h"
#include "pdeode/analysis/verification.h"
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

}  // namespace pdeode::cli
