#include "pdeode/synthesis/backstepping_method.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "pdeode/core/error.h"
#include "pdeode/numerics/spectral_split.h"
#include "pdeode/synthesis/backstepping.h"
#include "pdeode/synthesis/gain.h"

namespace pdeode::synthesis {

namespace {

constexpr int kDigits = 7;

/// The backstepping method's record: the law, and the finite-dimensional gains chosen for it.
struct BacksteppingRecordData {
  BacksteppingDesign law;
  Role role{Role::kActuator};
  Eigen::MatrixXd E;                  ///< the plant's E
  numerics::SpectralSplit split;      ///< T⁻¹ E T = diag(E1, E2)
  Eigen::MatrixXd K;                  ///< K1 on w1 (actuator)
  Eigen::MatrixXd L;                  ///< L1 (sensor, or the output-feedback observer)
  Eigen::MatrixXd L_w;                ///< the observer's ODE gain on w (host sign)
  Eigen::VectorXcd achieved_eigs_K;   ///< σ(E + F K)
  Eigen::VectorXcd achieved_eigs_L;   ///< σ(E − L_bs G) (sensor) or σ(E + L G) (output feedback)
  std::string gain_method_K, gain_method_L;
  Eigen::MatrixXd X_K, X_L;           ///< the CARE solutions of LQR gains (empty otherwise)
};

class BacksteppingRecord final : public DesignRecord {
 public:
  explicit BacksteppingRecord(BacksteppingRecordData data) : d_(std::move(data)) {}

  std::string Summary() const override {
    std::string text;
    text += fmt::format("  sigma(E1)          {}\n", FormatList(d_.split.eigenvalues1, kDigits));
    text += fmt::format("  normalized length D = {:.9g}\n", d_.law.D);
    if (d_.role == Role::kActuator) {
      text += fmt::format("  K on w1 ({})   {}\n", d_.gain_method_K, FormatMatrix(d_.K, kDigits));
      text += fmt::format("  sigma(E + F K)     {}\n", FormatList(d_.achieved_eigs_K, kDigits));
      text += fmt::format("  law: u = K_w w + K_z z, K_w = {}, |K_z| = {:.6g} (N = {})\n",
                          FormatMatrix(d_.law.K_w, kDigits), d_.law.K_z.norm(), d_.law.K_z.cols());
      if (d_.L_w.size() > 0) {
        text += fmt::format("  L ({})   {}\n", d_.gain_method_L, FormatMatrix(d_.L_w.transpose(), kDigits));
        text += fmt::format("  sigma(E + L G)  {}\n", FormatList(d_.achieved_eigs_L, kDigits));
      }
    } else {
      text += fmt::format("  L on w1 ({})   {}\n", d_.gain_method_L, FormatMatrix(d_.L.transpose(), kDigits));
      text += fmt::format("  sigma(E - L_bs G)  {}   (L_bs = -T [L; 0])\n", FormatList(d_.achieved_eigs_L, kDigits));
      text += fmt::format("  injection: ODE {} , |PDE| = {:.6g}\n", FormatMatrix(d_.law.L_w.transpose(), kDigits),
                          d_.law.Pi2L.norm());
    }
    for (const auto& note : d_.law.notes) text += "  note: " + note + "\n";
    return text;
  }

  void Store(RecordSink& sink) const override {
    sink.Matrix("E", d_.E);
    sink.Matrix("T", d_.split.t);
    sink.Matrix("E1", d_.split.e1);
    sink.Eigenvalues("eig_E1", d_.split.eigenvalues1);
    if (d_.role == Role::kActuator) {
      sink.Matrix("K_w", d_.law.K_w);
      sink.Matrix("K_z", d_.law.K_z);
    } else {
      sink.Matrix("Pi2L", d_.law.Pi2L);
    }
    StoreGains(sink, d_.K, d_.L, d_.L_w, d_.achieved_eigs_K, d_.achieved_eigs_L);
    sink.Eigenvalues("target_pde_eigenvalues", d_.law.target_pde_eigenvalues);
    sink.Real("normalized_length", d_.law.D);
    if (d_.law.law == BacksteppingLaw::kString) sink.Real("string_damping", d_.law.string_damping);
    sink.Text("gain_method_K", d_.gain_method_K);
    sink.Text("gain_method_L", d_.gain_method_L);
    if (d_.X_K.size() > 0) sink.Matrix("X_K", d_.X_K);
    if (d_.X_L.size() > 0) sink.Matrix("X_L", d_.X_L);
    std::string notes;
    for (const auto& note : d_.law.notes) notes += (notes.empty() ? "" : "\n") + note;
    sink.Text("notes", notes);
  }

