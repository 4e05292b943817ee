// `pdeode._pdeode`: the native module behind `import pdeode` (python/pdeode/__init__.py).

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "pdeode/core/logging.h"
#include "pdeode/core/version.h"

namespace pdeode::python {

std::mutex& FrameworkLock() {
  static std::mutex lock;
  return lock;
}

PluginRegistry& Registry() {
  static std::unique_ptr<PluginRegistry> registry;
  if (!registry) {
    registry = std::make_unique<PluginRegistry>(GetLogger("pdeode.plugins"));
    registry->ScanDefaultPath();
  }
  return *registry;
}

}  // namespace pdeode::python

PYBIND11_MODULE(_pdeode, module) {
  namespace py = pybind11;
  using namespace pdeode::python;
  module.doc() = "pdeode's native module; use the package `pdeode`, not this module";
  module.attr("__version__") = pdeode::kVersion;
  // A library should not talk unless asked: warnings and errors only (the command line's
  // default is info). pdeode.set_log_level changes it; SPDLOG_LEVEL is read as by the host.
  pdeode::SetLogLevel("warn");
  pdeode::LoadLogLevelsFromEnvironment();
  module.def("set_log_level", &pdeode::SetLogLevel, py::arg("level"),
             "trace|debug|info|warn|error|critical|off for every pdeode logger (stderr)");
  BindErrors(module);
  BindScenario(module);
  BindDesign(module);
  BindRun(module);
  BindModel(module);
}
