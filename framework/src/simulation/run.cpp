#include "pdeode/simulation/run.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "pdeode/core/error.h"
#include "pdeode/core/expression.h"
#include "pdeode/core/version.h"
#include "pdeode/simulation/closed_loop.h"
#include "pdeode/storage/design_record.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/synthesis/design.h"

namespace pdeode::simulation {

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

/// The exogenous signals d(t) as expressions in t; missing entries are zero.
struct Signals {
  std::vector<Expression> expressions;
  Eigen::Index size{0};
  void Evaluate(double t, Eigen::VectorXd& d) const {
    d.setZero(size);
    for (std::size_t i = 0; i < expressions.size(); ++i) d(static_cast<Eigen::Index>(i)) = expressions[i](t);
  }
};

Signals ReadSignals(const std::vector<std::string>& texts, Eigen::Index size, const std::string& key,
                    const Scenario& scenario) {
  if (static_cast<Eigen::Index>(texts.size()) > size) {
    scenario.simulation.node->Required(key.substr(key.rfind('.') + 1))
        .Fail(fmt::format("has {} expressions, but there are only {} signals here", texts.size(), size));
  }
  Signals signals;
  signals.size = size;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    signals.expressions.emplace_back(texts[i], "t", fmt::format("{}[{}]", key, i));
  }
  return signals;
}

/// The discrete PDE as simulated: the designed-for model, or the perturbed one.
DiscreteSystem SimulatedSystem(const Scenario& scenario, const PdeModel& designed,
                               const synthesis::DesignPde& pde, PluginRegistry& registry,
                               PdeModelPtr* perturbed_model) {
  const int resolution = scenario.pde.resolution > 0 ? scenario.pde.resolution : pde.info().default_resolution;
  DiscreteSystem system;
  if (!scenario.perturb.parameters.empty()) {
    auto parameters = scenario.pde.parameters;
    for (const auto& [key, value] : scenario.perturb.parameters) parameters[key] = value;
    *perturbed_model = registry.CreateModel(scenario.pde.plugin, parameters, "perturb.parameters");
    system = (*perturbed_model)->Discretize(resolution);
  } else {
    system = designed.Discretize(resolution);
  }
  if (scenario.perturb.generator_scale != 0.0) {
    // Theorem 3.2's perturbation A + δA: the PDE generator scaled, B and C kept.
    system.A *= 1.0 + scenario.perturb.generator_scale;
  }
  return pde.filtered() ? synthesis::WithInputFilter(system) : system;
}

}  // namespace

Method ChooseMethod(const Scenario& scenario, StiffnessClass stiffness) {
  switch (scenario.simulation.integrator) {
    case SimulationSection::Integrator::kBdf: return Method::kBdf;
    case SimulationSection::Integrator::kAdams: return Method::kAdams;
    case SimulationSection::Integrator::kAuto: break;
  }
  return stiffness == StiffnessClass::kParabolic ? Method::kBdf : Method::kAdams;
}

PreparedDesign PrepareDesign(const Scenario& scenario, PluginRegistry& registry,
                             const std::shared_ptr<spdlog::logger>& logger) {
  for (const auto& path : scenario.pde.plugin_path) {
    if (std::filesystem::is_directory(path)) registry.ScanFolder(path); else registry.LoadFile(path);
  }
  PreparedDesign prepared;
  const auto design_start = Clock::now();
  prepared.model = registry.CreateModel(scenario.pde.plugin, scenario.pde.parameters, "pde.parameters");
  prepared.pde = std::make_unique<synthesis::DesignPde>(*prepared.model, scenario.pde.role,
                                                        scenario.pde.resolution, scenario.design.method);
  prepared.plant = synthesis::BindPlant(scenario.plant, prepared.pde->inputs(), prepared.pde->outputs(),
                                        scenario.pde.role);
  if (scenario.simulation.loop != SimulationSection::Loop::kOpen) {
    auto designed = synthesis::Design(scenario.plant, *prepared.pde, scenario.design, scenario.pde.role, logger);
    prepared.design = std::move(designed.record);
    prepared.realization = std::move(designed.realization);
    prepared.promise = std::move(designed.promise);
  }
  // Design time = model, discretisation and synthesis: what a method costs before the first step.
  prepared.design_seconds = Seconds(design_start);
  if (prepared.design) prepared.design->design_seconds = prepared.design_seconds;
  if (prepared.realization) {
    // The design checked on the loop it drives: the nominal cascade closed by its realization.
    const auto cascade = synthesis::BuildDiscreteCascade(prepared.plant, prepared.pde->discrete(), scenario.pde.role);
    const ClosedLoop nominal = AssembleClosedLoop(cascade, &*prepared.realization, Eigen::VectorXd::Zero(cascade.states()));
    prepared.verification = analysis::VerifyLoop(nominal, prepared.promise, *prepared.pde);
  }
  return prepared;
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
  DiscreteSystem system = SimulatedSystem(scenario, *prepared.model, *prepared.pde, registry, &perturbed_model);
  if (prepared.realization && system.A.rows() != prepared.pde->discrete().A.rows()) {
    throw InputError(fmt::format(
        "perturb: the simulated PDE has {} discrete states, the designed-for one {}; a "
        "perturbation must keep the grid (change coefficients, not the resolution)",
        system.A.rows(), prepared.pde->discrete().A.rows()));
  }
  const synthesis::DiscreteCascade cascade =
      synthesis::BuildDiscreteCascade(prepared.plant, system, scenario.pde.role);
  Eigen::VectorXd x0(cascade.states());
  x0.head(cascade.plant_states) = prepared.plant.initial_state;
  x0.tail(cascade.pde_states) =
      InitialPdeState(system, scenario.simulation.initial_profiles, "simulation.initial_profiles");
  const bool open = scenario.simulation.loop == SimulationSection::Loop::kOpen || !prepared.realization;
  ClosedLoop loop = AssembleClosedLoop(cascade, open ? nullptr : &*prepared.realization, x0);
  if (simulated != nullptr) *simulated = std::move(system);
  return loop;
}

