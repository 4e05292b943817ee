// `pdeode batch` and `pdeode report` end to end, on a six-run sweep of a small Example 5.1
// (fixtures/ex51_sweep.yaml) whose fourth run fails in its design: the other five complete, the
// failure is recorded in its file and in the summary, a rerun redoes only what is missing or
// failed, a changed scenario makes the kept files stale, bad input stops the batch before it
// writes anything, and `mpirun -n 2` gives the same summary as `-j 1`.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

#include "batch_test_util.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/batch/summary.h"

using ::testing::HasSubstr;
using ::testing::Not;

namespace pdeode::batch::testing {
namespace {

const std::string kScenario = std::string(PDEODE_TEST_DATA_DIR) + "/fixtures/ex51_sweep.yaml";
constexpr std::size_t kFailingRun = 3;  // the fourth: two controller poles where three are needed

std::string Describe(const ProgramResult& result) {
  return "exit " + std::to_string(result.exit_code) + "\nstderr:\n" + result.err + "\nstdout:\n" + result.out;
}

/// `pdeode batch kScenario -o dir ARGS...`, expecting the one designed failure (exit status 1).
ProgramResult BatchWithItsFailure(const fs::path& dir, std::vector<std::string> args = {}) {
  args.insert(args.begin(), {"batch", kScenario, "-o", dir.string()});
  ProgramResult result = RunCli(args);
  EXPECT_EQ(result.exit_code, 1) << Describe(result);
  return result;
}

void ExpectFiveCompleteAndTheFailure(const SummaryTable& table) {
  EXPECT_EQ(table.key_paths, (std::vector<std::string>{"pde.parameters.a", "design.controller.poles"}));
  ASSERT_EQ(table.rows.size(), 6u);
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& row = table.rows[i];
    if (i == kFailingRun) {
      EXPECT_EQ(row.status, "failed");
      EXPECT_EQ(row.values[1], "[-1, -2]");
      EXPECT_THAT(row.message, HasSubstr("poles")) << row.message;
      for (const auto& metric : row.metrics) EXPECT_FALSE(metric.has_value());
      continue;
    }
    EXPECT_EQ(row.status, "complete") << row.id << ": " << row.message;
    EXPECT_EQ(row.message, "");
    ASSERT_EQ(row.metrics.size(), table.metric_names.size());
    for (const auto& metric : row.metrics) EXPECT_TRUE(metric.has_value()) << row.id;
  }
  for (const char* metric :
       {"control_energy", "decay_rate_fit", "decay_rate_spectrum", "final_norm", "fit_end", "fit_start",
        "initial_norm", "peak_control", "time_to_1pct"}) {
    EXPECT_THAT(table.metric_names, ::testing::Contains(metric));
  }
}

std::map<std::string, long long> FileTimes(const fs::path& dir, const SummaryTable& table) {
  std::map<std::string, long long> times;
  for (const auto& row : table.rows) times[row.id] = ModificationTime(dir / (row.id + ".h5"));
  return times;
}

TEST(BatchCli, RecordsTheFailureGoesOnAndRedoesOnlyWhatIsMissing) {
  const ScratchDir scratch;
  const fs::path dir = scratch / "out";
  const ProgramResult first = BatchWithItsFailure(dir, {"-j", "2"});
  EXPECT_THAT(first.out, HasSubstr("runs       6: 5 complete, 1 failed")) << Describe(first);
  EXPECT_THAT(first.err, HasSubstr("left 0, ETA 0s"));
  const SummaryTable table = ReadSummaryCsv(dir / "summary.csv");
  ExpectFiveCompleteAndTheFailure(table);
  EXPECT_TRUE(fs::exists(dir / "index.h5"));
  // Every run has its file, the failed one included (a failure record: the design failed before
  // the run wrote anything), and the failed run's log holds the message.
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const RunRecord record = ReadRunRecord(dir / (table.rows[i].id + ".h5"));
    EXPECT_EQ(record.state, i == kFailingRun ? RunRecord::State::kFailed : RunRecord::State::kComplete);
    EXPECT_EQ(record.overrides.size(), 2u);
  }
  EXPECT_THAT(ReadText(dir / "logs" / (table.rows[kFailingRun].id + ".log")), HasSubstr("poles"));
  const std::string first_summary = ReadText(dir / "summary.csv");