 private:
  BacksteppingRecordData d_;
};

BacksteppingLaw LawFromName(const std::string& name) {
  if (name == "transport") return BacksteppingLaw::kTransport;
  if (name == "heat") return BacksteppingLaw::kHeat;
  if (name == "heat_neumann") return BacksteppingLaw::kHeatNeumannInterconnection;
  if (name == "string") return BacksteppingLaw::kString;
  return BacksteppingLaw::kAuto;
}

/// Refuses what no law covers before any kernel is computed.
void RefuseUncovered(const CascadeProblem& problem, const DesignPde& pde) {
  const bool actuator = problem.role == Role::kActuator;
  if (pde.filtered()) {
    throw DesignError("backstepping: the PDE was prepared with the Remark 3.8 input filter, which "
                      "belongs to the Sylvester design; build DesignPde with the backstepping "
                      "method's requirements");
  }
  RefuseUnstableModes(pde.model());
  if (problem.plant.has_J) {
    throw DesignError(actuator ? "backstepping covers w' = E w + F C z with the control entering "
                                 "the PDE only; plant.J must be zero"
                               : "backstepping measures the PDE output only; plant.J (y = C z + J w) "
                                 "must be zero");
  }
  if (actuator && problem.design.type == DesignType::kOutput && !(pde.info().stable_part_abscissa < 0)) {
    // The separation principle: the PDE copy's error evolves by the PDE itself.
    throw DesignError(fmt::format(
        "backstepping output feedback needs an exponentially stable PDE: the controller's copy of "
        "it runs open loop (its error obeys the PDE), and the PDE ({}) has spectral abscissa {:g}; "
        "use state feedback (design.type: state) or a damped PDE",
        pde.info().description, pde.info().stable_part_abscissa));
  }
}

/// The largest real part of the target PDE's eigenvalues (NaN when the law gives none).
double TargetPdeAbscissa(const BacksteppingDesign& law) {
  if (law.target_pde_eigenvalues.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  double abscissa = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < law.target_pde_eigenvalues.size(); ++i) {
    abscissa = std::max(abscissa, law.target_pde_eigenvalues(i).real());
  }
  return abscissa;
}

}  // namespace

DesignResult DesignWithBackstepping(const CascadeProblem& problem, const DesignPde& pde,
                                    const std::shared_ptr<spdlog::logger>& logger) {
  RefuseUncovered(problem, pde);
  const DesignSection& section = problem.design;
  const PlantMatrices& plant = problem.plant;
  const bool actuator = problem.role == Role::kActuator;
  BacksteppingOptions options;
  options.law = LawFromName(section.backstepping.law);
  options.string_damping = section.backstepping.string_damping;

  BacksteppingRecordData data;
  data.role = problem.role;
  data.E = plant.E;
  data.split = numerics::SplitSpectrum(plant.E);
  const Eigen::Index n1 = data.split.n1;
  const Eigen::MatrixXd t_left = data.split.t.leftCols(n1);
  double condition = 0;
  Eigen::MatrixXd gain;
  if (actuator) {
    const Eigen::MatrixXd f1 = (data.split.t_inv * plant.F).topRows(n1);
    data.K = n1 > 0 ? ChooseGain(section.controller, data.split.e1, f1, false, &data.gain_method_K, &condition,
                                 &data.X_K)
                    : Eigen::MatrixXd::Zero(plant.F.cols(), 0);
    gain = data.K * data.split.t_inv.topRows(n1);
  } else {
    const Eigen::MatrixXd g1 = (plant.G * data.split.t).leftCols(n1);
    data.L = ChooseGain(section.observer, data.split.e1, g1, true, &data.gain_method_L, &condition, &data.X_L);
    gain = -(t_left * data.L);  // the laws' sign: E − L_bs G Hurwitz
  }
  data.law = DesignBackstepping(pde.model(), pde.discrete(), plant.E, plant.F,
                                actuator ? Eigen::MatrixXd() : plant.G, problem.role, gain, options);
  DesignResult result;
  result.law = data.law.law_name;
  const DiscreteCascade cascade = BuildDiscreteCascade(plant, pde.discrete(), problem.role);
  const Eigen::Index n = plant.states();
  if (actuator) {
    data.achieved_eigs_K = data.law.target_eigenvalues;
    result.promise.Add(data.achieved_eigs_K, "sigma(E + F K) (the backstepping target ODE)");
    if (section.type == DesignType::kOutput) {
      const Eigen::MatrixXd g1 = (plant.G * data.split.t).leftCols(n1);
      data.L = ChooseGain(section.observer, data.split.e1, g1, true, &data.gain_method_L, &condition, &data.X_L);
      data.L_w = t_left * data.L;
      data.achieved_eigs_L = Eigenvalues(plant.E + data.L_w * plant.G);
      DemandHurwitz(data.achieved_eigs_L, "E + L G");
      data.gain_method_L += " (observer of the separation principle)";
      result.promise.Add(data.achieved_eigs_L, "sigma(E + L G) (the requested observer poles)");
      const CascadeGain l = ObserverGainOnCascade(data.L_w, n, cascade.pde_states, pde.mode_right());
      result.realization = ObserverBasedRealization(cascade, l.on_w, l.on_z, data.law.K_w, data.law.K_z, result.law);
    } else {
      result.realization = StateFeedbackRealization(data.law.K_w, data.law.K_z, result.law);
    }
  } else {
    data.L_w = data.law.L_w;
    data.achieved_eigs_L = data.law.target_eigenvalues;
    result.promise.Add(data.achieved_eigs_L, "sigma(E - L G) (the backstepping target ODE)");
    CascadeGain l = ObserverGainOnCascade(data.law.L_w, n, cascade.pde_states, pde.mode_right());
    l.on_z += data.law.Pi2L;
    result.realization = CascadeObserverRealization(cascade, l.on_w, l.on_z, result.law);
  }
  result.promise.pde_abscissa = TargetPdeAbscissa(data.law);
  result.promise.pde_what = "the backstepping target PDE";
  logger->info("backstepping design: {} (D = {:.6g}, n = {}, n1 = {})", data.law.law_name, data.law.D, n, n1);
  result.record = std::make_shared<BacksteppingRecord>(std::move(data));
  return result;
}

}  // namespace pdeode::synthesis
