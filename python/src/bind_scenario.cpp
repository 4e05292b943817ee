// pdeode._pdeode.Scenario and the two loaders: from a file, from text (python/pdeode/__init__.py
// turns a dict into JSON text, which is YAML).

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "bindings.h"
#include "pdeode/scenario/yaml_document.h"

namespace pdeode::python {

namespace {

std::shared_ptr<const LoadedScenario> Loaded(Scenario scenario, std::vector<std::string> overrides) {
  return std::make_shared<const LoadedScenario>(LoadedScenario{std::move(scenario), std::move(overrides)});
}

/// A YAML value as Python: maps dicts, sequences lists; a plain scalar a bool, int or float when
/// YAML's core schema reads it so (and the reader accepts it as one), a str otherwise; a quoted
/// or !!str scalar is a str. Non-finite numbers (.nan, .inf) stay text, as the reader refuses them.
py::object ToPython(const ScenarioNode& node) {
  if (node.IsMap()) {
    py::dict out;
    for (const auto& [key, value] : node.Entries()) out[py::str(key)] = ToPython(value);
    return out;
  }
  if (node.IsSequence()) {
    py::list out;
    for (const auto& element : node.Elements()) out.append(ToPython(element));
    return out;
  }
  if (node.IsNull()) return py::none();
  const std::string tag = node.Tag(), text = node.AsString();
  if (tag != "?") {
    if (tag == "tag:yaml.org,2002:int") return py::int_(node.AsInteger());
    if (tag == "tag:yaml.org,2002:float") return py::float_(node.AsReal());
    if (tag == "tag:yaml.org,2002:bool") return py::bool_(node.AsBoolean());
    return py::str(text);
  }
  if (text == "true" || text == "True" || text == "TRUE") return py::bool_(true);
  if (text == "false" || text == "False" || text == "FALSE") return py::bool_(false);
  try {
    if (IsYamlIntegerLiteral(text)) return py::int_(node.AsInteger());
    return py::float_(node.AsReal());
  } catch (const InputError&) {
    return py::str(text);  // an expression, a choice, a name
  }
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
      })
      .def("to_dict",
           [](const LoadedScenario& s) {
             ScenarioNode root = ScenarioNode::LoadString(s.scenario.text, s.scenario.source_name);
             for (const auto& assignment : s.overrides) root.Override(assignment);
             return ToPython(root);
           },
           "The scenario with its overrides applied, as the dict pdeode.load_scenario(dict) reads "
           "(numbers as int or float, booleans as bool, everything else as str).")
      // Pickled as its text, source name and overrides; unpickling reads and checks it again.
      .def(py::pickle(
          [](const LoadedScenario& s) { return py::make_tuple(s.scenario.text, s.scenario.source_name, s.overrides); },
          [](const py::tuple& state) {
            if (state.size() != 3) throw InputError("pdeode.Scenario: not a pickled Scenario");
            auto overrides = state[2].cast<std::vector<std::string>>();
            Scenario scenario = LoadScenarioText(state[0].cast<std::string>(), state[1].cast<std::string>(), overrides);
            return std::make_shared<LoadedScenario>(LoadedScenario{std::move(scenario), std::move(overrides)});
          }));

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
