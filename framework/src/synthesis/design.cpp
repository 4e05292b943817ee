#include "pdeode/synthesis/design.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <limits>

#include "pdeode/core/error.h"
#include "pdeode/numerics/spectral_split.h"
#include "pdeode/synthesis/backstepping.h"
#include "pdeode/synthesis/gain.h"
#include "pdeode/synthesis/problem.h"

namespace pdeode::synthesis {

namespace {

BacksteppingLaw LawFromName(const std::string& name) {
  if (name == "transport") return BacksteppingLaw::kTransport;
  if (name == "heat") return BacksteppingLaw::kHeat;
  if (name == "heat_neumann") return BacksteppingLaw::kHeatNeumannInterconnection;
  if (name == "string") return BacksteppingLaw::kString;
  return BacksteppingLaw::kAuto;
}

/// The Sylvester law's name, as the realization and the comparison table show it.
std::string SylvesterLaw(const SylvesterDesign& design, const DesignPde& pde) {
  std::string law = design.role == Role::kSensor      ? "Theorem 4.2 observer"
                    : design.type == DesignType::kOutput ? "Theorem 3.4 output feedback"
                                                         : "Theorem 3.2 state feedback";
  if (pde.filtered()) law += " with the Remark 3.5 input filter";
  if (!pde.moved_modes().empty()) law += fmt::format(" ({} PDE mode(s) moved into the ODE)", pde.moved_modes().size());
  return law;
}

void AddTargets(const Eigen::VectorXcd& values, const std::string& what, DesignPromise* promise) {
  for (Eigen::Index i = 0; i < values.size(); ++i) promise->targets.push_back({values(i), what});
}

/// The realization of a design record on the nominal discrete cascade. The moved modes' rows of
/// an observer gain L (augmented coordinates [w; ζ]) act on the PDE copy along V (ζ = Uᵀ z_h).
DesignResult Realize(SylvesterDesign record, const DesignPde& pde, const PlantMatrices& plant, Role role) {
  DesignResult result;
  const DiscreteCascade cascade = BuildDiscreteCascade(plant, pde.discrete(), role);
  const Eigen::Index n = plant.states();
  const Eigen::Index big_n = cascade.pde_states;
  const Eigen::Index k = pde.mode_right().cols();
  const bool sylvester = record.method == DesignMethod::kSylvester;
  const std::string law = sylvester ? SylvesterLaw(record, pde) : record.law;
  const auto observer_gains = [&](const Eigen::MatrixXd& l_w, Eigen::MatrixXd* top, Eigen::MatrixXd* along_z) {
    *top = l_w.topRows(n);
    *along_z = Eigen::MatrixXd::Zero(big_n, l_w.cols());
    if (k > 0) *along_z = pde.mode_right() * l_w.bottomRows(k);
  };
  DesignPromise& promise = result.promise;
  if (role == Role::kActuator) {
    AddTargets(record.achieved_eigs_K,
               sylvester ? "sigma(E1 + (PiB1 + J1) K) (the requested controller poles)"
                         : "sigma(E + F K) (the backstepping target ODE)", &promise);
    if (sylvester) AddTargets(record.split.eigenvalues2, "sigma(E2) (the plant's stable modes, kept)", &promise);
    if (record.type == DesignType::kOutput) {
      AddTargets(record.achieved_eigs_L, "sigma(E + L G) (the requested observer poles)", &promise);
      Eigen::MatrixXd l_w, l_z;
      observer_gains(record.L_w, &l_w, &l_z);
      result.realization = ObserverBasedRealization(cascade, l_w, l_z, record.K_w, record.K_z, law);
    } else {
      result.realization = StateFeedbackRealization(record.K_w, record.K_z, law);
    }
    if (pde.filtered()) promise.targets.push_back({Complex(-1.0, 0.0), "the Remark 3.5 input filter pole"});
  } else {
    AddTargets(record.achieved_eigs_L,
               sylvester ? "sigma(E1 + L (C1Pi + J1)) (the requested observer poles)"
                         : "sigma(E - L G) (the backstepping target ODE)", &promise);
    if (sylvester) AddTargets(record.split.eigenvalues2, "sigma(E2) (the plant's stable modes, kept)", &promise);
    Eigen::MatrixXd l_w, l_z;
    observer_gains(record.L_w, &l_w, &l_z);
    l_z += record.Pi2L;
    result.realization = CascadeObserverRealization(cascade, l_w, l_z, law);
  }
  result.record = std::move(record);
  return result;
}

}  // namespace

DesignResult Design(const PlantSection& plant, const DesignPde& pde, const DesignSection& section,
                    Role role, const std::shared_ptr<spdlog::logger>& logger) {
  const PlantMatrices bound = BindPlant(plant, pde.inputs(), pde.outputs(), role);
  if (pde.filtered() && bound.has_J) {
    throw DesignError("plant.J with a non-admissible (filtered) PDE input is not supported: the "
                      "Remark 3.5 filter state, not the law's output, is the PDE's input");
  }
  if (section.method == DesignMethod::kBackstepping) {
    SylvesterDesign record = DesignBacksteppingFor(plant, pde, section, role, logger);
    const double pde_abscissa = record.backstepping_pde_abscissa;
    DesignResult result = Realize(std::move(record), pde, bound, role);
    result.promise.pde_abscissa = pde_abscissa;
    result.promise.pde_what = "the backstepping target PDE";
    return result;
  }
  DesignResult result = Realize(DesignSylvester(plant, pde, section, role, logger), pde, bound, role);
  result.promise.pde_what = pde.filtered() ? "the discretised PDE's stable part with the input filter"
                                           : "the discretised PDE's stable part";
  return result;
}

SylvesterDesign DesignBacksteppingFor(const PlantSection& plant_section, const DesignPde& pde,
                                      const DesignSection& section, Role role,
                                      const std::shared_ptr<spdlog::logger>& logger) {
  const auto start = std::chrono::steady_clock::now();
  const bool actuator = role == Role::kActuator;
  if (pde.filtered()) {
    throw DesignError("backstepping: the PDE was prepared with the Remark 3.5 input filter, which "
                      "belongs to the Sylvester design; build DesignPde for the backstepping method");
  }
  RefuseUnstableModes(pde.model());
  const PlantMatrices bound = BindPlant(plant_section, pde.inputs(), pde.outputs(), role);
  AugmentedPlant augmented = AugmentPlant(bound, pde, role);
  const Eigen::MatrixXd& e = bound.E;
  const Eigen::Index n = e.rows();
  if (bound.has_J) {
    throw DesignError(actuator ? "backstepping covers w' = E w + F C z with the control entering "
                                 "the PDE only; plant.J must be zero"
                               : "backstepping measures the PDE output only; plant.J (y = C z + J w) "
                                 "must be zero");
  }
  if (actuator && section.type == DesignType::kOutput && !(pde.info().stable_part_abscissa < 0)) {
    // The separation principle: the PDE copy's error evolves by the PDE itself.
    throw DesignError(fmt::format(
        "backstepping output feedback needs an exponentially stable PDE: the controller's copy of "
        "it runs open loop (its error obeys the PDE), and the PDE ({}) has spectral abscissa {:g}; "
        "use state feedback (design.type: state) or a damped PDE",
        pde.info().description, pde.info().stable_part_abscissa));
  }
  BacksteppingOptions options;
  options.law = LawFromName(section.backstepping.law);
  options.string_damping = section.backstepping.string_damping;

  SylvesterDesign design;
  const numerics::SpectralSplit split = numerics::SplitSpectrum(e);
  const Eigen::Index n1 = split.n1;
  const Eigen::MatrixXd t1 = split.t_inv.topRows(n1);
  std::string method_k, method_l;
  double condition_k = 0, condition_l = 0;
  Eigen::MatrixXd k1, l1, gain;
  if (actuator) {
    const Eigen::MatrixXd f1 = (split.t_inv * bound.F).topRows(n1);
    k1 = n1 > 0 ? ChooseGain(section.controller, split.e1, f1, false, &method_k, &condition_k)
                : Eigen::MatrixXd::Zero(bound.F.cols(), 0);
    gain = k1 * t1;
  } else {
    const Eigen::MatrixXd g1 = (bound.G * split.t).leftCols(n1);
    l1 = ChooseGain(section.observer, split.e1, g1, true, &method_l, &condition_l);
    gain = -(split.t.leftCols(n1) * l1);  // bs.md sign: E − L_bs G Hurwitz
  }
  const BacksteppingDesign bs =
      DesignBackstepping(pde.model(), pde.discrete(), e, bound.F,
                         actuator ? Eigen::MatrixXd() : bound.G, role, gain, options);
  FillSylvesterDesign(bs, &design);
  design.backstepping_pde_abscissa = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < bs.target_pde_eigenvalues.size(); ++i) {
    design.backstepping_pde_abscissa = std::max(design.backstepping_pde_abscissa, bs.target_pde_eigenvalues(i).real());
  }
  if (bs.target_pde_eigenvalues.size() == 0) design.backstepping_pde_abscissa = std::numeric_limits<double>::quiet_NaN();
  design.type = section.type;
  design.plant = std::move(augmented);
  design.split = split;
  design.resolution = pde.resolution();
  if (actuator) {
    design.K = k1;
    design.gain_method_K = method_k;
    design.condition_K = condition_k;
    if (section.type == DesignType::kOutput) {
      const Eigen::MatrixXd g1 = (design.plant.G * split.t).leftCols(n1);
      design.L = ChooseGain(section.observer, split.e1, g1, true, &design.gain_method_L,
                            &design.condition_L);
      design.L_w = split.t.leftCols(n1) * design.L;
      design.achieved_eigs_L = Eigenvalues(design.plant.E + design.L_w * design.plant.G);
      DemandHurwitz(design.achieved_eigs_L, "E + L G");
      design.gain_method_L += " (observer of the separation principle)";
    }
  } else {
    design.L = l1;
    design.gain_method_L = method_l;
    design.condition_L = condition_l;
  }
  design.design_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  logger->info("backstepping design: {} (D = {:.6g}, n = {}, n1 = {})", bs.law_name, bs.D, n, n1);
  return design;
}

}  // namespace pdeode::synthesis
