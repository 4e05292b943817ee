// pdeode._pdeode.Scenario and the two loaders: from a file, from text (python/pdeode/__init__.py
// turns a dict into JSON text, which is YAML).

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "bindings.h"

namespace pdeode::python {

namespace {

std::shared_ptr<const LoadedScenario> Loaded(Scenario scenario, std::vector<std::string> overrides) {
  return std::make_shared<const LoadedScenario>(LoadedScenario{std::move(scenario), std::move(overrides)});
}

}  // namespace

void BindScenario(py::module_& module) {
  py::class_<LoadedScenario, std::shared_ptr<LoadedScenario>>(module, "Scenario",
      "A scenario as read and checked (docs/scenario-format.md); immutable. Load it with "
      "pdeode.load_scenario.")
      .def_property_readonly("name", [](const LoadedScenario& s) { return s.scenario.name; })
      .def_property_readonly("description", [](const LoadedScenario& s) { return s.scenario.description; })
      .def_property_readonly("source", [](const LoadedScenario& s) { return s.scenario.source_name; },
                             "the file it was read from (or the name given to a dict)")
      .def_property_readonly("text", [](const LoadedScenario& s) { return s.scenario.text; },
                             "the scenario's full text, as stored in every run file")
      .def_property_readonly("overrides", [](const LoadedScenario& s) { return s.overrides; },
                             "the key.path=value assignments applied after reading")
      .def_property_readonly("plugin", [](const LoadedScenario& s) { return s.scenario.pde.plugin; })
      .def_property_readonly("role", [](const LoadedScenario& s) { return std::string(ToString(s.scenario.pde.role)); })
      .def_property_readonly("resolution", [](const LoadedScenario& s) { return s.scenario.pde.resolution; },
                             "pde.resolution (0: the plugin's default)")
      .def_property_readonly("design_method", [](const LoadedScenario& s) { return s.scenario.design.method.name; })
      .def_property_readonly("design_type",
                             [](const LoadedScenario& s) { return std::string(ToString(s.scenario.design.type)); })
      .def_property_readonly("open_loop",
                             [](const LoadedScenario& s) {
                               return s.scenario.simulation.loop == SimulationSection::Loop::kOpen;
                             })
      .def_property_readonly("t_end", [](const LoadedScenario& s) { return s.scenario.simulation.t_end; })
      .def_property_readonly("dt_output", [](const LoadedScenario& s) { return s.scenario.simulation.dt_output; })
      .def("__repr__", [](const LoadedScenario& s) {
        return "<pdeode.Scenario " + (s.scenario.name.empty() ? s.scenario.source_name : s.scenario.name) + ">";
      });

  module.def(
      "_load_scenario_file",
      [](const std::filesystem::path& file, std::vector<std::string> overrides) {
        // Without the GIL: a pipe with no writer blocks here, not every Python thread.
        std::optional<Scenario> loaded;
        {
          py::gil_scoped_release unlocked;
          loaded = LoadScenario(file, overrides);
        }
        Scenario scenario = std::move(*loaded);  // before `overrides` is moved from
        return Loaded(std::move(scenario), std::move(overrides));
      },
      py::arg("file"), py::arg("overrides"));
  module.def(
      "_load_scenario_text",
      [](const std::string& text, const std::string& source_name, std::vector<std::string> overrides) {
        Scenario scenario = LoadScenarioText(text, source_name, overrides);
        return Loaded(std::move(scenario), std::move(overrides));
      },
      py::arg("text"), py::arg("source_name"), py::arg("overrides"));
}

}  // namespace pdeode::python
