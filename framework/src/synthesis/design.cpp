#include "pdeode/synthesis/design.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "pdeode/core/error.h"
#include "pdeode/numerics/spectral_split.h"
#include "pdeode/synthesis/backstepping.h"
#include "pdeode/synthesis/gain.h"

namespace pdeode::synthesis {

namespace {

BacksteppingLaw LawFromName(const std::string& name) {
  if (name == "transport") return BacksteppingLaw::kTransport;
  if (name == "heat") return BacksteppingLaw::kHeat;
  if (name == "heat_neumann") return BacksteppingLaw::kHeatNeumannInterconnection;
  if (name == "string") return BacksteppingLaw::kString;
  return BacksteppingLaw::kAuto;
}

}  // namespace

SylvesterDesign Design(const PlantSection& plant, const DesignPde& pde, const DesignSection& section,
                       Role role, const std::shared_ptr<spdlog::logger>& logger) {
  if (section.method == DesignMethod::kBackstepping) {
    return DesignBacksteppingFor(plant, pde, section, role, logger);
  }
  return DesignSylvester(plant, pde, section, role, logger);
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
  AugmentedPlant augmented = AugmentPlant(plant_section, pde, role);
  const Eigen::MatrixXd& e = plant_section.E.value;
  const Eigen::Index n = e.rows();
  if (plant_section.J.node && !plant_section.J.value.isZero()) {
    plant_section.J.Fail(*plant_section.node,
                         actuator ? "backstepping (bs.md) covers w' = E w + F C z with the control "
                                    "entering the PDE only; plant.J must be zero"
                                  : "backstepping (bs.md) measures the PDE output only; plant.J "
                                    "(y = C z + J w) must be zero");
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
    const Eigen::MatrixXd f1 = (split.t_inv * plant_section.F.value).topRows(n1);
    k1 = n1 > 0 ? ChooseGain(section.controller, split.e1, f1, false, &method_k, &condition_k)
                : Eigen::MatrixXd::Zero(plant_section.F.value.cols(), 0);
    gain = k1 * t1;
  } else {
    const Eigen::MatrixXd g1 = (plant_section.G.value * split.t).leftCols(n1);
    l1 = ChooseGain(section.observer, split.e1, g1, true, &method_l, &condition_l);
    gain = -(split.t.leftCols(n1) * l1);  // bs.md sign: E − L_bs G Hurwitz
  }
  const BacksteppingDesign bs =
      DesignBackstepping(pde.model(), pde.discrete(), e, plant_section.F.value,
                         actuator ? Eigen::MatrixXd() : plant_section.G.value, role, gain, options);
  FillSylvesterDesign(bs, &design);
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
