// pdeode._pdeode: the plugins found, and one configured PDE model with its exact view (G(s),
// known eigenvalues) and its discrete view (sparse A, B, C, D at a resolution).

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include <cmath>
#include <variant>

#include "bindings.h"
#include "pdeode/core/error.h"

namespace pdeode::python {

namespace {

/// The most closed-form eigenvalues one call returns (plugin-check asks for a few dozen).
constexpr long long kMaxEigenvalues = 100000;

/// A model and the name it was created under.
struct ModelHandle {
  std::string plugin;
  std::shared_ptr<const PdeModel> model;
};

py::dict SchemaEntry(const ParameterSpec& spec) {
  py::dict entry;
  entry["name"] = spec.name;
  entry["allowed"] = spec.AllowedText();
  // The default as its type (float, int, bool, or str for choices and expressions), its text beside.
  entry["default"] = std::visit([](const auto& value) { return py::cast(value); }, spec.default_value);
  entry["default_text"] = spec.DefaultText();
  entry["type"] = std::string(ToString(spec.type));
  entry["unit"] = spec.unit;
  entry["doc"] = spec.doc;
  return entry;
}

}  // namespace

void BindModel(py::module_& module) {
  module.def("_plugins", []() {
    std::vector<PluginListing> listings;
    {
      const FrameworkCall call;
      listings = Registry().List();
    }
    py::list out;
    for (const auto& listing : listings) {
      py::dict plugin;
      plugin["name"] = listing.name;
      plugin["version"] = listing.version;
      plugin["file"] = listing.file;
      plugin["description"] = listing.description;
      py::list parameters;
      if (listing.schema) {
        for (const auto& spec : listing.schema->specs()) parameters.append(SchemaEntry(spec));
      }
      plugin["parameters"] = parameters;
      out.append(plugin);
    }
    return out;
  });

  py::class_<ModelHandle>(module, "_Model");

  module.def(
      "_model",
      [](const std::string& plugin, const std::map<std::string, std::string>& parameters) {
        std::map<std::string, RawParameter> raw;
        for (const auto& [name, text] : parameters) raw[name] = RawParameter{text, "parameters"};
        const FrameworkCall call;
        return ModelHandle{plugin, std::shared_ptr<const PdeModel>(Registry().CreateModel(plugin, raw, "parameters"))};
      },
      py::arg("plugin"), py::arg("parameters"));

  module.def("_model_info", [](const ModelHandle& handle) {
    const ModelInfo info = handle.model->Info();
    py::list roles;
    for (const Role role : info.roles) roles.append(std::string(ToString(role)));
    py::dict out;
    out["plugin"] = handle.plugin;
    out["roles"] = roles;
    out["input_names"] = info.input_names;
    out["output_names"] = info.output_names;
    out["stiffness"] = std::string(ToString(info.stiffness));
    out["default_resolution"] = info.default_resolution;
    out["declared_order"] = info.declared_order;
    out["stable_part_abscissa"] = info.stable_part_abscissa;
    return out;
  });

  module.def(
      "_transfer_function",
      [](const ModelHandle& handle, Complex s) -> Eigen::MatrixXcd {
        if (!std::isfinite(s.real()) || !std::isfinite(s.imag())) {
          throw InputError("transfer_function: s is not a finite number");
        }
        const FrameworkCall call;
        try {
          return handle.model->TransferFunction(s);
        } catch (const PluginError& error) {
          // The host's contract check refuses a non-finite G, which is what a pole gives.
          throw InputError(fmt::format("transfer_function: G is not finite at s = {}{:+}i: s is an eigenvalue "
                                       "of the PDE (a pole of G) or too close to one ({})",
                                       s.real(), s.imag(), error.what()));
        }
      },
      py::arg("model"), py::arg("s"));

  module.def(
      "_known_eigenvalues",
      [](const ModelHandle& handle, long long count) {
        if (count < 0 || count > kMaxEigenvalues) {
          throw InputError(fmt::format("eigenvalues: count {}: expected an integer in [0, {}]", count, kMaxEigenvalues));
        }
        std::vector<Complex> values;
        {
          const FrameworkCall call;
          values = handle.model->KnownEigenvalues(static_cast<int>(count));
        }
        return Eigen::VectorXcd(Eigen::Map<const Eigen::VectorXcd>(values.data(), static_cast<Eigen::Index>(values.size())));
      },
      py::arg("model"), py::arg("count"));

  module.def(
      "_unstable_modes",
      [](const ModelHandle& handle) {
        std::vector<UnstableMode> modes;
        {
          const FrameworkCall call;
          modes = handle.model->UnstableModes();
        }
        py::list out;
        for (const auto& mode : modes) {
          py::dict entry;
          entry["eigenvalue"] = mode.lambda();
          entry["pair"] = mode.pair();
          entry["output_coupling"] = Eigen::VectorXcd(mode.OutputCoupling());
          entry["input_coupling"] = Eigen::RowVectorXcd(mode.InputCoupling());
          entry["description"] = mode.description;
          out.append(entry);
        }
        return out;
      },
      py::arg("model"));

  module.def(
      "_discretize",
      [](const ModelHandle& handle, long long resolution) {
        // The bound of a scenario's pde.resolution (scenario/scenario.cpp).
        if (resolution < 2 || resolution > 10000000) {
          throw InputError("discretize: resolution " + std::to_string(resolution) +
                           ": expected an integer in [2, 1e7]");
        }
        DiscreteSystem system;
        {
          const FrameworkCall call;
          system = handle.model->Discretize(static_cast<int>(resolution));
        }
        py::dict profiles, profile_inputs;
        for (const auto& profile : system.profiles) {
          profiles[profile.name.c_str()] = profile.map;
          if (profile.input_map.size() > 0) profile_inputs[profile.name.c_str()] = profile.input_map;
        }
        py::dict out;
        out["A"] = system.A;
        out["B"] = system.B;
        out["C"] = system.C;
        out["D"] = system.D;
        // An interval's nodes stay a 1-D array; a plate's are (number of nodes) x 2, with the
        // axes of its grid.
        if (system.dimension() == 1) {
          out["nodes"] = Eigen::VectorXd(system.nodes.col(0));
        } else {
          out["nodes"] = system.nodes;
          py::list grid;
          for (const auto& axis : system.grid) grid.append(axis);
          out["grid"] = grid;
        }
        out["gram"] = system.gram;
        out["profiles"] = profiles;
        out["profile_inputs"] = profile_inputs;
        return out;
      },
      py::arg("model"), py::arg("resolution"));
}

}  // namespace pdeode::python
