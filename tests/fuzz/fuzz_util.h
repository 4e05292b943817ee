#pragma once
// Helpers of the fuzzers: the real `pdeode` executable run under a time limit, and what counts as
// a clean refusal (exit 2 with exactly one `pdeode: error:` line, no internal failure).
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "tests/simulation/sim_test_util.h"

namespace pdeode::testing {

namespace fs = std::filesystem;

inline long EnvOr(const char* name, long fallback) {
  const char* value = std::getenv(name);
  return value != nullptr ? std::atol(value) : fallback;
}

struct Outcome {
  int exit_code{-1};  ///< -1: a signal; -2: the time limit
  int signal{0};
  std::string err;

  bool CleanRefusal() const {
    const auto errors = simulation::testing::LinesStartingWith(err, "pdeode: error:");
    return exit_code == 2 && errors.size() == 1 && err.find("unexpected failure") == std::string::npos &&
           err.find("internal invariant") == std::string::npos;
  }
  std::string Describe() const {
    return exit_code == -2 ? "timed out"
           : signal != 0   ? "killed by signal " + std::to_string(signal)
                           : "exit " + std::to_string(exit_code);
  }
};

/// `pdeode ARGS`, killed after `limit_seconds`; stdout and stderr go to files in `scratch`.
inline Outcome RunCliWithin(const std::vector<std::string>& args, const fs::path& scratch, double limit_seconds) {
  const pid_t pid = simulation::testing::SpawnCli(args, scratch / "out", scratch / "err");
  Outcome outcome;
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > limit_seconds) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      outcome.exit_code = -2;
      return outcome;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  outcome.err = simulation::testing::ReadText(scratch / "err");
  return outcome;
}

}  // namespace pdeode::testing