RunResult RunScenario(const Scenario& scenario, PluginRegistry& registry, const RunOptions& options,
                      const std::shared_ptr<spdlog::logger>& logger) {
  if (std::filesystem::exists(options.output) && !options.force) {
    throw InputError(fmt::format("{}: output file exists; use --force to overwrite it", options.output.string()));
  }
  std::optional<PreparedDesign> own;
  if (options.prepared == nullptr) {
    own = PrepareDesign(scenario, registry, logger);
    ReportVerification(*own, options.strict, logger);
  }
  const PreparedDesign& prepared = options.prepared != nullptr ? *options.prepared : *own;
  const synthesis::DesignPde& pde = *prepared.pde;
  RunResult result;
  result.design = prepared.design;
  result.verification = prepared.verification;
  if (prepared.realization) result.law = prepared.realization->law;
  result.design_seconds = prepared.design_seconds;

  DiscreteSystem simulated;
  const ClosedLoop loop = AssembleScenarioLoop(scenario, prepared, registry, &simulated);
  const Eigen::Index n = loop.plant_states;
  const bool actuator = scenario.pde.role == Role::kActuator;
  const Signals signals =
      actuator ? ReadSignals(scenario.simulation.disturbance, loop.B_ex.cols(), "simulation.disturbance", scenario)
               : ReadSignals(scenario.simulation.input, loop.B_ex.cols(), "simulation.input", scenario);
  result.method = ChooseMethod(scenario, pde.info().stiffness);
  result.state_size = loop.A.rows();

  // Only now touch the file system: every input error above leaves nothing behind.
  H5File file(options.output, options.force ? H5File::Mode::kTruncate : H5File::Mode::kCreateNew);
  file.SetAttribute("/", "status", std::string("running"));
  file.SetAttribute("/", "pdeode_version", std::string(kVersion));
  file.SetAttribute("/", "scenario_yaml", scenario.text);
  file.SetAttribute("/", "scenario_file", scenario.source_name);
  std::string overrides;
  for (const auto& assignment : options.overrides) overrides += (overrides.empty() ? "" : "\n") + assignment;
  file.SetAttribute("/", "overrides", overrides);
  file.SetAttribute("/", "plugin", scenario.pde.plugin);
  file.SetAttribute("/", "integrator", std::string(ToString(result.method)));
  if (result.design) WriteDesignGroup(file, *result.design);
  if (prepared.verification) WriteVerificationGroup(file, *prepared.verification);
  file.WriteVector("/grid/x", simulated.nodes);
  file.Flush();

  const auto& z_block = loop.Block("z");
  H5File::RowAppender t_rows(file, "/trajectory/t", 1);
  H5File::RowAppender w_rows(file, "/trajectory/w", static_cast<int>(n));
  H5File::RowAppender u_rows(file, "/trajectory/u", static_cast<int>(loop.U.rows()));
  H5File::RowAppender y_rows(file, "/trajectory/y", static_cast<int>(loop.Y.rows()));
  std::vector<std::unique_ptr<H5File::RowAppender>> profile_rows;
  for (const auto& profile : simulated.profiles) {
    profile_rows.push_back(std::make_unique<H5File::RowAppender>(
        file, "/trajectory/z/" + profile.name, static_cast<int>(profile.map.rows())));
  }
  // With the Remark 3.5 filter the PDE's boundary input is the filter state x_u (the last m
  // PDE states); the law's output v is its input. /trajectory/u and the metrics report the
  // signal the PDE receives, so filtered and unfiltered designs are compared on the same signal.
  const bool filtered = pde.filtered();
  const Eigen::Index inputs = loop.U.rows();
  std::unique_ptr<H5File::RowAppender> filter_rows;
  if (filtered && actuator) {
    filter_rows = std::make_unique<H5File::RowAppender>(file, "/trajectory/filter_input", static_cast<int>(inputs));
  }
  std::unique_ptr<H5File::RowAppender> controller_rows, w_hat_rows, error_rows;
  if (loop.has_observer && actuator) {
    controller_rows = std::make_unique<H5File::RowAppender>(file, "/trajectory/controller",
                                                            static_cast<int>(loop.controller.size));
  }
  if (loop.has_observer && !actuator) {
    w_hat_rows = std::make_unique<H5File::RowAppender>(file, "/trajectory/w_hat", static_cast<int>(n));
    error_rows = std::make_unique<H5File::RowAppender>(file, "/trajectory/error", static_cast<int>(n));
  }

  const double t_end = scenario.simulation.t_end;
  const double dt = scenario.simulation.dt_output;
  const long steps = static_cast<long>(std::llround(t_end / dt));
  MetricsAccumulator metrics(t_end);
  Eigen::VectorXd d(loop.B_ex.cols());
  IntegratorOptions integrator_options;
  integrator_options.method = result.method;
  integrator_options.rtol = scenario.simulation.rtol;
  integrator_options.atol = scenario.simulation.atol;
  integrator_options.max_step = scenario.simulation.max_step;
  Forcing forcing;
  if (loop.B_ex.cols() > 0 && !signals.expressions.empty()) {
    forcing = [&signals](double t, Eigen::VectorXd& out) { signals.Evaluate(t, out); };
  }

  const auto record = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    signals.Evaluate(t, d);
    t_rows.Append(Eigen::RowVectorXd::Constant(1, t));
    w_rows.Append(x.head(n).transpose());
    const Eigen::VectorXd law = loop.U * x + loop.U_ex * d;
    const Eigen::VectorXd u =
        filter_rows ? Eigen::VectorXd(x.segment(z_block.offset + z_block.size - inputs, inputs)) : law;
    u_rows.Append(u.transpose());
    if (filter_rows) filter_rows->Append(law.transpose());
    y_rows.Append((loop.Y * x + loop.Y_ex * d).transpose());
    for (std::size_t i = 0; i < simulated.profiles.size(); ++i) {
      profile_rows[i]->Append((simulated.profiles[i].map * x.segment(z_block.offset, z_block.size)).transpose());
    }
    double tracked = x.head(n).norm();
    if (controller_rows) controller_rows->Append(x.segment(loop.controller.offset, loop.controller.size).transpose());
    if (error_rows) {
      const auto& w_hat = loop.Block("w_hat");
      w_hat_rows->Append(x.segment(w_hat.offset, n).transpose());
      const Eigen::VectorXd error = loop.error_map * x;
      error_rows->Append(error.transpose());
      tracked = error.norm();
    }
    metrics.Add(t, tracked, actuator ? u : Eigen::VectorXd());
  };

  const auto simulation_start = Clock::now();
  try {
    LinearOdeIntegrator integrator(loop.A, loop.B_ex, forcing, loop.x0, 0.0, integrator_options);
    record(0.0, loop.x0);
    auto last_flush = Clock::now();
    for (long k = 1; k <= steps; ++k) {
      const double t = k * dt;
      integrator.AdvanceTo(t);
      record(t, integrator.state());
      // Flush twice a second: a killed run leaves a readable prefix, and short runs don't pay
      // for recompressing partial chunks.
      if (Seconds(last_flush) > 0.5) {
        file.Flush();
        last_flush = Clock::now();
      }
      if (options.progress) options.progress(t, t_end);
    }
    result.stats = integrator.Stats();
  } catch (const std::exception& error) {
    file.SetAttribute("/", "status", std::string("failed: ") + error.what());
    file.Flush();
    throw;
  }
  result.simulation_seconds = Seconds(simulation_start);
  result.output_rows = t_rows.rows();
  result.metrics = metrics.Result();

  const auto& m = result.metrics;
  file.WriteScalar("/metrics/decay_rate", m.decay_rate);
  file.WriteScalar("/metrics/control_energy", m.control_energy);
  file.WriteScalar("/metrics/peak_control", m.peak_control);
  file.WriteScalar("/metrics/settling_time", m.settling_time);
  file.WriteScalar("/metrics/final_norm", m.final_norm);
  file.WriteScalar("/metrics/initial_norm", m.initial_norm);
  file.SetAttribute("/metrics", "tracked_signal", std::string(error_rows ? "error = w - w_hat" : "w"));
  file.SetAttribute("/metrics", "steps", static_cast<std::int64_t>(result.stats.steps));
  file.SetAttribute("/metrics", "rhs_evaluations", static_cast<std::int64_t>(result.stats.rhs_evaluations));
  file.SetAttribute("/metrics", "linear_setups", static_cast<std::int64_t>(result.stats.linear_setups));
  file.SetAttribute("/metrics", "simulation_seconds", result.simulation_seconds);
  file.SetAttribute("/metrics", "design_seconds", result.design_seconds);
  file.SetAttribute("/", "status", std::string("complete"));
  file.Flush();
  return result;
}

}  // namespace pdeode::simulation
