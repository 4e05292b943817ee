// pdeode._pdeode._run and _closed_loop: one run into its HDF5 file (simulation/run.h), and the
// discretised closed loop as sparse matrices (simulation/closed_loop.h) for python-control,
// scipy or a learning loop.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>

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

/// Thrown from the progress hook when Python has a pending signal (Ctrl-C): the run file is marked
/// failed on the way out (RunScenario), and the binding raises the pending KeyboardInterrupt.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& why) : std::runtime_error("interrupted: " + why) {}
};

/// The run's progress hook: at most every 0.05 s of wall time it takes the GIL, lets Python handle
/// its signals (PyErr_CheckSignals) and calls the user's `progress(t, t_end)` if there is one.
std::function<void(double, double)> PythonProgress(py::object progress) {
  using Clock = std::chrono::steady_clock;
  auto next = std::make_shared<Clock::time_point>(Clock::now());
  return [progress = std::make_shared<py::object>(std::move(progress)), next](double t, double t_end) {
    const auto now = Clock::now();
    if (now < *next && t < t_end) return;
    *next = now + std::chrono::milliseconds(50);
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw Interrupted("a signal (e.g. Ctrl-C) reached Python");
    if (!progress->is_none()) {
      try {
        (*progress)(t, t_end);
      } catch (py::error_already_set& error) {
        const std::string why = std::string("the progress callback raised ") + error.what();
        error.restore();  // the callback's own exception is what the caller gets
        throw Interrupted(why);
      }
    }
  };
}

}  // namespace

void BindRun(py::module_& module) {
  module.def(
      "_run",
      [](std::shared_ptr<const LoadedScenario> given, const std::filesystem::path& output, bool force,
         bool strict, double max_output_bytes, const DesignHandle* design, py::object progress) {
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
        options.progress = PythonProgress(std::move(progress));
        options.verify_alongside = true;
        simulation::RunResult result;
        try {
          const FrameworkCall call;
          const auto logger = GetLogger("pdeode.run");
          // RunScenario verifies only designs it makes; a given one is held to `strict` here.
          if (design) simulation::ReportVerification(*design->prepared, strict, logger);
          result = simulation::RunScenario(scenario->scenario, Registry(), options, logger);
        } catch (const Interrupted&) {
          throw py::error_already_set();  // the KeyboardInterrupt (or the callback's exception) pending
        }
        return SummaryDict(result);
      },
      py::arg("scenario").none(true), py::arg("output"), py::arg("force"), py::arg("strict"), py::arg("max_output_bytes"),
      py::arg("design").none(true), py::arg("progress").none(true));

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
