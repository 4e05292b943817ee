#include "batch_local.h"

#include <fmt/format.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <optional>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/plugin/call_limit.h"

namespace pdeode::cli {

namespace {

using Clock = std::chrono::steady_clock;

/// What the status a worker reported for a run (`reported`), or its exit status when it ended
/// with a run unreported, says about that run. An exit 0 with a run unreported (plugin code that
/// called exit()) is no result: the run's file decides.
/// `last_words`: what the worker sent before it ended itself (a plugin call that did not return).
batch::RunOutcome OutcomeOf(int status, bool reported, const std::string& last_words, const batch::RunTask& task) {
  batch::RunOutcome outcome;
  if (reported && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    outcome.complete = true;
    return outcome;
  }
  std::string reason;
  if (!last_words.empty()) {
    reason = last_words;
  } else if (!reported && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    reason = "the worker process exited (status 0) before it reported the run";
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 1) {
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

/// The answers of a worker: one byte per run, or the last words of a worker that ends itself
/// (kLastWords, a 32-bit length and the message), after which its pipe closes.
constexpr char kComplete = 0, kFailed = 1, kLastWords = 2;

/// One worker process: it reads run indices from `tasks` and answers each with one byte on
/// `answers`, until its task pipe closes.
struct Worker {
  pid_t pid{-1};
  int tasks{-1};    ///< the parent's write end
  int answers{-1};  ///< the parent's read end
  std::optional<std::size_t> run;
  Clock::time_point start;
  std::string last_words;  ///< why it ended itself, if it said so
};

/// Moves exactly `size` bytes with `io` (read or write), again after a signal; false at end of
/// file or on an error.
template <typename Io, typename Byte>
bool TransferAll(Io io, int fd, Byte* bytes, std::size_t size) {
  while (size > 0) {
    const ssize_t moved = io(fd, bytes, size);
    if (moved < 0 && errno == EINTR) continue;
    if (moved <= 0) return false;
    bytes += moved;
    size -= static_cast<std::size_t>(moved);
  }
  return true;
}

bool WriteAll(int fd, const void* data, std::size_t size) {
  return TransferAll(write, fd, static_cast<const char*>(data), size);
}

bool ReadAll(int fd, void* data, std::size_t size) { return TransferAll(read, fd, static_cast<char*>(data), size); }

/// The answer pipe of this worker, for its last words (a plugin call past --plugin-timeout).
int answer_pipe = -1;

void SendLastWords(const std::string& message) {
  const std::uint32_t size = static_cast<std::uint32_t>(std::min<std::size_t>(message.size(), 4096));
  static_cast<void>(WriteAll(answer_pipe, &kLastWords, 1) && WriteAll(answer_pipe, &size, sizeof size) &&
                    WriteAll(answer_pipe, message.data(), size));
}

[[noreturn]] void ServeRuns(const batch::BatchPlan& plan, PluginRegistry& registry, int tasks, int answers) {
  answer_pipe = answers;
  SetPluginCallExpiry(SendLastWords);
  std::uint64_t index = 0;
  while (ReadAll(tasks, &index, sizeof index)) {
    const batch::RunOutcome outcome = batch::ExecuteRun(TaskOf(plan, plan.runs[index]), registry);
    const char status = outcome.complete ? kComplete : kFailed;
    if (!WriteAll(answers, &status, 1)) break;
  }
  // _exit: the parent's atexit handlers and buffers are not this process's business.
  _exit(0);
}

/// SIGPIPE ignored while the workers run: a task written to a worker that died must fail with
/// EPIPE (its end is then read off its answer pipe), not end the batch.
class IgnoreBrokenPipes {
 public:
  IgnoreBrokenPipes() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &saved_);
  }
  ~IgnoreBrokenPipes() { sigaction(SIGPIPE, &saved_, nullptr); }
  IgnoreBrokenPipes(const IgnoreBrokenPipes&) = delete;
  IgnoreBrokenPipes& operator=(const IgnoreBrokenPipes&) = delete;

 private:
  struct sigaction saved_ {};
};

}  // namespace

batch::RunTask TaskOf(const batch::BatchPlan& plan, const batch::PlannedRun& run) {
  return batch::RunTask{run.sweep_run.id, plan.scenario_file, run.overrides, run.file,
                        run.log,         plan.strict,        plan.scenario_text};
}

void RunLocally(const batch::BatchPlan& plan, int jobs, PluginRegistry& registry, BatchProgress& progress) {
  const IgnoreBrokenPipes ignore_broken_pipes;
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (plan.runs[i].run) pending.push_back(i);
  }
  std::vector<Worker> workers;
  const auto close_worker_pipes = [](Worker& worker) {
    if (worker.tasks >= 0) close(worker.tasks);
    if (worker.answers >= 0) close(worker.answers);
    worker.tasks = worker.answers = -1;
  };
  const auto start_worker = [&]() -> bool {
    int to_child[2];
    int from_child[2];
    if (pipe2(to_child, O_CLOEXEC) != 0) return false;
    if (pipe2(from_child, O_CLOEXEC) != 0) {
      close(to_child[0]), close(to_child[1]);
      return false;
    }
    std::fflush(nullptr);  // or the child would print the parent's buffered output again
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) {
      close(to_child[0]), close(to_child[1]), close(from_child[0]), close(from_child[1]);
      return false;
    }
    if (pid == 0) {
      // A worker ends with the batch, however the batch ends (a SIGTERM to it alone, too): its
      // run is then left `running`, and the next invocation redoes it.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(1);  // the parent was gone before the line above
      // The other workers' pipes: a copy held here would keep their task pipes from closing.
      for (Worker& other : workers) close_worker_pipes(other);
      close(to_child[1]), close(from_child[0]);
      ServeRuns(plan, registry, to_child[0], from_child[1]);
    }
    close(to_child[0]), close(from_child[1]);
    workers.push_back(Worker{pid, to_child[1], from_child[0], std::nullopt, {}, {}});
    return true;
  };
  const auto assign = [&](Worker& worker) {
    if (pending.empty()) {
      close_worker_pipes(worker);  // nothing left: the worker ends
      return;
    }
    const std::uint64_t index = pending.front();
    if (!WriteAll(worker.tasks, &index, sizeof index)) return;  // it died; its end is seen below
    pending.pop_front();
    worker.run = index;
    worker.start = Clock::now();
  };
  const auto finish = [&](Worker& worker, int status, bool reported) {
    if (!worker.run) return;
    const auto& run = plan.runs[*worker.run];
    batch::RunOutcome outcome = OutcomeOf(status, reported, worker.last_words, TaskOf(plan, run));
    outcome.seconds = std::chrono::duration<double>(Clock::now() - worker.start).count();
    progress.Finished(run.sweep_run.id, outcome.complete, outcome.seconds, outcome.message);
    worker.run.reset();
  };

  while (static_cast<int>(workers.size()) < jobs && workers.size() < pending.size()) {
    if (!start_worker()) {
      if (workers.empty()) throw IoError(fmt::format("cannot start a worker process: {}", std::strerror(errno)));
      break;  // fewer workers than asked for
    }
  }
  for (Worker& worker : workers) assign(worker);

  while (!workers.empty()) {
    std::vector<pollfd> watched;
    for (const Worker& worker : workers) watched.push_back({worker.answers, POLLIN, 0});
    if (poll(watched.data(), watched.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw IoError(fmt::format("waiting for worker processes failed: {}", std::strerror(errno)));
    }
    for (std::size_t i = workers.size(); i-- > 0;) {
      if (watched[i].revents == 0) continue;
      Worker& worker = workers[i];
      char status = 0;
      if (worker.answers >= 0 && ReadAll(worker.answers, &status, 1)) {
        if (status == kLastWords) {
          std::uint32_t size = 0;
          if (ReadAll(worker.answers, &size, sizeof size) && size <= 4096) {
            worker.last_words.resize(size);
            if (!ReadAll(worker.answers, worker.last_words.data(), size)) worker.last_words.clear();
          }
        } else {
          finish(worker, W_EXITCODE(status == kComplete ? 0 : 1, 0), true);  // as a worker that exited 0 or 1
          assign(worker);
          if (worker.tasks >= 0) continue;
        }
      }
      // The worker's answer pipe closed: it ended, after its last run or in the middle of one.
      close_worker_pipes(worker);
      int exit_status = 0;
      while (waitpid(worker.pid, &exit_status, 0) < 0 && errno == EINTR) {
      }
      finish(worker, exit_status, false);
      workers.erase(workers.begin() + static_cast<std::ptrdiff_t>(i));
      if (!pending.empty() && start_worker()) assign(workers.back());
    }
  }
}

}  // namespace pdeode::cli
