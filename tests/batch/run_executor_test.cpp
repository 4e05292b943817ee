// One batch run carried out in this process (as an MPI rank does it): a complete run writes its
// file and logs nothing; a run whose design fails gets a failure record and a log with the reason;
// an old file of the run is never taken for the new attempt's result. In this process (not a
// forked worker, which ends with _exit) LeakSanitizer also checks the whole run path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "pdeode/batch/run_executor.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/core/logging.h"
#include "pdeode/plugin/registry.h"

using ::testing::HasSubstr;

namespace pdeode::batch {
namespace {

namespace fs = std::filesystem;

const fs::path kScenario = fs::path(PDEODE_TEST_DATA_DIR) / "fixtures" / "ex51_sweep.yaml";

class RunExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("pdeode-run-executor-" + std::to_string(::getpid()));
    fs::create_directories(folder_);
    registry_.ScanFolder(PDEODE_TEST_PLUGIN_DIR);
    SetLogLevel("warn");  // as `pdeode` has it by default: a run's info lines are not logged
  }
  void TearDown() override { fs::remove_all(folder_); }
  RunTask Task(const std::string& poles) const {
    return RunTask{"r", kScenario, {"pde.parameters.a=1.2", "design.controller.poles=" + poles},
                   folder_ / "r.h5", folder_ / "r.log", false, ""};
  }

  fs::path folder_;
  PluginRegistry registry_{GetLogger("pdeode.plugins")};
};

TEST_F(RunExecutorTest, CompleteRunWritesItsFileAndNoLog) {
  const RunOutcome outcome = ExecuteRun(Task("[-0.5, -1, -1.5]"), registry_);
  EXPECT_TRUE(outcome.complete) << outcome.message;
  EXPECT_GT(outcome.seconds, 0.0);
  const RunRecord record = ReadRunRecord(folder_ / "r.h5");
  EXPECT_EQ(record.state, RunRecord::State::kComplete);
  EXPECT_EQ(record.metrics.size(), 9u);  // docs/metrics.md
  EXPECT_EQ(record.overrides, Task("[-0.5, -1, -1.5]").overrides);
  EXPECT_FALSE(fs::exists(folder_ / "r.log"));  // nothing logged: no empty log left behind
}

TEST_F(RunExecutorTest, DesignFailureLeavesAFailureRecordAndALog) {
  ExecuteRun(Task("[-0.5, -1, -1.5]"), registry_);  // an older, complete file of the same name
  const RunOutcome outcome = ExecuteRun(Task("[-1, -2]"), registry_);
  EXPECT_FALSE(outcome.complete);
  EXPECT_THAT(outcome.message, HasSubstr("has 2 poles, expected 3"));
  const RunRecord record = ReadRunRecord(folder_ / "r.h5");
  EXPECT_EQ(record.state, RunRecord::State::kFailed);
  EXPECT_EQ(record.message, outcome.message);
  EXPECT_TRUE(record.metrics.empty());
  std::ifstream log(folder_ / "r.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("has 2 poles, expected 3"));
}

TEST_F(RunExecutorTest, TheTextThePlanHeldIsRunNotTheFileAsItIsNow) {
  // The batch read the file when it planned; the copy on disk has been emptied since.
  std::ifstream in(kScenario);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path edited = folder_ / "edited.yaml";
  std::ofstream(edited) << "name: emptied\n";
  RunTask task = Task("[-0.5, -1, -1.5]");
  task.scenario_file = edited;
  task.scenario_text = text;
  const RunOutcome outcome = ExecuteRun(task, registry_);
  EXPECT_TRUE(outcome.complete) << outcome.message;
  const RunRecord record = ReadRunRecord(folder_ / "r.h5");
  EXPECT_EQ(record.state, RunRecord::State::kComplete);
  EXPECT_EQ(record.scenario_yaml, text);
}

TEST_F(RunExecutorTest, ALogThatCannotBeWrittenFailsTheRunWithTheReason) {
  RunTask task = Task("[-0.5, -1, -1.5]");
  fs::create_directories(folder_ / "r.log" / "inside");  // the log's path is a folder
  const RunOutcome outcome = ExecuteRun(task, registry_);
  EXPECT_FALSE(outcome.complete);
  EXPECT_THAT(outcome.message, HasSubstr("r.log: the run's log cannot be written"));
  const RunRecord record = ReadRunRecord(folder_ / "r.h5");
  EXPECT_EQ(record.state, RunRecord::State::kFailed);
  EXPECT_EQ(record.message, outcome.message);
}

}  // namespace
}  // namespace pdeode::batch