  // Rerun after losing one complete file: that one and the failed one are done again, the other
  // four files are not touched.
  const auto before = FileTimes(dir, table);
  const std::string lost = table.rows[1].id;
  fs::remove(dir / (lost + ".h5"));
  const ProgramResult second = BatchWithItsFailure(dir, {"-j", "2"});
  EXPECT_THAT(second.err, HasSubstr("6 runs (zip, 4 complete, 1 failed, 1 new); 2 to run"))
      << Describe(second);
  EXPECT_THAT(second.out, HasSubstr("this time  2 run (1 failed), 4 skipped"));
  const auto after = FileTimes(dir, table);
  for (const auto& row : table.rows) {
    if (row.id == lost || row.id == table.rows[kFailingRun].id) {
      EXPECT_NE(after.at(row.id), before.at(row.id)) << row.id << " was not redone";
    } else {
      EXPECT_EQ(after.at(row.id), before.at(row.id)) << row.id << " was redone";
    }
  }
  // Deterministic runs: the summary is the same to the last digit.
  EXPECT_EQ(ReadText(dir / "summary.csv"), first_summary);

  // A third time with nothing missing: only the failure is tried again.
  const ProgramResult third = BatchWithItsFailure(dir);
  EXPECT_THAT(third.err, HasSubstr("(zip, 5 complete, 1 failed); 1 to run"));
}

