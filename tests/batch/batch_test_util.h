#pragma once
// What the end-to-end batch tests share: run a program (the real `pdeode`, or mpirun starting
// it) to its end with its output captured, scratch folders, and run files' status.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/scratch_dir.h"

namespace pdeode::batch::testing {

namespace fs = std::filesystem;

using pdeode::testing::ScratchDir;

inline std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ProgramResult {
  int exit_code{-1};  ///< -1: killed by a signal
  std::string out;
  std::string err;
};

/// Runs `argv` (argv[0] a path) to its end, with `environment` (NAME=value) added.
inline ProgramResult RunProgram(const std::vector<std::string>& argv_text,
                                const std::vector<std::string>& environment = {}) {
  const ScratchDir scratch;
  const fs::path out = scratch / "stdout", err = scratch / "stderr";
  std::vector<std::string> copy = argv_text;
  std::vector<char*> argv;
  for (auto& arg : copy) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    for (const auto& assignment : environment) putenv(strdup(assignment.c_str()));
    const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out_fd < 0 || err_fd < 0) _exit(127);
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  EXPECT_GT(pid, 0) << "fork failed";
  int status = 0;
  waitpid(pid, &status, 0);
  ProgramResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadText(out);
  result.err = ReadText(err);
  return result;
}

/// `pdeode ARGS...`.
inline ProgramResult RunCli(std::vector<std::string> args) {
  args.insert(args.begin(), PDEODE_CLI);
  return RunProgram(args);
}

/// The modification time of `file` in nanoseconds (to tell a kept file from a rewritten one).
inline long long ModificationTime(const fs::path& file) {
  struct stat info {};
  if (stat(file.c_str(), &info) != 0) return -1;
  return static_cast<long long>(info.st_mtim.tv_sec) * 1000000000LL + info.st_mtim.tv_nsec;
}

}  // namespace pdeode::batch::testing
