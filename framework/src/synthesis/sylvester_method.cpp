// The Sylvester designs as a design method (synthesis/design.h): the record, the realization
// and the promise of a SylvesterDesign.

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "pdeode/synthesis/design.h"
#include "pdeode/synthesis/gain.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace pdeode::synthesis {

namespace {

constexpr int kDigits = 7;

class SylvesterRecord final : public DesignRecord {
 public:
  explicit SylvesterRecord(SylvesterDesign design) : design_(std::move(design)) {}

  std::string Summary() const override {
    const SylvesterDesign& d = design_;
    const bool actuator = d.role == Role::kActuator;
    std::string text;
    text += fmt::format("  plant after moving unstable PDE modes: n = {} ({} moved)\n", d.plant.E.rows(),
                        d.plant.E.rows() - d.plant.original_states);
    text += fmt::format("  sigma(E1)          {}\n", FormatList(d.split.eigenvalues1, kDigits));
    text += fmt::format("  PBH margins        {}\n", FormatMatrix(d.margins.margins.transpose(), kDigits));
    if (actuator) {
      if (d.filter_pole > 0) {
        text += fmt::format("  input filter       x_u' = p (v - x_u), p = {:g} (Remark 3.8): the design sees G(s) p/(s + p)\n",
                            d.filter_pole);
        text += fmt::format("  PiB1 (exact, filtered)  {}   (contour error estimate {:.1e})\n",
                            FormatMatrix(d.PiB, kDigits), d.projection.error_estimate);
        text += fmt::format("  PiB1 of the PDE alone   {}\n", FormatMatrix(d.PiB_unfiltered, kDigits));
      } else {
        text += fmt::format("  PiB1 (exact)       {}   (contour error estimate {:.1e})\n",
                            FormatMatrix(d.PiB, kDigits), d.projection.error_estimate);
      }
      text += fmt::format("  Pi_h B_h (N = {})  {}   (Sylvester residual {:.1e})\n", d.resolution,
                          FormatMatrix(d.PiB_h, kDigits), d.pi_residual);
      text += fmt::format("  K ({})   {}\n", d.gain_method_K, FormatMatrix(d.K, kDigits));
      text += fmt::format("  sigma(E1 + (PiB1 + J1) K)  {}\n", FormatList(d.achieved_eigs_K, kDigits));
    } else {
      text += fmt::format("  C1Pi (exact)       {}   (contour error estimate {:.1e})\n",
                          FormatMatrix(d.CPi, kDigits), d.projection.error_estimate);
      text += fmt::format("  C_h Pi_h (N = {})  {}   (Sylvester residual {:.1e})\n", d.resolution,
                          FormatMatrix(d.PiB_h, kDigits), d.pi_residual);
    }
    if (d.L.size() > 0) {
      text += fmt::format("  L ({})   {}\n", d.gain_method_L, FormatMatrix(d.L.transpose(), kDigits));
      text += fmt::format("  sigma({})  {}\n", actuator ? "E + L G" : "E1 + L (C1Pi + J1)",
                          FormatList(d.achieved_eigs_L, kDigits));
    }
    return text;
  }

  void Store(RecordSink& sink) const override {
    const SylvesterDesign& d = design_;
    sink.Matrix("E", d.plant.E);
    sink.Matrix("T", d.split.t);
    sink.Matrix("E1", d.split.e1);
    sink.Eigenvalues("eig_E1", d.split.eigenvalues1);
    sink.Vector("margin", d.margins.margins);
    if (d.role == Role::kActuator) {
      sink.Matrix("PiB", d.PiB);
      sink.Matrix("PiB_h", d.PiB_h);
      if (d.filter_pole > 0) {
        sink.Real("input_filter_pole", d.filter_pole);
        sink.Matrix("PiB_unfiltered", d.PiB_unfiltered);
      }
      sink.Matrix("K_w", d.K_w);
      sink.Matrix("K_z", d.K_z);
    } else {
      sink.Matrix("CPi", d.CPi);
      sink.Matrix("CPi_h", d.PiB_h);
      sink.Matrix("Pi2L", d.Pi2L);
    }
    StoreGains(sink, d.K, d.L, d.L_w, d.achieved_eigs_K, d.achieved_eigs_L);
    sink.Matrix("J1", d.J1);  // with PiB (resp. CPi) it gives the pair K (resp. L) was chosen on
    sink.Matrix("Pi_h", d.Pi_h);
    sink.Real("projection_error_estimate", d.projection.error_estimate);
    sink.Real("pi_relative_residual", d.pi_residual);
    sink.Text("gain_method_K", d.gain_method_K);
    sink.Text("gain_method_L", d.gain_method_L);
    if (d.X_K.size() > 0) sink.Matrix("X_K", d.X_K);
    if (d.X_L.size() > 0) sink.Matrix("X_L", d.X_L);
  }

