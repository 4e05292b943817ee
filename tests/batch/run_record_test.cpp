// Run files as a batch sees them: status, metrics and origin read back; failure records for runs
// that failed before writing anything; a file left at `running` (a killed worker) marked failed
// without losing what it holds; files that are not run files.
#include "pdeode/storage/run_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "pdeode/batch/run_executor.h"
#include "pdeode/storage/h5_file.h"

namespace pdeode::batch {
namespace {

namespace fs = std::filesystem;

class RunRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("pdeode-run-record-" + std::to_string(::getpid()));
    fs::create_directories(folder_);
    scenario_ = folder_ / "s.yaml";
    std::ofstream(scenario_) << "name: s\n";
  }
  void TearDown() override { fs::remove_all(folder_); }
  RunTask Task() const {
    return RunTask{"r", scenario_, {"a.b=1", "c=[1, 2]"}, folder_ / "r.h5", folder_ / "r.log", false, ""};
  }

  fs::path folder_, scenario_;
};

TEST_F(RunRecordTest, MissingFileGetsAFailureRecord) {
  EXPECT_EQ(ReadRunRecord(Task().output).state, RunRecord::State::kMissing);
  EXPECT_EQ(FinishFailedRun(Task(), "design: no"), "design: no");
  const RunRecord record = ReadRunRecord(Task().output);
  EXPECT_EQ(record.state, RunRecord::State::kFailed);
  EXPECT_EQ(record.message, "design: no");
  EXPECT_EQ(record.scenario_yaml, "name: s\n");
  EXPECT_EQ(record.scenario_file, scenario_.string());
  EXPECT_EQ(record.overrides, (std::vector<std::string>{"a.b=1", "c=[1, 2]"}));
  EXPECT_TRUE(record.metrics.empty());
}

// Byte damage can make libhdf5 itself crash (its global-heap reader, on a variable-length string
// attribute) or loop; the record is read in a child process, so any damage is an unreadable (or a
// readable) record and this process goes on. Fixed seeds: with this file's layout some of them
// crashed libhdf5 when the record was read in-process (1 of the 120 with Debian's HDF5 1.10.8).
TEST_F(RunRecordTest, DamagedFilesAreUnreadableRecordsNeverACrash) {
  ASSERT_EQ(FinishFailedRun(Task(), std::string(300, 'x')), std::string(300, 'x'));
  std::ifstream in(Task().output, std::ios::binary);
  const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(original.size(), 1000u);
  int unreadable = 0, crashed = 0;
  for (unsigned seed = 1; seed <= 120; ++seed) {
    std::string damaged = original;
    std::uint32_t state = seed * 2654435761u;
    for (int k = 0; k < 3; ++k) {  // 3 random bytes anywhere in the file
      state = state * 1664525u + 1013904223u;
      damaged[state % damaged.size()] = static_cast<char>(state >> 24);
    }
    std::ofstream(Task().output, std::ios::binary | std::ios::trunc) << damaged;
    const RunRecord record = ReadRunRecord(Task().output);
    if (record.state == RunRecord::State::kUnreadable) {
      ++unreadable;
      EXPECT_FALSE(record.message.empty()) << seed;
      if (record.message.find("crashed libhdf5") != std::string::npos) ++crashed;
    }
  }
  std::printf("120 damaged files: %d unreadable, %d of them crashed libhdf5 in the reading process\n", unreadable,
              crashed);
  EXPECT_GT(unreadable, 0);
}

TEST_F(RunRecordTest, RunningFileIsMarkedFailedAndKeepsItsData) {
  {
    H5File file(Task().output, H5File::Mode::kCreateNew);
    file.SetAttribute("/", "status", std::string("running"));
    file.WriteVector("/trajectory/t", Eigen::VectorXd::LinSpaced(3, 0, 1));
  }
  EXPECT_EQ(ReadRunRecord(Task().output).state, RunRecord::State::kRunning);
  EXPECT_EQ(FinishFailedRun(Task(), "killed by signal 9"), "killed by signal 9");
  EXPECT_EQ(ReadRunRecord(Task().output).state, RunRecord::State::kFailed);
  EXPECT_EQ(ReadRunRecord(Task().output).message, "killed by signal 9");
  const H5File file(Task().output, H5File::Mode::kReadOnly);
  EXPECT_EQ(file.ReadMatrix("/trajectory/t").size(), 3);
}

