#pragma once
// Helpers of the end-to-end simulation tests: run the real `pdeode` executable (PDEODE_CLI) as a
// child process, a scratch folder per test, and reading run files back with pdeode's H5File.

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <hdf5.h>

#include "pdeode/storage/h5_file.h"
#include "tests/common/scratch_dir.h"

namespace pdeode::simulation::testing {

namespace fs = std::filesystem;

inline std::string Ex51() { return std::string(PDEODE_SOURCE_DIR) + "/scenarios/natarajan_ex51.yaml"; }
inline std::string Ex52() { return std::string(PDEODE_SOURCE_DIR) + "/scenarios/natarajan_ex52.yaml"; }
inline std::string Fixture(const std::string& name) {
  return std::string(PDEODE_SIM_FIXTURE_DIR) + "/" + name;
}

using pdeode::testing::ScratchDir;

inline std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Starts `pdeode ARGS...` with stdout/stderr redirected to files; returns the child's pid.
inline pid_t SpawnCli(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<std::string> argv_text = {PDEODE_CLI};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& arg : argv_text) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out_fd < 0 || err_fd < 0) _exit(127);
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    close(out_fd);
    close(err_fd);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

struct CliResult {
  int exit_code{-1};  ///< -1: killed by a signal
  std::string out;
  std::string err;
};

/// Runs `pdeode ARGS...` to its end.
inline CliResult RunCli(const std::vector<std::string>& args) {
  const ScratchDir scratch;
  const pid_t pid = SpawnCli(args, scratch / "stdout", scratch / "stderr");
  EXPECT_GT(pid, 0) << "fork failed";
  int status = 0;
  waitpid(pid, &status, 0);
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadText(scratch / "stdout");
  result.err = ReadText(scratch / "stderr");
  return result;
}

/// The lines of `text` that start with `prefix`.
inline std::vector<std::string> LinesStartingWith(const std::string& text, const std::string& prefix) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) lines.push_back(line);
  }
  return lines;
}

/// A string attribute read with its own file type (character set included). pdeode's
/// H5File::GetStringAttribute reads into an ASCII memory type, which HDF5 refuses to convert from
/// the UTF-8 strings H5File::SetAttribute writes ("cannot read attribute"), so the tests read the
/// status themselves. Throws std::runtime_error when the attribute cannot be read.
inline std::string ReadStringAttribute(const fs::path& file, const std::string& object, const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(file.string() + ": cannot open");
  std::string value;
  bool ok = false;
  const hid_t attribute = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attribute >= 0) {
    const hid_t type = H5Aget_type(attribute);
    if (H5Tis_variable_str(type) > 0) {
      char* text = nullptr;
      const hid_t memory = H5Tcopy(type);
      ok = H5Aread(attribute, memory, &text) >= 0 && text != nullptr;
      if (ok) value = text;
      if (text != nullptr) H5free_memory(text);
      H5Tclose(memory);
    } else {
      std::string buffer(H5Tget_size(type), '\0');
      const hid_t memory = H5Tcopy(type);  // same size and character set as in the file
      ok = H5Aread(attribute, memory, buffer.data()) >= 0;
      H5Tclose(memory);
      while (!buffer.empty() && buffer.back() == '\0') buffer.pop_back();
      value = buffer;
    }
    H5Tclose(type);
    H5Aclose(attribute);
  }
  H5Fclose(f);
  if (!ok) throw std::runtime_error(file.string() + ": cannot read attribute " + object + " " + name);
  return value;
}

/// A finished (or killed) run file, read back.
struct RunFile {
  std::string status;
  Eigen::VectorXd t;
  Eigen::MatrixXd w, u;
};

inline RunFile ReadRun(const fs::path& file) {
  RunFile run;
  run.status = ReadStringAttribute(file, "/", "status");
  const H5File h5(file, H5File::Mode::kReadOnly);
  run.t = h5.ReadMatrix("/trajectory/t").col(0);
  run.w = h5.ReadMatrix("/trajectory/w");
  run.u = h5.ReadMatrix("/trajectory/u");
  return run;
}

/// The output row of time t on a uniform grid of step dt (checked against the stored t).
inline Eigen::Index RowAt(const RunFile& run, double t, double dt) {
  const auto row = static_cast<Eigen::Index>(std::llround(t / dt));
  EXPECT_LT(row, run.t.size());
  if (row >= run.t.size()) return run.t.size() - 1;
  EXPECT_NEAR(run.t(row), t, 1e-9);
  return row;
}

/// Runs a scenario through the CLI into `file` and expects success.
inline void RunOk(const std::string& scenario, const fs::path& file, const std::vector<std::string>& sets) {
  std::vector<std::string> args = {"run", scenario, "-o", file.string(), "--force"};
  for (const auto& set : sets) {
    args.push_back("--set");
    args.push_back(set);
  }
  const CliResult result = RunCli(args);
  ASSERT_EQ(result.exit_code, 0) << "stderr:\n" << result.err << "\nstdout:\n" << result.out;
  ASSERT_TRUE(fs::exists(file));
}

}  // namespace pdeode::simulation::testing
