#include "pdeode/simulation/run.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <system_error>
#include <thread>
#include <vector>

#include "pdeode/analysis/regulation_check.h"
#include "pdeode/analysis/verification.h"
#include "pdeode/core/error.h"
#include "pdeode/core/expression.h"
#include "pdeode/core/memory.h"
#include "pdeode/simulation/closed_loop.h"
#include "pdeode/simulation/made_for.h"
#include "pdeode/simulation/regulation_loop.h"
#include "pdeode/storage/stored_design.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/storage/xdmf.h"
#include "pdeode/synthesis/design.h"

namespace pdeode::simulation {

namespace {

using Clock = std::chrono::steady_clock;

/// Peak memory per grid node of a design and run (Example 5.1 at N = 10⁵: 441 MB for 10⁵ states,
/// doubled for plugins with two states per node).
constexpr double kBytesPerNode = 9e3;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

/// The exogenous signals q(t) as expressions in t, each at its entry of q; missing entries are zero.
struct Signals {
  std::vector<std::pair<Eigen::Index, Expression>> expressions;
  Eigen::Index size{0};
  void Evaluate(double t, Eigen::VectorXd& d) const {
    d.setZero(size);
    for (const auto& [entry, expression] : expressions) d(entry) = expression(t);
  }
};

/// Adds `texts` as the entries [offset, offset + count) of `signals`.
void ReadSignals(const std::vector<std::string>& texts, Eigen::Index count, Eigen::Index offset, const std::string& key,
                 const InputLocation& at, Signals* signals) {
  if (static_cast<Eigen::Index>(texts.size()) > count) {
    at.Fail(fmt::format("has {} expressions, but there are only {} signals here", texts.size(), count));
  }
  for (std::size_t i = 0; i < texts.size(); ++i) {
    signals->expressions.emplace_back(offset + static_cast<Eigen::Index>(i),
                                      Expression(texts[i], "t", fmt::format("{}[{}]", key, i)));
  }
}

/// The loop's exogenous vector: the actuator's disturbance on u (or the sensor plant's input),
/// and with regulation the references and plant disturbances after it (simulation/regulation_loop.h).
Signals ScenarioSignals(const Scenario& scenario, const ClosedLoop& loop) {
  Signals signals;
  signals.size = loop.B_ex.cols();
  const bool actuator = scenario.pde.role == Role::kActuator;
  const Eigen::Index inputs = loop.regulation ? loop.regulation->input_disturbances : loop.B_ex.cols();
  if (actuator) {
    ReadSignals(scenario.simulation.disturbance, inputs, 0, "simulation.disturbance", scenario.simulation.disturbance_at,
                &signals);
  } else {
    ReadSignals(scenario.simulation.input, inputs, 0, "simulation.input", scenario.simulation.input_at, &signals);
  }
  if (loop.regulation) {
    const auto& regulation = *loop.regulation;
    const auto& section = scenario.regulation;
    ReadSignals(section.reference, regulation.references, regulation.reference_offset(), "regulation.reference",
                section.reference_at, &signals);
    ReadSignals(section.disturbance, regulation.disturbances, regulation.disturbance_offset(),
                "regulation.disturbance", section.disturbance_at, &signals);
    ReadSignals(section.pde_disturbance, regulation.pde_disturbances, regulation.pde_disturbance_offset(),
                "regulation.pde_disturbance.signals", section.pde_disturbance_at, &signals);
  }
  return signals;
}

/// The discrete PDE as simulated (the designed-for model, or the perturbed one) with the driven
/// inputs in B, and B_h's undriven columns (regulation.pde_disturbance) in `undriven`.
DiscreteSystem SimulatedSystem(const Scenario& scenario, const PreparedDesign& prepared, PluginRegistry& registry,
                               PdeModelPtr* perturbed_model, SparseMatrix* undriven) {
  const synthesis::DesignPde& pde = *prepared.pde;
  const int resolution = scenario.pde.resolution > 0 ? scenario.pde.resolution : pde.info().default_resolution;
  DiscreteSystem system;
  if (!scenario.perturb.parameters.empty()) {
    auto parameters = scenario.pde.parameters;
    for (const auto& [key, value] : scenario.perturb.parameters) parameters[key] = value;
    *perturbed_model = registry.CreateModel(scenario.pde.plugin, parameters, "perturb.parameters");
    system = (*perturbed_model)->Discretize(resolution);
  } else {
    system = (prepared.inputs ? *prepared.plugin_model : *prepared.model).Discretize(resolution);
  }
  if (prepared.inputs) {
    *undriven = prepared.inputs->Undriven(system.B);
    system = prepared.inputs->Restrict(std::move(system));
  }
  if (scenario.perturb.generator_scale != 0.0) {
    // Theorem 3.4's perturbation A + δA: the PDE generator scaled, B and C kept.
    system.A *= 1.0 + scenario.perturb.generator_scale;
  }
  return pde.filtered() ? synthesis::WithInputFilter(system, pde.filter_pole()) : system;
}

/// With regulation.pde_disturbance, the plugin's model seen through the inputs the controller
/// drives.
void RestrictToDrivenInputs(const Scenario& scenario, PreparedDesign* prepared) {
  const auto& section = scenario.regulation;
  if (section.pde_disturbance_inputs.empty()) return;
  const ModelInfo info = prepared->model->Info();
  const std::string key = section.pde_disturbance_inputs_at.where;
  InputSplit split = InputSplit::Of(static_cast<Eigen::Index>(info.input_names.size()), section.pde_disturbance_inputs,
                                    key.empty() ? "regulation.pde_disturbance.inputs" : key);
  const std::shared_ptr<const PdeModel> plugin_model(std::move(prepared->model));
  prepared->plugin_model = plugin_model.get();
  prepared->model = PdeModelPtr(new DrivenInputs(plugin_model, split), LibraryHoldingDeleter{});
  prepared->inputs = std::move(split);
}

}  // namespace

Method ChooseMethod(const Scenario& scenario, StiffnessClass stiffness) {
  switch (scenario.simulation.integrator) {
    case SimulationSection::Integrator::kBdf: return Method::kBdf;
    case SimulationSection::Integrator::kAdams: return Method::kAdams;
    case SimulationSection::Integrator::kErk: return Method::kErk;
    case SimulationSection::Integrator::kRk4: return Method::kRk4;
    case SimulationSection::Integrator::kCharacteristic: return Method::kCharacteristic;
    case SimulationSection::Integrator::kAuto: break;
  }
  return stiffness == StiffnessClass::kParabolic ? Method::kBdf : Method::kRk4;
}

PreparedDesign PrepareDesign(const Scenario& scenario, PluginRegistry& registry,
                             const std::shared_ptr<spdlog::logger>& logger, const std::filesystem::path& stored_design,
                             Verify verify) {
  registry.LoadPluginPaths(scenario.pde.plugin_path);
  // The method is looked up first: a misspelt name is refused before any work is done.
  const synthesis::DesignMethodEntry& method = synthesis::FindDesignMethod(scenario.design.method);
  if (!scenario.plant.given && scenario.design.method.name == "backstepping") {
    // A design the method does not cover (pdeode compare lists it as refused and goes on).
    throw DesignError("design.method: backstepping compensates a PDE in front of an ODE plant, and this scenario "
                      "has none (a PDE alone, regulated through its internal model): use design.method: sylvester");
  }
  PreparedDesign prepared;
  const auto design_start = Clock::now();
  prepared.model = registry.CreateModel(scenario.pde.plugin, scenario.pde.parameters, "pde.parameters");
  RestrictToDrivenInputs(scenario, &prepared);
  const int resolution = scenario.pde.resolution > 0 ? scenario.pde.resolution : prepared.model->Info().default_resolution;
  RefuseBeyondMemory(kBytesPerNode * resolution, fmt::format("pde.resolution = {}", resolution),
                     "measured: 4.4 kB per discrete state for the design, its verification and the run, "
                     "up to two states per grid node");
  prepared.pde = std::make_unique<synthesis::DesignPde>(*prepared.model, scenario.pde.role,
                                                        scenario.pde.resolution, method.needs,
                                                        scenario.design.input_filter);
  prepared.problem = synthesis::BindProblem(scenario.plant, scenario.design, prepared.pde->inputs(),
                                            prepared.pde->outputs(), scenario.pde.role, scenario.regulation);
  const synthesis::DesignMadeFor made_for = DesignMadeForScenario(scenario, registry, resolution);
  if (!stored_design.empty()) {
    if (scenario.simulation.loop == SimulationSection::Loop::kOpen) {
      throw InputError(fmt::format("--design {}: simulation.loop is 'open': there is no loop for the design to drive",
                                   stored_design.string()));
    }
    // A stored realization is at most a copy of the cascade and a filter: a margin of 4.
    const auto cascade_states = static_cast<std::int64_t>(prepared.pde->discrete().A.rows() + scenario.plant.E.value.rows());
    prepared.design = stored_design::Read(stored_design, made_for, 4 * cascade_states + 64);
    logger->info("design read from {} ({}, made {:.3f} s)", stored_design.string(), prepared.design->law,
                 prepared.design->design_seconds);
  } else if (scenario.simulation.loop != SimulationSection::Loop::kOpen) {
    prepared.design = synthesis::Design(prepared.problem, *prepared.pde, logger);
    prepared.design->made_for = made_for;
  }
  // Design time = model, discretisation and synthesis: what a method costs before the first step.
  prepared.design_seconds = Seconds(design_start);
  if (prepared.design) {
    if (stored_design.empty()) prepared.design->design_seconds = prepared.design_seconds;
    // The design checked on the loop it drives: the nominal cascade closed by its realization.
    const auto cascade =
        synthesis::BuildDiscreteCascade(prepared.problem.plant, prepared.pde->discrete(), scenario.pde.role);
    ClosedLoop nominal =
        AssembleClosedLoop(cascade, &prepared.design->realization, Eigen::VectorXd::Zero(cascade.states()));
    if (prepared.problem.regulation) {
      SparseMatrix undriven;
      if (prepared.inputs) {
        const DiscreteSystem full = prepared.plugin_model->Discretize(prepared.pde->resolution());
        if (prepared.inputs->Undriven(full.D).nonZeros() > 0) {
          scenario.regulation.pde_disturbance_inputs_at.Fail(
              "a listed input reaches the PDE's output directly (D != 0); pdeode adds only inputs without "
              "feedthrough to the loop as disturbances");
        }
        undriven = prepared.inputs->Undriven(full.B);
      }
      nominal = WithRegulation(std::move(nominal), *prepared.problem.regulation, prepared.pde->discrete().C, undriven);
    }
    // The thread owns what it reads, but for the PDE, which sits behind a unique_ptr and so
    // keeps its address when `prepared` is moved.
    auto loop = std::make_shared<const ClosedLoop>(std::move(nominal));
    auto promise = std::make_shared<const synthesis::DesignPromise>(prepared.design->promise);
    const synthesis::DesignPde* pde = prepared.pde.get();
    // Only where the loop's spectrum is computed by Arnoldi (past the dense limit): a dense
    // verification is short, already runs its two spectra on two threads, and LAPACK's own
    // threads (which wait spinning) would take the simulation's core.
    if (verify == Verify::kAlongside && analysis::DecisiveSize(*loop) > analysis::VerificationOptions{}.dense_limit) {
      try {
        prepared.verifying =
            std::async(std::launch::async, [loop, promise, pde] { return analysis::VerifyLoop(*loop, *promise, *pde); });
        return prepared;
      } catch (const std::system_error&) {  // no thread to be had: verify here
      }
    }
    prepared.verification = analysis::VerifyLoop(*loop, *promise, *pde);
  }
  return prepared;
}

void AwaitVerification(PreparedDesign& prepared) {
  if (prepared.verifying.valid()) prepared.verification = prepared.verifying.get();
}

void ReportVerification(const PreparedDesign& prepared, bool strict, const std::shared_ptr<spdlog::logger>& logger) {
  if (!prepared.verification) return;
  const auto& verification = *prepared.verification;
  if (verification.ok()) {
    logger->info("verification {}", verification.Summary());
    return;
  }
  std::string findings;
  for (const auto& finding : verification.findings) {
    logger->warn("verification: {}", finding);
    findings += (findings.empty() ? "" : "; ") + finding;
  }
  if (strict) {
    throw DesignError(fmt::format("verification (--strict): the closed loop misses what the design "
                                  "promised: {}", findings));
  }
}

ClosedLoop AssembleScenarioLoop(const Scenario& scenario, const PreparedDesign& prepared,
                                PluginRegistry& registry, DiscreteSystem* simulated) {
  PdeModelPtr perturbed_model;
  SparseMatrix undriven;
  DiscreteSystem system = SimulatedSystem(scenario, prepared, registry, &perturbed_model, &undriven);
  if (prepared.design && system.A.rows() != prepared.pde->discrete().A.rows()) {
    throw InputError(fmt::format(
        "perturb: the simulated PDE has {} discrete states, the designed-for one {}; a "
        "perturbation must keep the grid (change coefficients, not the resolution)",
        system.A.rows(), prepared.pde->discrete().A.rows()));
  }
  const synthesis::DiscreteCascade cascade =
      synthesis::BuildDiscreteCascade(prepared.problem.plant, system, scenario.pde.role);
  Eigen::VectorXd x0(cascade.states());
  x0.head(cascade.plant_states) = prepared.problem.plant.initial_state;
  x0.tail(cascade.pde_states) =
      InitialPdeState(system, scenario.simulation.initial_profiles, "simulation.initial_profiles");
  const bool open = scenario.simulation.loop == SimulationSection::Loop::kOpen || !prepared.design;
  ClosedLoop loop = AssembleClosedLoop(cascade, open ? nullptr : &prepared.design->realization, x0);
  if (prepared.problem.regulation) {
    loop = WithRegulation(std::move(loop), *prepared.problem.regulation, system.C, undriven);
  }
  if (simulated != nullptr) *simulated = std::move(system);
  return loop;
}

namespace {

/// The indices 0, s, 2s, ... of `count` points with s = ⌈(count − 1)/(c − 1)⌉ for `spec` = c,
/// and always the last, so both ends are kept (all of them for kAllNodes or c ≥ count).
std::vector<std::int64_t> EvenlySpaced(Eigen::Index count, long long spec) {
  std::vector<std::int64_t> picked;
  if (count == 0) return picked;
  const std::int64_t last = static_cast<std::int64_t>(count) - 1;
  const std::int64_t stride =
      spec == StorageSection::kAllNodes || spec >= count ? 1 : (last + spec - 2) / (spec - 1);
  for (std::int64_t i = 0; i <= last; i += stride) picked.push_back(i);
  if (picked.back() != last) picked.push_back(last);
  return picked;
}

/// The plugin's nodes the profiles are stored at (storage.profiles.nodes): all of them, none, or
/// c evenly spaced ones (EvenlySpaced); on a plate c along each axis of its grid.
StoredNodes StoredProfileNodes(const DiscreteSystem& system, long long spec) {
  StoredNodes stored;
  if (spec == StorageSection::kNoNodes || system.node_count() == 0) return stored;
  if (system.dimension() == 1) {
    stored.index = EvenlySpaced(system.node_count(), spec);
    stored.axes = {system.nodes.col(0)(stored.index)};
    return stored;
  }
  const Eigen::Index nx = system.grid[0].size();
  const std::vector<std::int64_t> ix = EvenlySpaced(nx, spec), iy = EvenlySpaced(system.grid[1].size(), spec);
  for (const std::int64_t j : iy) {
    for (const std::int64_t i : ix) stored.index.push_back(i + nx * j);
  }
  stored.axes = {system.grid[0](ix), system.grid[1](iy)};
  return stored;
}

/// The rows `stored` of a profile map: the stored profile is this matrix times the PDE state.
SparseMatrix SelectRows(const SparseMatrix& map, const std::vector<std::int64_t>& stored) {
  SparseMatrix selection(static_cast<Eigen::Index>(stored.size()), map.rows());
  std::vector<Eigen::Triplet<double>> ones;
  ones.reserve(stored.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    ones.emplace_back(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(stored[i]), 1.0);
  }
  selection.setFromTriplets(ones.begin(), ones.end());
  return selection * map;
}

/// The plant's own states (a regulating loop's internal model η follows them in x) and its
/// measured outputs (a regulating loop's design also reads η).
Eigen::Index PlantStates(const ClosedLoop& loop) {
  return loop.regulation ? loop.regulation->plant_states : loop.plant_states;
}
Eigen::Index Measurements(const ClosedLoop& loop) {
  return loop.regulation ? loop.regulation->measurements : loop.Y.rows();
}

/// The row streams of one run file and what each output time writes into them.
class TrajectoryRecorder {
 public:
  TrajectoryRecorder(RunFileWriter& file, const ClosedLoop& loop, const DiscreteSystem& simulated,
                     const Signals& signals, bool filtered, double absolute_tolerance,
                     const StorageSection& storage, const StoredNodes& stored_nodes, Eigen::Index disturbance_columns)
      : loop_(loop), signals_(signals), metrics_(absolute_tolerance),
        regulation_metrics_(loop.regulation ? loop.regulation->frequencies : std::vector<double>{},
                            100.0 * absolute_tolerance),
        d_(loop.B_ex.cols()),
        disturbance_columns_(disturbance_columns),
        profile_every_(storage.profile_every) {
    const bool actuator = loop.role == Role::kActuator;
    const Eigen::Index n = PlantStates(loop);
    const int m = static_cast<int>(loop.U.rows());
    t_ = file.TimeAxis();
    if (n > 0) w_ = file.Trajectory("w", static_cast<int>(n), "state", "plant state w");  // none for a PDE alone
    u_ = file.Trajectory("u", m, "input", "boundary input of the PDE u");
    y_ = file.Trajectory("y", static_cast<int>(Measurements(loop)), "output", "measured output y");
    if (loop.regulation) {
      const auto& regulation = *loop.regulation;
      const int p_r = static_cast<int>(regulation.references);
      reference_ = file.Trajectory("reference", p_r, "regulated", "reference r(t)");
      regulation_error_ = file.Trajectory("regulation_error", p_r, "regulated", "regulated output less reference e = y_reg - r");
      internal_model_ = file.Trajectory("internal_model", static_cast<int>(regulation.internal_model.size),
                                        "internal_model_state", "internal model state eta' = G1 eta + G2 e");
      if (regulation.disturbances > 0) {
        plant_disturbance_ = file.Trajectory("plant_disturbance", static_cast<int>(regulation.disturbances),
                                             "disturbance", "plant disturbance d(t), entering as Bd d");
      }
      if (regulation.pde_disturbances > 0) {
        pde_disturbance_ = file.Trajectory("pde_disturbance", static_cast<int>(regulation.pde_disturbances),
                                           "undriven_input", "signal d_z(t) at the PDE inputs the controller does not drive");
      }
    }
    if (!stored_nodes.index.empty() && !simulated.profiles.empty()) {
      profile_t_ = file.ProfileAxes(stored_nodes, profile_every_);
      for (const auto& profile : simulated.profiles) {
        profile_maps_.push_back(SelectRows(profile.map, stored_nodes.index));
        profile_input_maps_.push_back(profile.input_map.size() > 0 ? SelectRows(profile.input_map, stored_nodes.index)
                                                                   : SparseMatrix());
        has_input_maps_ = has_input_maps_ || profile.input_map.size() > 0;
        profiles_.push_back(file.Profile(profile.name, stored_nodes, profile_every_));
      }
    }
    // With the Remark 3.8 filter the PDE's boundary input is the filter state x_u (the last m
    // PDE states); the law's output v is its input. /trajectory/u and the metrics report the
    // signal the PDE receives, so filtered and unfiltered designs are compared on the same signal.
    if (filtered && actuator) filter_ = file.Trajectory("filter_input", m, "input", "output v of the control law (input of the Remark 3.8 filter)");
    // simulation.disturbance, d(t) added to the control: the exogenous vector's first m entries.
    if (disturbance_columns > 0) {
      disturbance_ = file.Trajectory("disturbance", static_cast<int>(disturbance_columns), "input",
                                     "disturbance d(t) added to the control u");
    }
    if (loop.has_observer && actuator && storage.store_controller) {
      controller_ = file.Trajectory("controller", static_cast<int>(loop.controller.size), "controller_state",
                                    "state of the output-feedback controller");
    }
    if (loop.has_observer && !actuator) {
      w_hat_ = file.Trajectory("w_hat", static_cast<int>(n), "state", "observer estimate w_hat");
      error_ = file.Trajectory("error", static_cast<int>(n), "state", "estimation error w - w_hat");
    }
  }