/// The process ids of `pid`'s children (the kernel's list of them).
std::vector<pid_t> ChildrenOf(pid_t pid) {
  std::ifstream list("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::vector<pid_t> children;
  for (pid_t child = 0; list >> child;) children.push_back(child);
  return children;
}

/// Starts `pdeode batch` on the fixture at -j 2 with long runs, output discarded; returns its pid.
pid_t StartLongBatch(const fs::path& dir) {
  std::vector<std::string> args{PDEODE_CLI, "batch", kScenario, "-o", dir.string(), "-j", "2",
                                "--set", "simulation.t_end=400"};
  std::vector<char*> argv;
  for (auto& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t batch = fork();
  if (batch == 0) {
    const int quiet = open("/dev/null", O_WRONLY);
    dup2(quiet, STDOUT_FILENO);
    dup2(quiet, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return batch;
}

/// A worker of `batch` in the middle of a run (once a first run has written its log), or -1.
pid_t WorkerInARun(pid_t batch, const fs::path& dir) {
  for (int attempt = 0; attempt < 2000; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // While it plans, the batch reads each run file's record in a short-lived child of its own;
    // its workers start after the plan, which removes an earlier batch's summary.
    const auto children = ChildrenOf(batch);
    if (!children.empty() && !fs::exists(dir / "summary.csv") && fs::exists(dir / "logs") &&
        !fs::is_empty(dir / "logs")) {
      return children.front();
    }
  }
  return -1;
}

/// No such process any more, or a zombie no one reaps (PID 1 in a container need not).
bool Gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_field, name, state;
  return !(stat >> pid_field >> name >> state) || state == "Z";
}

// `-j` keeps its worker processes for many runs. One killed in the middle of a run (SIGKILL,
// as the kernel's OOM killer would) costs that run only: it is recorded failed with the signal,
// a new worker takes over, and every other run completes.
TEST(BatchCli, AWorkerKilledInARunFailsThatRunOnly) {
  const ScratchDir scratch;
  const fs::path dir = scratch / "out";
  const pid_t batch = StartLongBatch(dir);
  ASSERT_GT(batch, 0);
  const pid_t victim = WorkerInARun(batch, dir);
  ASSERT_GT(victim, 0) << "no worker process seen";
  kill(victim, SIGKILL);
  int status = 0;
  waitpid(batch, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);  // some runs failed
  const SummaryTable table = ReadSummaryCsv(dir / "summary.csv");
  ASSERT_EQ(table.rows.size(), 6u);
  int killed = 0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& row = table.rows[i];
    if (row.message.find("killed by signal 9") != std::string::npos) {
      ++killed;
      EXPECT_EQ(row.status, "failed");
      continue;
    }
    EXPECT_EQ(row.status, i == kFailingRun ? "failed" : "complete") << row.id << ": " << row.message;
  }
  EXPECT_EQ(killed, 1);
}

// A worker that ends with status 0 in the middle of a run (plugin code calling exit) reported no
// result: the run is failed with that reason, not printed and summarised as complete.
TEST(BatchCli, AWorkerThatExitsInARunWithStatusZeroFailsThatRun) {
  const ScratchDir scratch;
  const fs::path scenario = scratch / "exits.yaml";
  std::ofstream(scenario) << "name: exits\nplant:\n  E: [[0, 1], [-1, 0]]\n  F: [0, 1]\n  G: [[1, 0]]\n"
                             "pde:\n  plugin: abi_hostile_5\n  role: actuator\n  resolution: 4\n"
                             "design:\n  method: sylvester\n  type: state\n  controller:\n    poles: [-1, -2]\n"
                             "simulation:\n  t_end: 1\n"
                             "sweep:\n  values:\n    pde.parameters.rate: [1, 2]\n";
  const fs::path dir = scratch / "out";
  const ProgramResult result = RunProgram(
      {PDEODE_CLI, "--plugin-path", HOSTILE_PLUGIN_DIR, "batch", scenario.string(), "-o", dir.string(), "-j", "2"});
  EXPECT_EQ(result.exit_code, 1) << Describe(result);
  const SummaryTable table = ReadSummaryCsv(dir / "summary.csv");
  ASSERT_EQ(table.rows.size(), 2u);
  for (const auto& row : table.rows) {
    EXPECT_EQ(row.status, "failed") << row.id;
    EXPECT_NE(row.message.find("exited (status 0) before it reported the run"), std::string::npos) << row.message;
  }
}

// The batch alone terminated (SIGTERM to its pid, not to its process group): its workers end
// with it instead of computing on, holding the folder's lock; the summary of the invocation
// before is not left to pass for this one's; the next invocation redoes the runs they were in
// and completes the batch.
TEST(BatchCli, WorkersEndWithTheirBatch) {
  const ScratchDir scratch;
  const fs::path dir = scratch / "out";
  BatchWithItsFailure(dir, {"-j", "2"});  // a complete batch of short runs, with its summary
  ASSERT_TRUE(fs::exists(dir / "summary.csv"));
  const pid_t batch = StartLongBatch(dir);  // another t_end: every run is redone
  ASSERT_GT(batch, 0);
  ASSERT_GT(WorkerInARun(batch, dir), 0) << "no worker process seen";
  const std::vector<pid_t> workers = ChildrenOf(batch);
  kill(batch, SIGTERM);
  int status = 0;
  waitpid(batch, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  for (const pid_t worker : workers) {
    bool gone = false;
    for (int attempt = 0; attempt < 400 && !gone; ++attempt) {
      gone = Gone(worker);
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    EXPECT_TRUE(gone) << "worker " << worker << " outlived its batch by 10 s";
  }
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  EXPECT_FALSE(fs::exists(dir / "index.h5"));
  BatchWithItsFailure(dir, {"-j", "2", "--set", "simulation.t_end=400"});  // exit 1: the fixture's failing run
  ExpectFiveCompleteAndTheFailure(ReadSummaryCsv(dir / "summary.csv"));
}

// A FIFO where a run file or the summary should be: HDF5 and the CSV reader would wait on it
// forever. The plan calls the run unreadable and redoes it; `report` refuses the summary.
TEST(BatchCli, AFifoInPlaceOfAFileIsNotWaitedOn) {
  const ScratchDir scratch;
  const fs::path dir = scratch / "out";
  BatchWithItsFailure(dir);
  const SummaryTable first = ReadSummaryCsv(dir / "summary.csv");
  const fs::path run_file = dir / (first.rows[0].id + ".h5");
  fs::remove(run_file);
  ASSERT_EQ(mkfifo(run_file.c_str(), 0600), 0);
  const ProgramResult again = BatchWithItsFailure(dir);
  EXPECT_THAT(again.err, HasSubstr("1 unreadable")) << Describe(again);
  ExpectFiveCompleteAndTheFailure(ReadSummaryCsv(dir / "summary.csv"));
  EXPECT_TRUE(fs::is_regular_file(run_file));

  fs::remove(dir / "summary.csv");
  ASSERT_EQ(mkfifo((dir / "summary.csv").c_str(), 0600), 0);
  const ProgramResult report = RunCli({"report", dir.string()});
  EXPECT_EQ(report.exit_code, 2) << Describe(report);
  EXPECT_THAT(report.err, HasSubstr("summary.csv: not a regular file")) << Describe(report);
}

TEST(BatchCli, FilesOfADifferentScenarioAreRedone) {
  const ScratchDir scratch;
  const fs::path dir = scratch / "out";
  BatchWithItsFailure(dir, {"-j", "2"});
  const ProgramResult changed = BatchWithItsFailure(dir, {"-j", "2", "--set", "simulation.t_end=1"});
  EXPECT_THAT(changed.err, HasSubstr("(zip, 1 failed, 5 stale); 6 to run")) << Describe(changed);
  const SummaryTable table = ReadSummaryCsv(dir / "summary.csv");
  ExpectFiveCompleteAndTheFailure(table);
  const ProgramResult again = BatchWithItsFailure(dir, {"--set", "simulation.t_end=1"});
  EXPECT_THAT(again.err, HasSubstr("(zip, 5 complete, 1 failed); 1 to run"));
}

/// A copy of the fixture with another sweep section (or none).
fs::path WithSweep(const ScratchDir& scratch, const std::string& sweep) {
  std::string text = ReadText(kScenario);
  text = text.substr(0, text.find("\nsweep:\n") + 1) + sweep;
  const fs::path file = scratch / "scenario.yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(BatchCli, RefusesBadInputBeforeWritingAnything) {
  const ScratchDir scratch;
  const fs::path dir = scratch / "out";
  struct Case {
    std::string sweep;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"", {"no 'sweep' section", "pdeode run"}},
      // The sweep starts at line 36 of the fixture (and of its copies).
      {"sweep:\n  values:\n    pde.parameters.a: 2\n",
       {"scenario.yaml:38:23: sweep.values.pde.parameters.a", "expected a list"}},
      {"sweep:\n  values:\n    pde.parameters.lenght: [1, 2]\n",
       {"scenario.yaml:37:3", "sweep run 'lenght=1__", "(pde.parameters.lenght=1)", "lenght"}},
      {"sweep:\n  values:\n    simulation.t_ned: [1, 2]\n", {"sweep run", "t_ned"}},
      {"sweep:\n  values:\n    simulation.t_end: [1, -2]\n", {"sweep run 't_end=-2__", "simulation.t_end"}},
  };
  for (const auto& c : cases) {
    const ProgramResult result = RunCli({"batch", WithSweep(scratch, c.sweep).string(), "-o", dir.string()});
    EXPECT_EQ(result.exit_code, 2) << Describe(result);
    for (const auto& part : c.expected) EXPECT_THAT(result.err, HasSubstr(part)) << c.sweep;
    EXPECT_FALSE(fs::exists(dir)) << "the batch wrote output for bad input:\n" << c.sweep;
  }
  // A --set that the sweep would overwrite.
  const ProgramResult conflict =
      RunCli({"batch", kScenario, "-o", dir.string(), "--set", "pde.parameters.a=3"});
  EXPECT_EQ(conflict.exit_code, 2);
  EXPECT_THAT(conflict.err,
              HasSubstr("--set pde.parameters.a conflicts with the swept key 'pde.parameters.a'"));
  EXPECT_FALSE(fs::exists(dir));
}

TEST(BatchCli, ReportPrintsTheTableAndPlotsAMetricAgainstASweptKey) {
  const ScratchDir scratch;
  const fs::path dir = scratch / "out";
  BatchWithItsFailure(dir, {"-j", "2"});
  const ProgramResult table = RunCli({"report", dir.string()});
  ASSERT_EQ(table.exit_code, 0) << Describe(table);
  EXPECT_THAT(table.out, HasSubstr("pde.parameters.a  design.controller.poles  status"));
  EXPECT_THAT(table.out, HasSubstr("not complete:"));
  EXPECT_THAT(table.out, HasSubstr("failed: "));

  const fs::path png = scratch / "decay.png";
  const ProgramResult plot =
      RunCli({"report", dir.string(), "--x", "pde.parameters.a", "--y", "decay_rate_spectrum", "-o", png.string()});
  ASSERT_EQ(plot.exit_code, 0) << Describe(plot);
  if (plot.err.find("the plot was not drawn") != std::string::npos) {
    GTEST_SKIP() << "no matplotlib for /usr/bin/python3: " << plot.err;
  }
  ASSERT_TRUE(fs::exists(png)) << Describe(plot);
  EXPECT_EQ(ReadText(png).substr(1, 3), "PNG");

  const ProgramResult bad = RunCli({"report", dir.string(), "--x", "pde.parameters.a", "--y", "speed"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--y speed: not a metric"));
  EXPECT_THAT(bad.err, HasSubstr("decay_rate_spectrum"));
  const ProgramResult missing = RunCli({"report", (scratch / "nowhere").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("cannot open the summary"));
}

TEST(BatchCli, MpirunGivesTheSameSummaryAsOneJob) {
  const std::string mpirun = PDEODE_MPIEXEC;
  if (mpirun.empty() || access(mpirun.c_str(), X_OK) != 0) GTEST_SKIP() << "mpirun not found";
  const ScratchDir scratch;
  BatchWithItsFailure(scratch / "serial", {"-j", "1"});
  // Two ranks on however many cores there are (--oversubscribe); as root (containers, CI) Open
  // MPI must be told that this is intended.
  std::vector<std::string> environment = {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
                                          "OMPI_MCA_rmaps_base_oversubscribe=1"};
  if (const char* asan = std::getenv("ASAN_OPTIONS")) {
    // Under AddressSanitizer: Open MPI 4.1 leaves the allocations of its dlopen'd components
    // behind at MPI_Finalize (several kB, unsymbolisable once the components are unloaded, so no
    // suppression can name them), and LeakSanitizer would fail every rank at exit. Leak checks
    // stay off for these MPI processes only; the run path they execute is leak-checked in
    // process by batch_unit_test (RunExecutorTest), and all other ASan checks stay on.
    environment.push_back(std::string("ASAN_OPTIONS=") + asan + ":detect_leaks=0");
  }
  const ProgramResult mpi = RunProgram({mpirun, "-n", "2", "--oversubscribe", PDEODE_CLI, "batch", kScenario,
                                        "-o", (scratch / "mpi").string()},
                                       environment);
  // mpirun passes on the exit status of rank 0: 1, the designed failure (the other rank ends with 0).
  EXPECT_EQ(mpi.exit_code, 1) << Describe(mpi);
  EXPECT_THAT(mpi.err, HasSubstr("on 2 MPI ranks")) << Describe(mpi);
  const SummaryTable serial = ReadSummaryCsv(scratch / "serial" / "summary.csv");
  const SummaryTable distributed = ReadSummaryCsv(scratch / "mpi" / "summary.csv");
  ExpectFiveCompleteAndTheFailure(distributed);
  ASSERT_EQ(distributed.metric_names, serial.metric_names);
  ASSERT_EQ(distributed.rows.size(), serial.rows.size());
  for (std::size_t i = 0; i < serial.rows.size(); ++i) {
    const auto &a = serial.rows[i], &b = distributed.rows[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.values, b.values);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.message, b.message);
    for (std::size_t m = 0; m < a.metrics.size(); ++m) {
      ASSERT_EQ(a.metrics[m].has_value(), b.metrics[m].has_value());
      if (!a.metrics[m]) continue;
      // "Does not exist" (NaN, e.g. time_to_1pct not reached in a short run) in both or neither.
      ASSERT_EQ(std::isnan(*a.metrics[m]), std::isnan(*b.metrics[m])) << a.id << " " << serial.metric_names[m];
      if (std::isnan(*a.metrics[m])) continue;
      // The same computation in another process: equal up to round-off at most.
      EXPECT_NEAR(*a.metrics[m], *b.metrics[m], 1e-12 * std::max(1.0, std::abs(*a.metrics[m])))
          << a.id << " " << serial.metric_names[m];
    }
  }
}

}  // namespace
}  // namespace pdeode::batch::testing
