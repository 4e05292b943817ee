#include "plot_script.h"

#include <sys/wait.h>
#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace pdeode::cli {

namespace {

std::string Python() {
  if (const char* python = std::getenv("PDEODE_PYTHON")) return python;
  return "/usr/bin/python3";
}

/// Starts `argv` (-1 when it cannot be started); `quiet_stdout`: the child's standard output goes
/// to standard error (stdout carries a JSON summary or a table still to come).
pid_t Start(const std::vector<std::string>& argv_text, bool quiet_stdout) {
  std::vector<std::string> copy = argv_text;
  std::vector<char*> argv;
  for (auto& arg : copy) argv.push_back(arg.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (quiet_stdout) dup2(STDERR_FILENO, STDOUT_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// The exit status of a started child (127 when it could not be started).
int Finish(pid_t pid) {
  if (pid < 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

bool Report(int status, const std::vector<std::string>& argv) {
  if (status == 0) return true;
  std::fprintf(stderr,
               "pdeode: warning: the plot was not drawn (exit status %d; needs python3-h5py and "
               "python3-matplotlib). Run by hand:\n  %s\n",
               status, ShellCommand(argv).c_str());
  return false;
}

std::vector<std::string> PythonCommand(const std::string& script, const std::vector<std::string>& arguments) {
  std::vector<std::string> argv{Python(), script};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return argv;
}

}  // namespace

std::string PlotScriptPath(const char* environment_variable, const char* script) {
  if (const char* chosen = std::getenv(environment_variable)) return chosen;
  // /proc/self/exe (symlinks resolved): a host reached through a symlink in another bin folder
  // still finds the scripts of its own prefix.
  std::error_code error;
  const std::filesystem::path program = boost::dll::program_location(error);
  if (error || program.empty()) return script;  // the warning then shows the bare name
  return (program.parent_path() / PDEODE_DATA_FROM_BINDIR / script).lexically_normal().string();
}

std::string ShellCommand(const std::vector<std::string>& argv) {
  std::string text;
  for (const auto& arg : argv) {
    const bool plain = arg.find_first_not_of(
                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-/=+,") ==
                       std::string::npos;
    text += (text.empty() ? "" : " ") + (plain ? arg : "'" + arg + "'");
  }
  return text;
}

bool RunPlotScript(const std::string& script, const std::vector<std::string>& arguments, bool quiet_stdout) {
  const auto argv = PythonCommand(script, arguments);
  return Report(Finish(Start(argv, quiet_stdout)), argv);
}

BackgroundPlot::BackgroundPlot(const std::string& script, const std::vector<std::string>& arguments,
                               bool quiet_stdout)
    : argv_(PythonCommand(script, arguments)), pid_(Start(argv_, quiet_stdout)) {}

BackgroundPlot::~BackgroundPlot() { Wait(); }

bool BackgroundPlot::Wait() {
  if (!waited_) {
    drawn_ = Report(Finish(pid_), argv_);
    waited_ = true;
  }
  return drawn_;
}

}  // namespace pdeode::cli
