#include "batch_local.h"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>

#include "pdeode/core/error.h"

namespace pdeode::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Worker {
  std::size_t run;  ///< index into plan.runs
  Clock::time_point start;
};

/// What a worker's end says about its run.
batch::RunOutcome OutcomeOf(int status, const batch::RunTask& task) {
  batch::RunOutcome outcome;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    outcome.complete = true;
    return outcome;
  }
  std::string reason;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 1) {
    // The worker recorded the failure in the file; this is only in case it could not.
    reason = "the worker process gave no reason";
  } else if (WIFEXITED(status)) {
    reason = fmt::format("the worker process exited with status {}", WEXITSTATUS(status));
  } else if (WIFSIGNALED(status)) {
    reason = fmt::format("the worker process was killed by signal {} ({})", WTERMSIG(status),
                         strsignal(WTERMSIG(status)));
  } else {
    reason = "the worker process ended abnormally";
  }
  try {
    outcome.message = batch::FinishFailedRun(task, reason);
  } catch (const Error& error) {
    outcome.message = fmt::format("{} (and the failure could not be recorded: {})", reason, error.what());
  }
  if (outcome.message.empty()) outcome.complete = true;  // it did finish its file after all
  return outcome;
}

}  // namespace

batch::RunTask TaskOf(const batch::BatchPlan& plan, const batch::PlannedRun& run) {
  return batch::RunTask{run.sweep_run.id, plan.scenario_file, run.overrides, run.file, run.log, plan.strict};
}

void RunLocally(const batch::BatchPlan& plan, int jobs, PluginRegistry& registry, BatchProgress& progress) {
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (plan.runs[i].run) pending.push_back(i);
  }
  std::map<pid_t, Worker> workers;
  while (!pending.empty() || !workers.empty()) {
    while (static_cast<int>(workers.size()) < jobs && !pending.empty()) {
      const std::size_t index = pending.front();
      std::fflush(nullptr);  // or the child would print the parent's buffered output again
      const pid_t pid = fork();
      if (pid < 0) {
        if (workers.empty()) {
          throw IoError(fmt::format("cannot start a worker process: {}", std::strerror(errno)));
        }
        break;  // out of processes for now: wait for one to end
      }
      if (pid == 0) {
        const batch::RunOutcome outcome = batch::ExecuteRun(TaskOf(plan, plan.runs[index]), registry);
        // _exit: the parent's atexit handlers and buffers are not this process's business.
        _exit(outcome.complete ? 0 : 1);
      }
      pending.pop_front();
      workers.emplace(pid, Worker{index, Clock::now()});
    }
    int status = 0;
    const pid_t ended = waitpid(-1, &status, 0);
    if (ended < 0) {
      if (errno == EINTR) continue;
      throw IoError(fmt::format("waiting for worker processes failed: {}", std::strerror(errno)));
    }
    const auto found = workers.find(ended);
    if (found == workers.end()) continue;  // not one of ours
    const Worker worker = found->second;
    workers.erase(found);
    const auto& run = plan.runs[worker.run];
    batch::RunOutcome outcome = OutcomeOf(status, TaskOf(plan, run));
    outcome.seconds = std::chrono::duration<double>(Clock::now() - worker.start).count();
    progress.Finished(run.sweep_run.id, outcome.complete, outcome.seconds, outcome.message);
  }
}

}  // namespace pdeode::cli
