#pragma once
/// @file
/// The native half of the Python module `pdeode` (python/pdeode/__init__.py is the public API):
/// one function per file below registers its part of `pdeode._pdeode`.
///
/// Threading: every call that designs, integrates or discretises releases the GIL and holds
/// `FrameworkLock()` instead, since the plugin registry (scanned and extended by scenarios'
/// `pde.plugin_path`) is one per process and not safe for concurrent use.

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pdeode/plugin/registry.h"
#include "pdeode/scenario/scenario.h"
#include "pdeode/simulation/run.h"

namespace pdeode::python {

namespace py = pybind11;

/// A scenario as loaded, with the `--set`-style overrides that were applied (recorded in run files).
struct LoadedScenario {
  Scenario scenario;
  std::vector<std::string> overrides;
};

/// A design with everything it refers to (the plugin's model, the bound problem).
struct DesignHandle {
  std::shared_ptr<const LoadedScenario> scenario;
  std::shared_ptr<simulation::PreparedDesign> prepared;
};

/// The process's plugin registry: the default search path, scanned on first use.
/// Call with FrameworkLock() held.
PluginRegistry& Registry();
std::mutex& FrameworkLock();

/// Held for the duration of a call into the framework: the GIL released first (other Python
/// threads run; a thread waiting for the lock does not hold the GIL), then FrameworkLock() taken.
class FrameworkCall {
 public:
  FrameworkCall() : lock_(FrameworkLock()) {}
  FrameworkCall(const FrameworkCall&) = delete;
  FrameworkCall& operator=(const FrameworkCall&) = delete;

 private:
  py::gil_scoped_release unlocked_;  // declared first: released before the lock is waited for
  std::lock_guard<std::mutex> lock_;
};

/// The verification as a dict (verdict, eigenvalues, targets, findings, ...), or None.
py::object VerificationOrNone(const std::optional<analysis::Verification>& verification);

void BindErrors(py::module_& module);
void BindScenario(py::module_& module);
void BindDesign(py::module_& module);
void BindRun(py::module_& module);
void BindModel(py::module_& module);

}  // namespace pdeode::python
