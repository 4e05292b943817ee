// `pdeode batch SCENARIO [-j N] [-o DIR] [--set key.path=value ...] [--force] [--json]`: every run of the
// scenario's sweep, N at a time on this machine or spread over the ranks of `mpirun -n P`; each
// run writes DIR/<run id>.h5; failures are recorded and the batch goes on; a second invocation
// keeps the complete runs and redoes the rest; DIR/summary.csv and DIR/index.h5 at the end.
// docs/batch.md describes it all.

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

#include "batch_local.h"
#include "batch_mpi.h"
#include "batch_progress.h"
#include "commands.h"
#include "json_summary.h"
#include "pdeode/batch/batch_plan.h"
#include "pdeode/batch/summary.h"
#include "pdeode/core/error.h"

namespace pdeode::cli {

namespace {

struct BatchCommandOptions {
  std::string scenario;
  std::string directory;
  int jobs{1};
  std::vector<std::string> overrides;
  bool force{false};
  bool strict{false};
  bool json{false};  ///< the final summary as one JSON object on stdout (docs/json-output.md)
};

std::filesystem::path DefaultDirectory(const std::string& scenario) {
  return std::filesystem::path("out") / DefaultOutputStem("", scenario);
}

/// DIR/batch.lock (flock), held for the rest of the process: a second batch into the same folder
/// is refused instead of interleaving its runs and summaries with this one's. The file is removed
/// when the process ends normally (a killed batch leaves it, and the next one takes it over).
class FolderLock {
 public:
  explicit FolderLock(std::filesystem::path file) : file_(std::move(file)) {
    // A batch that ends removes the file while it holds the lock; one that opened the file just
    // before then locks a removed file, so the lock counts only on the file still at the path.
    for (int attempt = 0; attempt < 100; ++attempt) {
      fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd_ < 0) {
        throw IoError(fmt::format("{}: cannot create the batch lock ({})", file_.string(), std::strerror(errno)));
      }
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd_);
        fd_ = -1;
        throw InputError(fmt::format("{}: another pdeode batch is running in this folder (it holds {})",
                                     file_.parent_path().string(), file_.string()));
      }
      struct stat held {}, named {};
      if (::fstat(fd_, &held) == 0 && ::stat(file_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
          held.st_dev == named.st_dev) {
        return;
      }
      ::close(fd_);
      fd_ = -1;
    }
    throw IoError(fmt::format("{}: the batch lock keeps being replaced", file_.string()));
  }
  ~FolderLock() {
    if (fd_ < 0) return;
    ::unlink(file_.c_str());  // still holding it: no other batch can have taken it
    ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

void LockFolder(const std::filesystem::path& directory) {
  // Static: released (and the file removed) at exit, never in a forked worker, which ends with _exit.
  static std::optional<FolderLock> lock;
  if (!lock) lock.emplace(directory / "batch.lock");
}

batch::BatchPlan Plan(const BatchCommandOptions& options, HostContext& context) {
  batch::BatchOptions batch_options;
  batch_options.scenario_file = options.scenario;
  batch_options.overrides = options.overrides;
  batch_options.directory = options.directory.empty() ? DefaultDirectory(options.scenario)
                                                      : std::filesystem::path(options.directory);
  batch_options.force = options.force;
  batch_options.strict = options.strict;
  // A large sweep takes a while to check: say how far it is, every two seconds, after the first.
  const auto start = std::chrono::steady_clock::now();
  auto next_report = start + std::chrono::seconds(2);
  batch_options.progress = [&start, &next_report](std::size_t checked, std::size_t runs) {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_report || checked == runs) return;
    next_report = now + std::chrono::seconds(2);
    std::fprintf(stderr, "pdeode batch: checking the sweep's runs: %zu of %zu (%.0f%%, %.0f s)\n", checked, runs,
                 100.0 * static_cast<double>(checked) / static_cast<double>(runs),
                 std::chrono::duration<double>(now - start).count());
  };
  batch::BatchPlan plan = batch::PlanBatch(batch_options, context.Registry());
  std::error_code error;
  std::filesystem::create_directories(plan.directory / "logs", error);
  if (error)
    throw IoError(
        fmt::format("{}: cannot create the output folder ({})", plan.directory.string(), error.message()));
  LockFolder(plan.directory);
  return plan;
}

/// What this invocation is going to do, before it starts.
void PrintPlan(const batch::BatchPlan& plan, const std::string& where) {
  std::map<std::string, int> reasons;
  for (const auto& run : plan.runs) ++reasons[run.reason];
  std::string counts;
  for (const auto& [reason, count] : reasons)
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", count, reason);
  std::fprintf(stderr, "pdeode batch %s -> %s: %zu runs (%s, %s); %zu to run %s\n",
               plan.scenario_file.c_str(), plan.directory.c_str(), plan.runs.size(),
               plan.sweep.mode == batch::SweepMode::kGrid ? "grid" : "zip", counts.c_str(), plan.CountToRun(),
               where.c_str());
}

/// Before any run starts: a summary from an earlier invocation would pass for this one's if the
/// batch were stopped before it writes its own (`pdeode report` then says there is none).
void RemoveEarlierSummary(const batch::BatchPlan& plan) {
  if (plan.CountToRun() == 0) return;
  std::error_code ignored;
  std::filesystem::remove(plan.directory / "summary.csv", ignored);
  std::filesystem::remove(plan.directory / "index.h5", ignored);
}

/// Writes the summary from the run files and prints the result (as JSON with `json`); the exit
/// code of the batch.
int Finish(const batch::BatchPlan& plan, const BatchProgress& progress, bool json) {
  const batch::SummaryTable table = batch::CollectSummary(plan);
  const auto csv = plan.directory / "summary.csv";
  const auto index = plan.directory / "index.h5";
  batch::WriteSummaryCsv(table, csv);
  batch::WriteSummaryIndex(table, plan.scenario_file.string(), index);
  const std::size_t complete = table.CountWithStatus("complete");
  const std::size_t kept = plan.runs.size() - plan.CountToRun();
  if (json) {
    const BatchInvocation invocation{progress.done(), progress.failed(), kept, progress.elapsed()};
    std::fputs(BatchJson(table, plan.scenario_file.string(), plan.directory, csv, index, invocation).c_str(), stdout);
    return complete == table.rows.size() ? 0 : 1;
  }
  std::printf("batch      %s\n", plan.scenario_file.c_str());
  std::printf("runs       %zu: %zu complete, %zu failed, %zu other\n", table.rows.size(), complete,
              table.CountWithStatus("failed"),
              table.rows.size() - complete - table.CountWithStatus("failed"));
  std::printf("this time  %zu run (%zu failed), %zu skipped (complete before), %s\n", progress.done(),
              progress.failed(), kept, FormatDuration(progress.elapsed()).c_str());
  if (progress.done() > 0 && progress.elapsed() > 0) {
    std::printf("throughput %.3g runs/s\n", progress.done() / progress.elapsed());
  }
  const auto missed = static_cast<std::size_t>(std::count_if(
      table.rows.begin(), table.rows.end(), [](const auto& row) { return row.verification == "missed"; }));
  if (missed > 0) {
    std::printf("verified   %zu run(s) missed what their design promised (column 'verification'; "
                "--strict fails them)\n", missed);
  }
  std::printf("summary    %s\nindex      %s\n", csv.c_str(), index.c_str());
  for (const auto& row : table.rows) {
    if (row.status != "complete")
      std::printf("  %-8s %s: %s\n", row.status.c_str(), row.id.c_str(), row.message.c_str());
    else if (row.verification == "missed")
      std::printf("  %-8s %s: verification missed (see its log and /verification)\n", "complete", row.id.c_str());
  }
  return complete == table.rows.size() ? 0 : 1;
}

int RunUnderMpi(const BatchCommandOptions& options, HostContext& context) {
  if (options.jobs != 1) {
    throw InputError(
        "-j cannot be combined with mpirun: each rank does one run at a time; use "
        "'mpirun -n P' with more ranks instead");
  }
  MpiWorld world;
  if (world.rank() != 0) {
    PluginRegistry* registry = nullptr;
    std::string problem;
    try {
      registry = &context.Registry();
    } catch (const Error& error) {
      problem = error.what();
    }
    world.ServeRuns(registry, problem);
    return 0;
  }
  batch::BatchPlan plan;
  try {
    plan = Plan(options, context);
  } catch (...) {
    world.StopWorkers();  // they are waiting for work that will not come
    throw;
  }
  PrintPlan(plan, fmt::format("on {} MPI ranks", world.size()));
  RemoveEarlierSummary(plan);
  BatchProgress progress(plan.CountToRun());
  try {
    world.DistributeRuns(plan, context.Registry(), progress);
  } catch (const std::exception& error) {
    // Other ranks are mid-run or waiting for rank 0: end them all rather than hang.
    std::fprintf(stderr, "pdeode: error: %s (aborting the MPI job)\n", error.what());
    world.Abort();
  }
  return Finish(plan, progress, options.json);
}

}  // namespace