  void Record(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    const Eigen::Index n = PlantStates(loop_);
    const auto& z = loop_.Block("z");
    const Eigen::Index inputs = loop_.U.rows();
    signals_.Evaluate(t, d_);
    t_->Append(Eigen::RowVectorXd::Constant(1, t));
    if (w_) w_->Append(x.head(n).transpose());
    const Eigen::VectorXd law = loop_.U * x + loop_.U_ex * d_;
    const Eigen::VectorXd u = filter_ ? Eigen::VectorXd(x.segment(z.offset + z.size - inputs, inputs)) : law;
    u_->Append(u.transpose());
    if (filter_) filter_->Append(law.transpose());
    if (disturbance_) disturbance_->Append(d_.head(disturbance_columns_).transpose());
    y_->Append((loop_.Y * x + loop_.Y_ex * d_).head(Measurements(loop_)).transpose());
    if (row_ % profile_every_ == 0 && profile_t_) {
      profile_t_->Append(Eigen::RowVectorXd::Constant(1, t));
      // The PDE's boundary input, for the nodes whose value it is (a Dirichlet input node): the
      // control u of an actuator; Ḡ w + H u of a sensor, u being the plant's input.
      Eigen::VectorXd pde_input = u;
      if (loop_.role == Role::kSensor && has_input_maps_) pde_input = loop_.pde_input * x + loop_.pde_input_ex * u;
      for (std::size_t i = 0; i < profiles_.size(); ++i) {
        Eigen::VectorXd values = profile_maps_[i] * x.segment(z.offset, z.size);
        if (profile_input_maps_[i].size() > 0) {
          PDEODE_DEMAND(profile_input_maps_[i].cols() == pde_input.size());
          values += profile_input_maps_[i] * pde_input;
        }
        profiles_[i]->Append(values.transpose());
      }
    }
    ++row_;
    double tracked = x.head(n).norm();
    if (controller_) controller_->Append(x.segment(loop_.controller.offset, loop_.controller.size).transpose());
    if (error_) {
      w_hat_->Append(x.segment(loop_.Block("w_hat").offset, n).transpose());
      const Eigen::VectorXd error = loop_.error_map * x;
      error_->Append(error.transpose());
      tracked = error.norm();
    }
    if (loop_.regulation) {
      const auto& regulation = *loop_.regulation;
      const Eigen::VectorXd error = regulation.error * x + regulation.error_ex * d_;
      reference_->Append(d_.segment(regulation.reference_offset(), regulation.references).transpose());
      regulation_error_->Append(error.transpose());
      internal_model_->Append(x.segment(regulation.internal_model.offset, regulation.internal_model.size).transpose());
      if (plant_disturbance_) {
        plant_disturbance_->Append(d_.segment(regulation.disturbance_offset(), regulation.disturbances).transpose());
      }
      if (pde_disturbance_) {
        pde_disturbance_->Append(
            d_.segment(regulation.pde_disturbance_offset(), regulation.pde_disturbances).transpose());
      }
      tracked = error.norm();
      regulation_metrics_.Add(t, tracked);
    }
    metrics_.Add(t, tracked, loop_.role == Role::kActuator ? u : Eigen::VectorXd());
  }

