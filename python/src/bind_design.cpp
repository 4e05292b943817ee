// pdeode._pdeode.design: the design of a scenario and its verification (simulation/run.h
// PrepareDesign), and what Python sees of it: the method's record as numpy arrays under the
// names of the run file's /design group, the verification as a dict.

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/storage/run_file.h"

namespace pdeode::python {

namespace {

/// The record as a dict of numpy arrays (complex for eigenvalues), floats, ints and strings.
class DictRecordSink final : public synthesis::RecordSink {
 public:
  explicit DictRecordSink(py::dict& out) : out_(out) {}
  void Matrix(const std::string& name, const Eigen::MatrixXd& value) override { out_[name.c_str()] = value; }
  void Vector(const std::string& name, const Eigen::VectorXd& value) override { out_[name.c_str()] = value; }
  void Eigenvalues(const std::string& name, const Eigen::VectorXcd& value) override { out_[name.c_str()] = value; }
  void Text(const std::string& name, const std::string& value) override { out_[name.c_str()] = value; }
  void Real(const std::string& name, double value) override { out_[name.c_str()] = value; }
  void Integer(const std::string& name, std::int64_t value) override { out_[name.c_str()] = value; }

 private:
  py::dict& out_;
};

py::dict VerificationDict(const analysis::Verification& v) {
  py::list targets;
  for (const auto& check : v.targets) {
    py::dict target;
    target["target"] = check.target;
    target["what"] = check.what;
    target["nearest"] = check.nearest;
    target["distance"] = check.distance;
    target["met"] = check.met;
    targets.append(target);
  }
  py::dict out;
  out["verdict"] = v.verdict;
  out["summary"] = v.Summary();
  out["eigenvalues"] = v.eigenvalues;
  out["spectral_abscissa"] = v.spectral_abscissa;
  out["promised_abscissa"] = v.promised_abscissa;
  out["pde_abscissa"] = v.pde_abscissa;
  out["pde_part"] = v.pde_what;
  out["tolerance"] = v.tolerance;
  out["spectrum_method"] = v.spectrum_method;
  out["targets"] = targets;
  out["findings"] = v.findings;
  // Output regulation (docs/regulation.md): T(i omega_k) from the exogenous signals to e.
  py::list regulation;
  for (const auto& transfer : v.regulation) {
    py::dict at;
    at["omega"] = transfer.omega;
    at["norm"] = transfer.norm;
    at["relative"] = transfer.relative;
    regulation.append(at);
  }
  out["regulation"] = regulation;
  return out;
}

}  // namespace

py::object VerificationOrNone(const std::optional<analysis::Verification>& verification) {
  return verification ? py::object(VerificationDict(*verification)) : py::object(py::none());
}

void BindDesign(py::module_& module) {
  py::class_<DesignHandle>(module, "_Design");

  module.def(
      "_design",
      [](std::shared_ptr<const LoadedScenario> scenario, bool strict, const std::string& stored) {
        DesignHandle handle{scenario, nullptr};
        {
          const FrameworkCall call;
          const auto logger = GetLogger("pdeode.design");
          handle.prepared = std::make_shared<simulation::PreparedDesign>(
              simulation::PrepareDesign(scenario->scenario, Registry(), logger, stored));
          if (!handle.prepared->design) {
            throw InputError(scenario->scenario.source_name +
                             ": simulation.loop is 'open': there is no design to make");
          }
          simulation::ReportVerification(*handle.prepared, strict, logger);
        }
        return handle;
      },
      py::arg("scenario").none(false), py::arg("strict"), py::arg("stored") = std::string());

  module.def("_design_record", [](const DesignHandle& handle) {
    py::dict record;
    const auto& design = *handle.prepared->design;
    if (design.record) {
      DictRecordSink sink(record);
      design.record->Store(sink);
    }
    return record;
  });

  // The design file `pdeode design -o` writes (read back by _design(..., stored)): how a Design
  // is pickled, so that unpickling reads the design instead of making it again.
  module.def(
      "_write_design",
      [](const DesignHandle& handle, const std::filesystem::path& path) {
        const FrameworkCall call;
        RunFileWriter file(path, /*overwrite=*/true,
                           simulation::DesignFileHeader(handle.scenario->scenario, handle.scenario->overrides));
        file.WriteDesign(*handle.prepared->design);
        if (handle.prepared->verification) file.WriteVerification(*handle.prepared->verification);
        file.MarkComplete();
      },
      py::arg("handle"), py::arg("path"));

  module.def("_design_info", [](const DesignHandle& handle) {
    const auto& design = *handle.prepared->design;
    py::dict info;
    info["method"] = design.method;
    info["law"] = design.law;
    info["type"] = std::string(ToString(design.type));
    info["role"] = std::string(ToString(design.role));
    info["resolution"] = design.resolution;
    info["design_seconds"] = design.design_seconds;
    info["warnings"] = design.warnings;
    info["summary"] = synthesis::FormatDesignSummary(design);
    info["verification"] = VerificationOrNone(handle.prepared->verification);
    return info;
  });
}

}  // namespace pdeode::python
