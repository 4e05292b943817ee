// pdeode._pdeode._run and _closed_loop: one run into its HDF5 file (simulation/run.h), and the
// discretised closed loop as sparse matrices (simulation/closed_loop.h) for python-control,
// scipy or a learning loop.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"

namespace pdeode::python {

namespace {

py::dict MetricsDict(const simulation::RunMetrics& m) {
  py::dict out;
  out["decay_rate_spectrum"] = m.decay_rate_spectrum;
  out["decay_rate_fit"] = m.decay_rate_fit;
  out["fit_start"] = m.fit_start;
  out["fit_end"] = m.fit_end;
  out["control_energy"] = m.control_energy;
  out["peak_control"] = m.peak_control;
  out["time_to_1pct"] = m.time_to_1pct;
  out["final_norm"] = m.final_norm;
  out["initial_norm"] = m.initial_norm;
  return out;
}

py::dict SummaryDict(const simulation::RunResult& result) {
  py::dict integrator;
  integrator["method"] = std::string(simulation::ToString(result.method));
  integrator["fixed_step"] = result.fixed_step > 0 ? py::object(py::float_(result.fixed_step)) : py::object(py::none());
  integrator["states"] = result.state_size;
  integrator["steps"] = result.stats.steps;
  integrator["rhs_evaluations"] = result.stats.rhs_evaluations;
  integrator["linear_setups"] = result.stats.linear_setups;
  integrator["linear_iterations"] = result.stats.linear_iterations;
  py::dict out;
  out["design_method"] = result.design_method.empty() ? py::object(py::none()) : py::object(py::str(result.design_method));
  out["law"] = result.law.empty() ? py::object(py::none()) : py::object(py::str(result.law));
  out["verification"] = VerificationOrNone(result.verification);
  out["integrator"] = integrator;
  out["output_rows"] = result.output_rows;
  out["design_seconds"] = result.design_seconds;
  out["simulation_seconds"] = result.simulation_seconds;
  out["metrics"] = MetricsDict(result.metrics);
  return out;
}

}  // namespace

void BindRun(py::module_& module) {
  module.def(
      "_run",
      [](std::shared_ptr<const LoadedScenario> given, const std::filesystem::path& output, bool force,
         bool strict, double max_output_bytes, const DesignHandle* design) {
        // A design drives the scenario it was made with, whatever else is passed.
        const std::shared_ptr<const LoadedScenario> scenario = design ? design->scenario : given;
        if (!scenario) throw InputError("run: no scenario");
        simulation::RunOptions options;
        options.output = output;
        options.force = force;
        options.strict = strict;
        options.max_output_bytes = max_output_bytes;
        options.overrides = scenario->overrides;
        options.prepared = design ? design->prepared.get() : nullptr;
        simulation::RunResult result;
        {
          const FrameworkCall call;
          const auto logger = GetLogger("pdeode.run");
          // RunScenario verifies only designs it makes; a given one is held to `strict` here.
          if (design) simulation::ReportVerification(*design->prepared, strict, logger);
          result = simulation::RunScenario(scenario->scenario, Registry(), options, logger);
        }
        return SummaryDict(result);
      },
      py::arg("scenario").none(true), py::arg("output"), py::arg("force"), py::arg("strict"), py::arg("max_output_bytes"),
      py::arg("design").none(true));

  module.def(
      "_closed_loop",
      [](std::shared_ptr<const LoadedScenario> given, const DesignHandle* design) {
        const std::shared_ptr<const LoadedScenario> scenario = design ? design->scenario : given;
        if (!scenario) throw InputError("closed_loop: no scenario");
        simulation::ClosedLoop loop;
        {
          const FrameworkCall call;
          std::shared_ptr<simulation::PreparedDesign> prepared;
          if (design) {
            prepared = design->prepared;
          } else {
            prepared = std::make_shared<simulation::PreparedDesign>(
                simulation::PrepareDesign(scenario->scenario, Registry(), GetLogger("pdeode.design")));
          }
          loop = simulation::AssembleScenarioLoop(scenario->scenario, *prepared, Registry());
        }
        py::list blocks;
        for (const auto& block : loop.blocks) blocks.append(py::make_tuple(block.name, block.offset, block.size));
        py::dict out;
        out["A"] = loop.A.Assembled();
        out["B"] = loop.B_ex;
        out["U"] = loop.U;
        out["U_ex"] = loop.U_ex;
        out["C"] = loop.Y;
        out["D"] = loop.Y_ex;
        out["x0"] = loop.x0;
        out["blocks"] = blocks;
        out["role"] = std::string(ToString(loop.role));
        out["plant_states"] = loop.plant_states;
        out["error_map"] = loop.has_observer && loop.role == Role::kSensor ? py::cast(loop.error_map) : py::none();
        return out;
      },
      py::arg("scenario").none(true), py::arg("design").none(true));
}

}  // namespace pdeode::python