 private:
  SylvesterDesign design_;
};

/// The law's name, as the realization and the comparison table show it.
std::string SylvesterLaw(const SylvesterDesign& design, const DesignPde& pde) {
  std::string law = design.role == Role::kSensor         ? "Theorem 4.4 observer"
                    : design.type == DesignType::kOutput ? "Theorem 3.7 output feedback"
                                                         : "Theorem 3.4 state feedback";
  if (pde.filtered()) law += fmt::format(" with the Remark 3.8 input filter p/(s + p), p = {:g}", pde.filter_pole());
  if (pde.moved_states() > 0) law += fmt::format(" ({} PDE mode(s) moved into the ODE)", pde.moved_states());
  return law;
}

}  // namespace

DesignResult DesignWithSylvester(const CascadeProblem& problem, const DesignPde& pde,
                                 const std::shared_ptr<spdlog::logger>& logger) {
  SylvesterDesign design = DesignSylvester(problem, pde, logger);
  DesignResult result;
  result.law = SylvesterLaw(design, pde);
  result.warnings = design.warnings;
  DesignPromise& promise = result.promise;
  const DiscreteCascade cascade = BuildDiscreteCascade(problem.plant, pde.discrete(), problem.role);
  const Eigen::Index n = problem.plant.states();
  if (problem.role == Role::kActuator) {
    promise.Add(design.achieved_eigs_K, "sigma(E1 + (PiB1 + J1) K) (the requested controller poles)");
    promise.Add(design.split.eigenvalues2, "sigma(E2) (the plant's stable modes, kept)");
    if (design.type == DesignType::kOutput) {
      promise.Add(design.achieved_eigs_L, "sigma(E + L G) (the requested observer poles)");
      const CascadeGain l = ObserverGainOnCascade(design.L_w, n, cascade.pde_states, pde.mode_right());
      result.realization = ObserverBasedRealization(cascade, l.on_w, l.on_z, design.K_w, design.K_z, result.law);
    } else {
      result.realization = StateFeedbackRealization(design.K_w, design.K_z, result.law);
    }
    if (pde.filtered()) {
      const double slowest = design.achieved_eigs_K.size() ? -design.achieved_eigs_K.real().maxCoeff() : 0.0;
      if (pde.filter_pole() < slowest) {
        logger->warn("the input filter pole -{:g} lies right of the placed controller poles (slowest -{:g})",
                     pde.filter_pole(), slowest);
        result.warnings.push_back(fmt::format(
            "the input filter pole -{:g} lies right of the placed controller poles (slowest -{:g}): the loop "
            "decays no faster than e^(-{:g} t); raise design.input_filter", pde.filter_pole(), slowest,
            pde.filter_pole()));
      }
      for (int j = 0; j < pde.inputs(); ++j) {
        promise.targets.push_back({Complex(-pde.filter_pole(), 0.0), "the Remark 3.8 input filter pole -p"});
      }
    }
  } else {
    promise.Add(design.achieved_eigs_L, "sigma(E1 + L (C1Pi + J1)) (the requested observer poles)");
    promise.Add(design.split.eigenvalues2, "sigma(E2) (the plant's stable modes, kept)");
    CascadeGain l = ObserverGainOnCascade(design.L_w, n, cascade.pde_states, pde.mode_right());
    l.on_z += design.Pi2L;
    result.realization = CascadeObserverRealization(cascade, l.on_w, l.on_z, result.law);
  }
  const std::string resolve =
      "the grid does not resolve the PDE near sigma(E1): raise pde.resolution (or check the plugin's "
      "Discretize() against its Transfer())";
  if (problem.role == Role::kActuator) {
    promise.agreements.push_back({"PiB1 (exact, from G) and Pi_h B_h (discrete)", design.PiB, design.PiB_h, resolve});
  } else {
    promise.agreements.push_back({"C1Pi (exact, from G) and C_h Pi_h (discrete)", design.CPi, design.PiB_h, resolve});
  }
  promise.pde_what = pde.filtered() ? "the discretised PDE's stable part with the input filter"
                                    : "the discretised PDE's stable part";
  result.record = std::make_shared<SylvesterRecord>(std::move(design));
  return result;
}

}  // namespace pdeode::synthesis
