// A plugin that never returns (hostile_plugin.cpp, kinds 6 and 7: Discretize and the factory
// sleep for an hour) ends the real `pdeode` with one error line naming the plugin and the call,
// exit 2, within the --plugin-timeout it was given (plugin/call_limit.h); a batch's worker that
// hangs so fails its run, and the batch goes on.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "pdeode/batch/summary.h"
#include "pdeode/storage/run_file.h"
#include "tests/common/scratch_dir.h"
#include "tests/fuzz/fuzz_util.h"

namespace pdeode::testing {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const fs::path kHangingDir = HANGING_PLUGIN_DIR;

std::string HangingFile(int kind) { return (kHangingDir / ("abi_hostile_" + std::to_string(kind) + ".so")).string(); }

std::string Scenario(const ScratchDir& scratch, const std::string& sweep = "") {
  const fs::path file = scratch / "hangs.yaml";
  std::ofstream(file) << "name: hangs\nplant:\n  E: [[0, 1], [-1, 0]]\n  F: [0, 1]\n  G: [[1, 0]]\n"
                         "pde:\n  plugin: abi_hostile_6\n  role: actuator\n  resolution: 4\n"
                         "design:\n  method: sylvester\n  type: state\n  controller:\n    poles: [-1, -2]\n"
                         "simulation:\n  t_end: 1\n"
                      << sweep;
  return file.string();
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(PluginTimeout, ADiscretizationThatNeverReturnsEndsTheRunNamingThePlugin) {
  const ScratchDir scratch;
  const fs::path output = scratch / "hangs.h5";
  const auto start = std::chrono::steady_clock::now();
  const Outcome outcome = RunCliWithin({"--plugin-path", HangingFile(6), "--plugin-timeout", "1", "run",
                                        Scenario(scratch), "-o", output.string()},
                                       scratch.path(), 60);
  EXPECT_TRUE(outcome.CleanRefusal()) << outcome.Describe() << ": " << outcome.err;
  EXPECT_THAT(outcome.err, AllOf(HasSubstr("plugin 'abi_hostile_6': Discretize has not returned after 1 s"),
                                 HasSubstr("--plugin-timeout")));
  EXPECT_LT(SecondsSince(start), 30.0);
  // Whatever was begun is not passed off as a finished run.
  EXPECT_NE(ReadRunRecord(output).state, RunRecord::State::kComplete);
}

TEST(PluginTimeout, AFactoryThatNeverReturnsEndsEveryCommandThatScansIt) {
  const ScratchDir scratch;
  const Outcome outcome =
      RunCliWithin({"--plugin-path", HangingFile(7), "--plugin-timeout", "0.5", "plugins"}, scratch.path(), 60);
  EXPECT_TRUE(outcome.CleanRefusal()) << outcome.Describe() << ": " << outcome.err;
  EXPECT_THAT(outcome.err, HasSubstr("plugin 'abi_hostile_7': its factory has not returned after 0.5 s"));
}

TEST(PluginTimeout, AHangingWorkerFailsItsRunAndTheBatchGoesOn) {
  const ScratchDir scratch;
  const fs::path folder = scratch / "batch";
  const Outcome outcome =
      RunCliWithin({"--plugin-path", HangingFile(6), "--plugin-timeout", "1", "batch",
                    Scenario(scratch, "sweep:\n  values:\n    pde.parameters.rate: [1, 2]\n"), "-o", folder.string(),
                    "-j", "2"},
                   scratch.path(), 120);
  EXPECT_EQ(outcome.exit_code, 1) << outcome.Describe() << ": " << outcome.err;
  const batch::SummaryTable table = batch::ReadSummaryCsv(folder / "summary.csv");
  ASSERT_EQ(table.rows.size(), 2u);
  for (const auto& row : table.rows) {
    EXPECT_EQ(row.status, "failed") << row.id;
    EXPECT_THAT(row.message, HasSubstr("plugin 'abi_hostile_6': Discretize has not returned after 1 s")) << row.id;
  }
  EXPECT_THAT(outcome.err, HasSubstr("FAILED"));
}

TEST(PluginTimeout, TheLimitMustBeSecondsOrZero) {
  const ScratchDir scratch;
  for (const char* bad : {"-1", "nan", "inf", "soon", ""}) {
    const Outcome outcome = RunCliWithin({"--plugin-timeout", bad, "plugins"}, scratch.path(), 60);
    EXPECT_TRUE(outcome.CleanRefusal()) << bad << ": " << outcome.Describe() << ": " << outcome.err;
    EXPECT_THAT(outcome.err, HasSubstr("expected seconds (0 for no limit)")) << bad;
  }
  // 0 switches the limit off; a quick command is unaffected either way.
  EXPECT_EQ(RunCliWithin({"--plugin-timeout", "0", "plugins"}, scratch.path(), 60).exit_code, 0);
}

}  // namespace
}  // namespace pdeode::testing