  long rows() const { return t_->rows(); }
  bool tracks_error() const { return static_cast<bool>(error_); }
  bool tracks_regulation() const { return static_cast<bool>(regulation_error_); }
  RunMetrics Metrics() const { return metrics_.Result(); }
  std::optional<RegulationMetrics> Regulation() const {
    if (!regulation_error_) return std::nullopt;
    return regulation_metrics_.Result();
  }

 private:
  const ClosedLoop& loop_;
  const Signals& signals_;
  MetricsAccumulator metrics_;
  RegulationMetricsAccumulator regulation_metrics_;
  Eigen::VectorXd d_;
  Eigen::Index disturbance_columns_;  ///< simulation.disturbance's: the first entries of d
  long long profile_every_;
  long long row_{0};
  std::unique_ptr<H5File::RowAppender> t_, w_, u_, y_, filter_, disturbance_, controller_, w_hat_, error_, profile_t_;
  std::unique_ptr<H5File::RowAppender> reference_, regulation_error_, internal_model_, plant_disturbance_,
      pde_disturbance_;
  std::vector<SparseMatrix> profile_maps_;  ///< the stored rows of each profile map
  std::vector<SparseMatrix> profile_input_maps_;  ///< and of its input map (empty: none)
  bool has_input_maps_{false};
  std::vector<std::unique_ptr<H5File::RowAppender>> profiles_;
};

/// The scenario's tolerances; for characteristic stepping (asked for, or `auto` on a hyperbolic
/// loop whose PDE blocks are transport lines) the step h/c; for RK4 the fixed step at 90 % of its
/// stability limit (capped by simulation.max_step). When ρ(A) cannot be estimated, the adaptive
/// ERK pair takes over.
IntegratorOptions IntegratorOptionsOf(const Scenario& scenario, Method method, const ClosedLoop& loop,
                                      const std::shared_ptr<spdlog::logger>& logger) {
  const numerics::SparsePlusLowRank& a = loop.A;
  IntegratorOptions options;
  options.method = method;
  options.rtol = scenario.simulation.rtol;
  options.atol = scenario.simulation.atol;
  options.max_step = scenario.simulation.max_step;
  options.t_end = scenario.simulation.t_end;
  // A hyperbolic loop left to `auto` is stepped along its characteristics when its PDE blocks are
  // transport lines (exact for the delay, O(N) a step); otherwise by RK4.
  const bool automatic = scenario.simulation.integrator == SimulationSection::Integrator::kAuto;
  if (method == Method::kCharacteristic || (automatic && method == Method::kRk4)) {
    for (const auto& block : loop.blocks) {
      if (block.name == "z" || block.name == "z_hat" || block.name == "controller_z") {
        options.lines.push_back({block.offset, block.size});
      }
    }
    std::string obstacle;  // why the loop has no lines
    std::string refusal;   // why its lines' step cannot be taken
    double step = CharacteristicStep(a, loop.B_ex, options.lines, &obstacle);
    const double per_output = step > 0.0 ? scenario.simulation.dt_output / step : 0.0;
    if (step > 0.0 && options.max_step > 0.0 && options.max_step < step) {
      refusal = fmt::format("simulation.max_step = {:.10g} is below the step along the characteristics, h/c = "
                            "{:.10g}, which is fixed", options.max_step, step);
    } else if (per_output > static_cast<double>(options.max_steps_per_output)) {
      refusal = fmt::format("its step h/c = {:.3g} means {:.3g} steps per output interval, more than the {} "
                            "allowed: lower pde.resolution or raise simulation.dt_output",
                            step, per_output, options.max_steps_per_output);
    }
    if (!refusal.empty()) step = 0.0;
    if (step > 0.0) {
      options.method = Method::kCharacteristic;
      options.fixed_step = step;
      logger->info("characteristic: step h/c = {:.6g} ({:.6g} per output), {} line(s)", step,
                   scenario.simulation.dt_output / step, options.lines.size());
      return options;
    }
    if (method == Method::kCharacteristic) {
      scenario.simulation.integrator_at.Fail(
          refusal.empty() ? fmt::format("integrator characteristic steps transport lines (uniform first-order "
                                        "upwind, pde.parameters.scheme: upwind1 for the transport plugin); this "
                                        "loop has none: {}", obstacle)
                          : fmt::format("integrator characteristic: {}", refusal));
    }
    logger->debug("characteristic stepping does not apply ({}); rk4", refusal.empty() ? obstacle : refusal);
    options.lines.clear();
  }
  if (method == Method::kRk4) {
    double rho = 0.0;
    int reductions = 0;
    const double dt = scenario.simulation.dt_output;
    options.fixed_step = StableRk4Step(a.Assembled(), dt, &rho, &reductions);
    if (options.fixed_step == 0.0) {
      logger->warn("rk4: no stable step found (the spectral radius of the closed loop could not be estimated, or "
                   "the stability probe kept failing); integrating with the adaptive explicit pair (erk) under "
                   "rtol/atol instead");
      options.method = Method::kErk;
    } else {
      const double stable = options.fixed_step;
      const bool capped = options.max_step > 0 && options.fixed_step > options.max_step;
      if (capped) options.fixed_step = dt / std::ceil(dt / options.max_step);
      const double per_output = std::round(dt / options.fixed_step);
      if (capped && per_output > static_cast<double>(options.max_steps_per_output)) {
        scenario.simulation.max_step_at.Fail(fmt::format(
            "simulation.max_step = {:.3g} sets RK4's step: {:.3g} steps per output interval, more than the {} "
            "allowed; raise it (RK4's stable step here is {:.3g})",
            options.max_step, per_output, options.max_steps_per_output, stable));
      }
      if (per_output > static_cast<double>(options.max_steps_per_output)) {
        scenario.simulation.integrator_at.Fail(fmt::format(
            "rk4 needs {:.3g} steps per output interval (step {:.3g}, |lambda|max {:.3g}), more than the {} "
            "allowed: choose integrator bdf for this loop, or lower pde.resolution",
            per_output, options.fixed_step, rho, options.max_steps_per_output));
      }
      if (reductions > 0) {
        logger->info("rk4: the stability probe cut the step {} time(s) by 0.7 below 0.9 * 2.6156 / rho (a "
                     "non-normal closed loop)", reductions);
      }
      logger->info("rk4: fixed step {:.4g} ({} per output), |h lambda|max = {:.3g} (stable up to {:.4g})",
                   options.fixed_step, static_cast<long>(per_output), options.fixed_step * rho, kRk4StableRadius);
    }
  }
  return options;
}

/// Work bounds of an integration, known before it starts (docs/promises.md, "Limits").
constexpr double kWarnIntegrationSeconds = 600.0;
constexpr double kMaxIntegrationSeconds = 24.0 * 3600.0;

/// Seconds of one product A x of the loop, measured here (the cost of a right-hand side).
double SecondsPerProduct(const numerics::SparsePlusLowRank& a) {
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(a.cols());
  Eigen::VectorXd y(a.rows());
  a.Apply(x.data(), y.data());  // warm: the first product pays for the caches and y's pages
  double fastest = std::numeric_limits<double>::infinity();
  for (int batch = 0; batch < 3; ++batch) {  // the fastest of three: what a long loop of them costs
    const auto start = Clock::now();
    int products = 0;
    do {
      a.Apply(x.data(), y.data());
      ++products;
    } while (products < 64 && Seconds(start) < 0.002);
    fastest = std::min(fastest, Seconds(start) / products);
  }
  return fastest;
}

std::string Duration(double seconds) {
  if (seconds < 120) return fmt::format("{:.0f} s", seconds);
  if (seconds < 7200) return fmt::format("{:.0f} min", seconds / 60);
  if (seconds < 172800) return fmt::format("{:.1f} h", seconds / 3600);
  return fmt::format("{:.0f} days", seconds / 86400);
}

/// The least work the integration will do: RK4 takes 4 right-hand sides a fixed step, the
/// characteristic stepper one shift a step, and any integrator at least one right-hand side per
/// simulation.max_step. Above 10 minutes of it the run says so before it starts; above a day it
/// is refused, naming what to change (a run of a day is not something to discover by waiting).
void BoundIntegrationWork(const Scenario& scenario, const IntegratorOptions& integrator, const ClosedLoop& loop,
                          const std::shared_ptr<spdlog::logger>& logger) {
  const double t_end = scenario.simulation.t_end;
  double products = 0.0;
  std::string advice;
  bool by_max_step = false;
  if (integrator.method == Method::kRk4 && integrator.fixed_step > 0) {
    products = 4.0 * t_end / integrator.fixed_step;
    // RK4's step is the stable one, or simulation.max_step's when that is smaller (within 2 of it).
    by_max_step = integrator.max_step > 0 && integrator.fixed_step >= 0.5 * integrator.max_step;
    advice = by_max_step ? "raise simulation.max_step (it sets RK4's step)"
                         : "choose simulation.integrator: bdf, or lower pde.resolution (RK4's step shrinks with the grid)";
  } else if (integrator.method == Method::kCharacteristic && integrator.fixed_step > 0) {
    products = t_end / integrator.fixed_step;
    advice = "lower pde.resolution (the step along the characteristics is h/c)";
  }
  if (integrator.max_step > 0 && t_end / integrator.max_step > products) {
    products = t_end / integrator.max_step;
    advice = "raise simulation.max_step";
    by_max_step = true;
  }
  if (products < 1e5) return;  // milliseconds whatever the loop
  const double seconds = products * SecondsPerProduct(loop.A);
  if (seconds <= kWarnIntegrationSeconds) return;
  const std::string estimate =
      fmt::format("the integration needs at least {:.3g} products with the {}-state loop, roughly {} on this machine",
                  products, loop.A.rows(), Duration(seconds));
  if (seconds > kMaxIntegrationSeconds) {
    (by_max_step ? scenario.simulation.max_step_at : scenario.simulation.integrator_at)
        .Fail(fmt::format("{} (more than the day a run may take): {}", estimate, advice));
  }
  logger->warn("{}; to shorten it, {}", estimate, advice);
}

/// Integrates to t_end, recording every output time; flushes what is compressed twice a second so
/// a killed run leaves a readable prefix (and short runs don't pay for recompressing partial
/// chunks), without waiting for the compression of the rest.
IntegratorStats Integrate(const Scenario& scenario, const ClosedLoop& loop, const Signals& signals,
                          const IntegratorOptions& integrator_options, TrajectoryRecorder& recorder,
                          RunFileWriter& file, const RunOptions& options) {
  const double t_end = scenario.simulation.t_end;
  const double dt = scenario.simulation.dt_output;
  const long steps = static_cast<long>(std::llround(t_end / dt));
  Forcing forcing;
  if (loop.B_ex.cols() > 0 && !signals.expressions.empty()) {
    forcing = [&signals](double t, Eigen::VectorXd& out) { signals.Evaluate(t, out); };
  }
  LinearOdeIntegrator integrator(loop.A, loop.B_ex, forcing, loop.x0, 0.0, integrator_options);
  recorder.Record(0.0, loop.x0);
  auto last_flush = Clock::now();
  for (long k = 1; k <= steps; ++k) {
    // The last output is t_end itself: k dt may round past it (3 * 0.1), where d(t) need not be
    // defined (sqrt(0.3 - t)).
    const double t = k == steps ? t_end : static_cast<double>(k) * dt;
    integrator.AdvanceTo(t);
    recorder.Record(t, integrator.state());
    if (Seconds(last_flush) > 0.5) {
      file.FlushCompleted();
      last_flush = Clock::now();
    }
    if (options.progress) options.progress(t, t_end);
  }
  return integrator.Stats();
}

RunMetricsRecord MetricsRecordOf(const RunResult& result, bool tracks_error, bool tracks_regulation) {
  const auto& m = result.metrics;
  RunMetricsRecord record;
  record.scalars = {{"decay_rate_spectrum", m.decay_rate_spectrum},
                    {"decay_rate_fit", m.decay_rate_fit},
                    {"fit_start", m.fit_start},
                    {"fit_end", m.fit_end},
                    {"control_energy", m.control_energy},
                    {"peak_control", m.peak_control},
                    {"time_to_1pct", m.time_to_1pct},
                    {"final_norm", m.final_norm},
                    {"initial_norm", m.initial_norm}};
  if (result.regulation) {
    const auto& regulation = *result.regulation;
    record.scalars.insert(record.scalars.end(), {{"steady_state_error", regulation.steady_state_error},
                                                 {"error_energy", regulation.error_energy},
                                                 {"peak_error", regulation.peak_error},
                                                 {"time_to_1pct_peak", regulation.time_to_1pct_peak},
                                                 {"envelope_decay_rate", regulation.envelope_decay_rate}});
    record.scalars.emplace_back("regulation_transfer", regulation.transfer);
  }
  record.tracked_signal = tracks_regulation ? "regulation_error = y_reg - r" : tracks_error ? "error = w - w_hat" : "w";
  record.counts = {{"steps", static_cast<std::int64_t>(result.stats.steps)},
                   {"rhs_evaluations", static_cast<std::int64_t>(result.stats.rhs_evaluations)},
                   {"linear_setups", static_cast<std::int64_t>(result.stats.linear_setups)}};
  record.seconds = {{"simulation_seconds", result.simulation_seconds}, {"design_seconds", result.design_seconds}};
  return record;
}

/// The values one output row stores: t, w, u, y, the stored profile values (averaged over
/// storage.profiles.every rows), and the controller's or observer's states (a bound: the filter
/// input and the estimation error are counted too).
double ValuesPerRow(const Scenario& scenario, const ClosedLoop& loop, const DiscreteSystem& simulated,
                    std::size_t stored_nodes) {
  const double controller = scenario.storage.store_controller ? static_cast<double>(loop.controller.size) : 0.0;
  double values = 1.0 + 3.0 * static_cast<double>(loop.plant_states) + 2.0 * static_cast<double>(loop.U.rows()) +
                  static_cast<double>(loop.Y.rows()) + controller;
  if (loop.regulation) {
    const auto& regulation = *loop.regulation;
    values += static_cast<double>(2 * regulation.references + regulation.internal_model.size + regulation.disturbances);
  }
  values += static_cast<double>(simulated.profiles.size() * stored_nodes) /
            static_cast<double>(scenario.storage.profile_every);
  return values;
}

/// @throws InputError at simulation.dt_output when the trajectory would exceed `limit` bytes.
void RefuseOversizedOutput(const Scenario& scenario, const ClosedLoop& loop, const DiscreteSystem& simulated,
                           std::size_t stored_nodes, double limit) {
  const double rows = std::floor(scenario.simulation.t_end / scenario.simulation.dt_output) + 1.0;
  const double per_row = ValuesPerRow(scenario, loop, simulated, stored_nodes);
  const double bytes = 8.0 * rows * per_row;
  if (bytes > limit) {
    throw InputError(fmt::format(
        "simulation.dt_output: the run would store {:.0f} output rows of {:.0f} values, {:.3g} GB before "
        "compression (limit {:.3g} GB): raise dt_output, shorten t_end, lower pde.resolution, store fewer "
        "profiles (storage.profiles.every, storage.profiles.nodes) or no controller state (storage.controller), or raise the limit (pdeode run --max-output-gb)",
        rows, per_row, bytes / 1e9, limit / 1e9));
  }
}

/// −(spectral abscissa) of the simulated loop: the verification's when the simulated plant and
/// PDE are the design's, else that of the perturbed loop, computed the same way. NaN open loop.
double SimulatedDecayRate(const Scenario& scenario, const PreparedDesign& prepared, const ClosedLoop& loop,
                          Method method) {
  if (!prepared.verification || scenario.simulation.loop == SimulationSection::Loop::kOpen) return RunMetrics::kNaN;
  // Stepping along the characteristics simulates the exact transport of the lines, not the
  // semi-discrete loop whose spectrum the verification holds (at N = 2 one decays while the
  // other grows): this figure would describe another loop.
  if (method == Method::kCharacteristic) return RunMetrics::kNaN;
  const bool perturbed = !scenario.perturb.parameters.empty() || scenario.perturb.generator_scale != 0.0;
  return perturbed ? -analysis::LoopAbscissaLike(loop, *prepared.verification)
                   : -prepared.verification->spectral_abscissa;
}

/// The largest relative |T(i ω_k)| of the simulated loop: the verification's when the simulated
/// plant and PDE are the design's, else that of the perturbed loop, computed the same way (NaN
/// when its solve fails, e.g. an eigenvalue of the perturbed loop at i ω_k).
double SimulatedRegulationTransfer(const Scenario& scenario, const PreparedDesign& prepared, const ClosedLoop& loop) {
  if (!loop.regulation || !prepared.verification || scenario.simulation.loop == SimulationSection::Loop::kOpen) {
    return RunMetrics::kNaN;
  }
  const bool perturbed = !scenario.perturb.parameters.empty() || scenario.perturb.generator_scale != 0.0;
  std::vector<analysis::RegulationTransfer> transfers = prepared.verification->regulation;
  if (perturbed) {
    try {
      transfers = analysis::RegulationTransfers(loop);
    } catch (const NumericalError&) {
      return RunMetrics::kNaN;
    }
  }
  double largest = 0.0;
  for (const auto& transfer : transfers) largest = std::max(largest, transfer.relative);
  return largest;
}

/// A loop that regulates drives e to zero; an e still at a tenth of its peak at t_end has a
/// reference or disturbance the internal model does not hold, or a horizon too short to tell.
void WarnIfNotRegulated(const RegulationMetrics& regulation, const RunMetrics& metrics,
                        const std::shared_ptr<spdlog::logger>& logger) {
  if (!(metrics.final_norm < 0.1 * regulation.peak_error) && regulation.peak_error > 0.0) {
    logger->warn("regulation: |e(t_end)| = {:.3g} is still {:.0f} % of its peak {:.3g}: is every frequency of the "
                 "reference and the disturbances listed in regulation.frequencies (a ramp or a signal of another "
                 "frequency is not rejected)? Else lengthen simulation.t_end",
                 metrics.final_norm, 100.0 * metrics.final_norm / regulation.peak_error, regulation.peak_error);
  }
}

/// The step of a fixed-step method (rk4, characteristic), 0 for the adaptive ones.
double FixedStepOf(const IntegratorOptions& integrator) {
  const bool fixed = integrator.method == Method::kRk4 || integrator.method == Method::kCharacteristic;
  return fixed ? integrator.fixed_step : 0.0;
}

std::vector<std::string> ProfileNames(const DiscreteSystem& system) {
  std::vector<std::string> names;
  for (const auto& profile : system.profiles) names.push_back(profile.name);
  return names;
}

/// The unit the plugin's schema gives its parameter `name` ("" without one).
std::string SchemaUnit(const PluginRegistry& registry, const std::string& plugin, const char* name) {
  for (const auto& listing : registry.List()) {
    if (listing.name != plugin || listing.schema == nullptr) continue;
    const ParameterSpec* spec = listing.schema->Find(name);
    return spec != nullptr ? spec->unit : std::string();
  }
  return {};
}

RunHeader HeaderOf(const Scenario& scenario, const RunOptions& options, const IntegratorOptions& integrator,
                   const PluginRegistry& registry) {
  RunHeader header = DesignFileHeader(scenario, options.overrides);
  header.integrator = ToString(integrator.method);
  header.integrator_step = FixedStepOf(integrator);
  header.compress = scenario.storage.compression == StorageSection::Compression::kDeflate;
  header.time_unit = scenario.simulation.time_unit;
  // x is measured in the unit of the domain's length (docs/writing-a-plugin.md): `length` on an
  // interval, `length_x` and `length_y` on a plate.
  const std::string& plugin = scenario.pde.plugin;
  header.x_unit = SchemaUnit(registry, plugin, "length");
  if (header.x_unit.empty()) header.x_unit = SchemaUnit(registry, plugin, "length_x");
  header.y_unit = SchemaUnit(registry, plugin, "length_y");
  return header;
}

}  // namespace

RunHeader DesignFileHeader(const Scenario& scenario, const std::vector<std::string>& overrides) {
  RunHeader header;
  header.scenario_yaml = scenario.text;
  header.scenario_file = scenario.source_name;
  header.overrides = overrides;
  header.plugin = scenario.pde.plugin;
  header.scenario_name = scenario.name;
  return header;
}

RunResult RunScenario(const Scenario& scenario, PluginRegistry& registry, const RunOptions& options,
                      const std::shared_ptr<spdlog::logger>& logger) {
  // 1. Nothing is written until every input was checked: a refused run leaves nothing behind.
  PrepareOutputPath(options.output, options.force);
  // 2. Design (or reuse the caller's) and its verification.
  //    Alongside: the verification runs on a second thread during the simulation (3.) and is
  //    collected before anything reads it.
  std::optional<PreparedDesign> own;
  const bool alongside = options.verify_alongside && !options.strict && options.prepared == nullptr &&
                         std::thread::hardware_concurrency() > 1;
  if (options.prepared == nullptr) {
    own = PrepareDesign(scenario, registry, logger, options.stored_design, alongside ? Verify::kAlongside : Verify::kNow);
    ReportVerification(*own, options.strict, logger);
  }
  const PreparedDesign& prepared = options.prepared != nullptr ? *options.prepared : *own;
  RunResult result;
  if (prepared.design) {
    result.design_method = prepared.design->method;
    result.law = prepared.design->law;
  }
  result.design_seconds = prepared.design_seconds;

  // 3. The simulated closed loop and the exogenous signals.
  DiscreteSystem simulated;
  const ClosedLoop loop = AssembleScenarioLoop(scenario, prepared, registry, &simulated);
  const Signals signals = ScenarioSignals(scenario, loop);
  {
    // A signal that is not finite at t = 0 is refused before anything is written.
    Eigen::VectorXd at_start;
    signals.Evaluate(0.0, at_start);
  }
  result.state_size = loop.A.rows();
  const StoredNodes stored_nodes =
      simulated.profiles.empty() ? StoredNodes{} : StoredProfileNodes(simulated, scenario.storage.profile_nodes);
  RefuseOversizedOutput(scenario, loop, simulated, stored_nodes.index.size(), options.max_output_bytes);
  const IntegratorOptions integrator =
      IntegratorOptionsOf(scenario, ChooseMethod(scenario, prepared.pde->info().stiffness), loop, logger);
  BoundIntegrationWork(scenario, integrator, loop, logger);
  result.method = integrator.method;
  result.fixed_step = FixedStepOf(integrator);

  // A plate's profiles get an XDMF description beside the run file (written once it is complete).
  const bool plate_profiles = stored_nodes.axes.size() == 2 && !stored_nodes.index.empty();
  const std::filesystem::path xdmf = XdmfPathFor(options.output);
  if (plate_profiles) {
    if (xdmf == options.output) {
      throw InputError(fmt::format("{}: a plate's run writes its XDMF description beside the run file, as {}; "
                                   "name the run file .h5", options.output.string(), xdmf.string()));
    }
    if (std::filesystem::exists(xdmf) && !options.force) {
      throw InputError(fmt::format("{}: exists (a plate's run writes this XDMF description of its profiles beside "
                                   "the run file); use --force to overwrite it", xdmf.string()));
    }
    CheckXdmfWritable(xdmf);
  }

  // 4. The run file: header, design, verification (or, verified alongside, after the
  //    trajectory), grid; then the trajectory and the metrics. Anything that fails from here on
  //    marks the file failed before it is reported, with the verdict where there is one.
  if (plate_profiles) {
    std::error_code ignored;
    std::filesystem::remove(xdmf, ignored);  // --force: an old description must not outlive its run
  }
  std::optional<XdmfMesh> xdmf_mesh;
  // A verification alongside that throws would have been refused before the file existed
  // (PrepareDesign): the file is removed again, so that nothing is left of such a run.
  bool verification_threw = false;
  try {
  RunFileWriter file(options.output, options.force, HeaderOf(scenario, options, integrator, registry));
  // The verdict of a verification alongside: waited for, reported and written.
  const auto collect_verification = [&](bool* threw) {
    if (!own || !own->verifying.valid()) return;
    try {
      AwaitVerification(*own);
    } catch (...) {
      *threw = true;
      throw;
    }
    ReportVerification(*own, /*strict=*/false, logger);
    if (own->verification) file.WriteVerification(*own->verification);
  };
  try {
    if (prepared.design) file.WriteDesign(*prepared.design);
    if (prepared.verification) file.WriteVerification(*prepared.verification);
    // Without stored profiles /grid still shows where the plugin's nodes are.
    const bool with_index = !stored_nodes.index.empty();
    file.WriteGrid(with_index ? stored_nodes : StoredProfileNodes(simulated, StorageSection::kAllNodes),
                   simulated.node_count(), with_index);
    file.Flush();
    const bool disturbed = scenario.pde.role == Role::kActuator && !scenario.simulation.disturbance.empty();
    TrajectoryRecorder recorder(file, loop, simulated, signals, prepared.pde->filtered(), scenario.simulation.atol,
                                scenario.storage, stored_nodes,
                                disturbed ? (loop.regulation ? loop.regulation->input_disturbances : loop.B_ex.cols()) : 0);
    const auto simulation_start = Clock::now();
    result.stats = Integrate(scenario, loop, signals, integrator, recorder, file, options);
    result.simulation_seconds = Seconds(simulation_start);
    collect_verification(&verification_threw);
    result.verification = prepared.verification;
    result.output_rows = recorder.rows();
    result.metrics = recorder.Metrics();
    result.regulation = recorder.Regulation();
    if (result.regulation) {
      result.regulation->transfer = SimulatedRegulationTransfer(scenario, prepared, loop);
      WarnIfNotRegulated(*result.regulation, result.metrics, logger);
    }
    result.metrics.decay_rate_spectrum = SimulatedDecayRate(scenario, prepared, loop, integrator.method);
    if (plate_profiles) {
      file.Flush();  // every profile row in its dataset before the views of the rows are made
      xdmf_mesh = file.WriteXdmfMesh(ProfileNames(simulated));
      if (!xdmf_mesh) {
        logger->warn("{}: more than {} stored profile rows; no XDMF description is written (raise "
                     "storage.profiles.every to store fewer)",
                     options.output.string(), kMaxXdmfFrames);
      }
    }
    file.WriteMetrics(MetricsRecordOf(result, recorder.tracks_error(), recorder.tracks_regulation()));
    file.MarkComplete();
  } catch (const std::exception& error) {
    if (!verification_threw) {
      // A failed or interrupted run keeps the verdict: it may be what explains the failure.
      try {
        bool ignored = false;
        collect_verification(&ignored);
      } catch (const std::exception&) {
        // The run's own error is the one reported.
      }
    }
    file.MarkFailed(error.what());
    throw;
  }
  } catch (...) {
    if (verification_threw) {
      std::error_code ignored;
      std::filesystem::remove(options.output, ignored);
    }
    throw;
  }
  // 5. `complete` means the closed file reads back (a full disk can fail the last writes).
  const RunRecord written = ReadRunRecord(options.output);
  if (written.state != RunRecord::State::kComplete) {
    const std::string reason = fmt::format("the file does not read back after closing ({}{}{})", ToString(written.state),
                                           written.message.empty() ? "" : ": ", written.message);
    try {
      MarkFailed(options.output, reason);
    } catch (const std::exception&) {
      // The status cannot be rewritten either; the error below is what the user sees.
    }
    throw IoError(fmt::format("{}: {}", options.output.string(), reason));
  }
  if (plate_profiles && xdmf_mesh) {
    WriteXdmf(xdmf, options.output, *xdmf_mesh, ProfileNames(simulated));
    result.xdmf = xdmf;
  }
  return result;
}

}  // namespace pdeode::simulation
