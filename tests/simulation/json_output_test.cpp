// `--json` (docs/json-output.md): design, run and compare print one valid JSON object on stdout
// whose numbers are the design's and the run file's; NaN becomes null; nothing else is on stdout.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pdeode/storage/h5_file.h"
#include "sim_test_util.h"

namespace pdeode::simulation::testing {
namespace {

using nlohmann::json;

/// stdout must be exactly one line holding one JSON object.
json ParseOneLine(const CliResult& result) {
  EXPECT_EQ(std::count(result.out.begin(), result.out.end(), '\n'), 1) << result.out;
  return json::parse(result.out);
}

/// A run file's `/metrics/<name>`, or NaN written as null.
json MetricOf(const H5File& file, const std::string& name) {
  const double value = file.ReadMatrix("/metrics/" + name)(0, 0);
  return std::isfinite(value) ? json(value) : json(nullptr);
}

TEST(JsonOutput, DesignCarriesThePapersGainsAndTheVerdict) {
  const CliResult result = RunCli({"design", Ex51(), "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json design = ParseOneLine(result);
  EXPECT_EQ(design.at("method"), "sylvester");
  EXPECT_EQ(design.at("plugin"), "diffusion");
  // K of Example 5.1 (seed values to 6 decimals; tests/synthesis/example51_test.cpp gives the
  // tolerance), L exact rationals.
  const json& k = design.at("record").at("K");
  ASSERT_EQ(k.size(), 1u);
  ASSERT_EQ(k[0].size(), 3u);
  EXPECT_NEAR(k[0][0].get<double>(), 2.522576, 1e-5);
  EXPECT_NEAR(k[0][1].get<double>(), -1.360868, 1e-5);
  EXPECT_NEAR(k[0][2].get<double>(), -3.272576, 1e-5);
  const json& l = design.at("record").at("L");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_NEAR(l[0][0].get<double>(), -3.0, 1e-9);
  EXPECT_NEAR(l[1][0].get<double>(), -1.75, 1e-9);
  EXPECT_NEAR(l[2][0].get<double>(), -0.75, 1e-9);
  EXPECT_EQ(design.at("verification").at("verdict"), "ok");
  for (const auto& target : design.at("verification").at("targets")) {
    EXPECT_TRUE(target.at("met").get<bool>()) << target.dump();
    EXPECT_EQ(target.at("target").size(), 2u);  // [re, im]
  }
}

TEST(JsonOutput, RunMetricsAreTheRunFilesAndMissingValuesAreNull) {
  const ScratchDir scratch;
  const auto file = scratch / "run.h5";
  const CliResult result = RunCli({"run", Ex51(), "-o", file.string(), "--json", "--set", "pde.resolution=50", "--set",
                                   "simulation.t_end=5"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json run = ParseOneLine(result);
  EXPECT_EQ(run.at("file"), file.string());
  EXPECT_EQ(run.at("design_method"), "sylvester");
  EXPECT_EQ(run.at("integrator").at("method"), "bdf");
  EXPECT_TRUE(run.at("integrator").at("fixed_step").is_null());
  const H5File h5(file, H5File::Mode::kReadOnly);
  EXPECT_EQ(run.at("integrator").at("steps").get<double>(), h5.GetRealAttribute("/metrics", "steps"));
  EXPECT_EQ(run.at("output_rows").get<long>(), h5.ReadMatrix("/trajectory/t").rows());
  for (const auto& [name, value] : run.at("metrics").items()) {
    EXPECT_EQ(value, MetricOf(h5, name)) << name;  // the same doubles (17 digits read back exactly)
  }
  // |w| at t = 5 is far above 1 % of |w(0)| (|w(20)| / |w(0)| = 3.4e-3): not reached, null.
  EXPECT_TRUE(run.at("metrics").at("time_to_1pct").is_null());
}

TEST(JsonOutput, OpenLoopRunHasNullDesignAndDecayRate) {
  const ScratchDir scratch;
  const CliResult result = RunCli({"run", Ex51(), "-o", (scratch / "open.h5").string(), "--json", "--set",
                                   "pde.resolution=20", "--set", "simulation.t_end=1", "--set", "simulation.loop=open"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json run = ParseOneLine(result);
  EXPECT_TRUE(run.at("design_method").is_null());
  EXPECT_TRUE(run.at("verification").is_null());
  EXPECT_TRUE(run.at("metrics").at("decay_rate_spectrum").is_null());
}

TEST(JsonOutput, CompareListsEachDesignWithItsRunFilesMetrics) {
  const ScratchDir scratch;
  const auto dir = scratch / "cmp";
  const CliResult result = RunCli({"compare", Ex51(), "-o", dir.string(), "--json", "--no-margin", "--no-plot",
                                   "--set", "pde.resolution=40", "--set", "simulation.t_end=4"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json comparison = ParseOneLine(result);
  const json& designs = comparison.at("designs");
  ASSERT_EQ(designs.size(), 2u);
  EXPECT_EQ(designs[0].at("method"), "sylvester");
  EXPECT_EQ(designs[1].at("method"), "backstepping");
  int complete = 0;
  for (const auto& design : designs) {
    EXPECT_TRUE(design.at("margin").is_null());  // --no-margin
    if (design.at("status") != "complete") continue;
    ++complete;
    const H5File h5(design.at("file").get<std::string>(), H5File::Mode::kReadOnly);
    for (const auto& [name, value] : design.at("metrics").items()) {
      EXPECT_EQ(value, MetricOf(h5, name)) << design.at("method") << " " << name;
    }
  }
  EXPECT_GE(complete, 1);
}

// plugins --json lists what plugins --verbose prints, as data: each plugin's name, version and
// file on its line, each parameter's row of the schema table.
TEST(JsonOutput, PluginsListsEachSchemaAsTheTableDoes) {
  const json listing = ParseOneLine(RunCli({"plugins", "--json"}));
  const CliResult table = RunCli({"plugins", "--verbose"});
  ASSERT_EQ(table.exit_code, 0);
  ASSERT_GE(listing["plugins"].size(), 5u);
  for (const auto& plugin : listing["plugins"]) {
    const std::string name = plugin["name"];
    const auto line = table.out.find(name + " ");
    ASSERT_NE(line, std::string::npos) << name;
    EXPECT_NE(table.out.find(plugin["file"].get<std::string>(), line), std::string::npos) << name;
    for (const auto& parameter : plugin["parameters"]) {
      // The table's row: name, type, default, ... unit, doc, in that order on one line.
      const std::string row_start = "    " + parameter["name"].get<std::string>() + " ";
      auto at = table.out.find(row_start, line);
      ASSERT_NE(at, std::string::npos) << name << "." << parameter["name"];
      const std::string row = table.out.substr(at, table.out.find('\n', at) - at);
      for (const char* field : {"type", "default", "allowed", "doc"}) {
        EXPECT_NE(row.find(parameter[field].get<std::string>()), std::string::npos) << name << " " << field << ": " << row;
      }
    }
  }
  const auto diffusion = std::find_if(listing["plugins"].begin(), listing["plugins"].end(),
                                      [](const json& plugin) { return plugin["name"] == "diffusion"; });
  ASSERT_NE(diffusion, listing["plugins"].end());
  const auto length = std::find_if((*diffusion)["parameters"].begin(), (*diffusion)["parameters"].end(),
                                   [](const json& parameter) { return parameter["name"] == "length"; });
  ASSERT_NE(length, (*diffusion)["parameters"].end());
  EXPECT_EQ((*length)["unit"], "m");
  EXPECT_EQ((*length)["type"], "real");
}

TEST(JsonOutput, RefusedInputPrintsNoJson) {
  const CliResult result = RunCli({"design", Ex51(), "--json", "--set", "pde.resolution=-3"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_TRUE(result.out.empty()) << result.out;
  EXPECT_NE(result.err.find("pde.resolution"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace pdeode::simulation::testing
