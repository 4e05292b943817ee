#pragma once
// Drawing is left to Python (h5py + matplotlib, Debian's python3-h5py / python3-matplotlib):
// the host runs a script of tools/ (installed in share/pdeode) and, when it cannot, says how to run it by hand — a missing
// plot never fails a command whose data were written.

#include <string>
#include <vector>

namespace pdeode::cli {

/// The script: $`environment_variable` if set, else `script` in the data folder of this host,
/// `<folder of the executable>/../share/pdeode` (in a build tree the build copies the scripts
/// there; an install puts them there), so an installed or moved host never needs the sources.
std::string PlotScriptPath(const char* environment_variable, const char* script);

/// Runs `$PDEODE_PYTHON` (default /usr/bin/python3, not whatever is first on PATH) on `script`
/// with `arguments`. Returns true on success; otherwise prints a warning with the command line.
bool RunPlotScript(const std::string& script, const std::vector<std::string>& arguments,
                   bool quiet_stdout = false);

/// A plot script drawing while the host goes on (`quiet_stdout` as for RunPlotScript). `Wait()`
/// (or the destructor) waits for it and returns what RunPlotScript would.
class BackgroundPlot {
 public:
  BackgroundPlot(const std::string& script, const std::vector<std::string>& arguments, bool quiet_stdout);
  ~BackgroundPlot();
  BackgroundPlot(const BackgroundPlot&) = delete;
  BackgroundPlot& operator=(const BackgroundPlot&) = delete;
  bool Wait();

 private:
  std::vector<std::string> argv_;
  int pid_;
  bool waited_{false};
  bool drawn_{false};
};

/// `argv` as one shell-quoted line (for messages).
std::string ShellCommand(const std::vector<std::string>& argv);

}  // namespace pdeode::cli