TEST_F(RunRecordTest, FailedAndCompleteFilesAreLeftAlone) {
  {
    H5File file(Task().output, H5File::Mode::kCreateNew);
    file.SetAttribute("/", "status", std::string("failed: CVODE gave up at t = 3"));
  }
  EXPECT_EQ(FinishFailedRun(Task(), "worker exited"), "CVODE gave up at t = 3");
  {
    H5File file(Task().output, H5File::Mode::kTruncate);
    file.SetAttribute("/", "status", std::string("complete"));
    file.WriteMatrix("/trajectory/t", Eigen::MatrixXd::Constant(3, 1, 0.5));  // layout 1: t as (T, 1)
    file.WriteScalar("/metrics/peak_control", 2.5);
    file.WriteScalar("/metrics/decay_rate", 0.25);
  }
  EXPECT_EQ(FinishFailedRun(Task(), "worker exited"), "");
  const RunRecord record = ReadRunRecord(Task().output);
  EXPECT_EQ(record.state, RunRecord::State::kComplete);
  ASSERT_EQ(record.metrics.size(), 2u);  // in name order
  EXPECT_EQ(record.metrics[0], (std::pair<std::string, double>{"decay_rate", 0.25}));
  EXPECT_EQ(record.metrics[1], (std::pair<std::string, double>{"peak_control", 2.5}));
}

TEST_F(RunRecordTest, ACompleteStatusOverAShortOrMissingTrajectoryIsUnreadable) {
  // A file edited or damaged after the run: w shorter than the time axis, or no time axis at all.
  {
    H5File file(Task().output, H5File::Mode::kCreateNew);
    file.SetAttribute("/", "status", std::string("complete"));
    file.WriteVector("/trajectory/t", Eigen::VectorXd::LinSpaced(4, 0, 3));
    file.WriteMatrix("/trajectory/w", Eigen::MatrixXd::Zero(3, 2));
    file.WriteScalar("/metrics/decay_rate", 0.25);
  }
  RunRecord record = ReadRunRecord(Task().output);
  EXPECT_EQ(record.state, RunRecord::State::kUnreadable);
  EXPECT_EQ(record.message, "marked complete, but /trajectory/w has 3 rows for the 4 output times");
  {
    H5File file(Task().output, H5File::Mode::kTruncate);
    file.SetAttribute("/", "status", std::string("complete"));
    file.WriteMatrix("/trajectory/w", Eigen::MatrixXd::Zero(3, 2));
    file.WriteScalar("/metrics/decay_rate", 0.25);
  }
  record = ReadRunRecord(Task().output);
  EXPECT_EQ(record.state, RunRecord::State::kUnreadable);
  EXPECT_EQ(record.message, "marked complete, but /trajectory has no time axis t");
}

TEST_F(RunRecordTest, ACompleteStatusOverMissingDataIsUnreadable) {
  // `complete` is a claim about the data (a full disk can write the status but lose the data).
  {
    H5File file(Task().output, H5File::Mode::kCreateNew);
    file.SetAttribute("/", "status", std::string("complete"));
    file.WriteScalar("/metrics/decay_rate", 0.25);
  }
  const RunRecord record = ReadRunRecord(Task().output);
  EXPECT_EQ(record.state, RunRecord::State::kUnreadable);
  EXPECT_EQ(record.message, "marked complete, but it has no /trajectory");
}

TEST_F(RunRecordTest, FilesThatAreNotRunFilesAreUnreadableAndReplacedOnFailure) {
  std::ofstream(Task().output) << "not HDF5";
  EXPECT_EQ(ReadRunRecord(Task().output).state, RunRecord::State::kUnreadable);
  {
    H5File file(folder_ / "other.h5", H5File::Mode::kCreateNew);
    file.SetAttribute("/", "title", std::string("someone else's"));
  }
  EXPECT_EQ(ReadRunRecord(folder_ / "other.h5").state, RunRecord::State::kUnreadable);
  EXPECT_EQ(ReadRunRecord(folder_ / "other.h5").message, "no status attribute (not a pdeode run file)");
  FinishFailedRun(Task(), "design: no");
  EXPECT_EQ(ReadRunRecord(Task().output).state, RunRecord::State::kFailed);
}

}  // namespace
}  // namespace pdeode::batch