CommandAction AddBatchCommand(CLI::App& app, HostContext& context) {
  auto options = std::make_shared<BatchCommandOptions>();
  auto* command = app.add_subcommand(
      "batch",
      "run every run of a scenario's sweep section (docs/batch.md): N at a time here, or spread "
      "over the ranks of 'mpirun -n P pdeode batch ...'; each run writes DIR/<run id>.h5, a "
      "failed run is recorded and the others go on, and running the same command again keeps the "
      "complete runs and redoes the rest; DIR/summary.csv and DIR/index.h5 list every run with "
      "its swept values, status and metrics (see 'pdeode report')");
  command->add_option("scenario", options->scenario, "scenario YAML file with a sweep section")->required();
  command->add_option("-o,--output", options->directory, "output folder (default out/<scenario file stem>)");
  command->add_option("-j,--jobs", options->jobs, "runs at a time on this machine (worker processes)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  command->add_option("--set", options->overrides,
                      "override a value in every run, e.g. --set simulation.t_end=5 (repeatable; "
                      "not a swept key)");
  command->add_flag("--force", options->force, "redo every run, also the complete ones");
  command->add_flag("--strict", options->strict,
                    "fail a run whose closed loop misses the eigenvalues its design promised (and "
                    "redo kept runs that did); without it the summary's verification column says so");
  command->add_flag("--json", options->json,
                    "print the final summary (counts, folder, one row per run with its status and metrics) as "
                    "one JSON object (docs/json-output.md)");
  return [&context, options]() {
    if (MpiWorld::Launched()) return RunUnderMpi(*options, context);
    const batch::BatchPlan plan = Plan(*options, context);
    const std::size_t workers = std::min<std::size_t>(options->jobs, plan.CountToRun());
    PrintPlan(plan, fmt::format("with {} worker process{}", workers, workers == 1 ? "" : "es"));
    RemoveEarlierSummary(plan);
    BatchProgress progress(plan.CountToRun());
    RunLocally(plan, options->jobs, context.Registry(), progress);
    return Finish(plan, progress, options->json);
  };
}

}  // namespace pdeode::cli
