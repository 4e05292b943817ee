#include "pdeode/analysis/compare.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <utility>

#include "pdeode/analysis/spectrum.h"
#include "pdeode/analysis/verification.h"
#include "pdeode/core/error.h"
#include "pdeode/core/version.h"
#include "pdeode/pde/parameters.h"
#include "pdeode/simulation/run.h"
#include "pdeode/storage/run_file.h"
#include "pdeode/synthesis/design.h"

namespace pdeode::analysis {

namespace {

constexpr const char* kGeneratorScale = "generator_scale";

std::string ScenarioName(const Scenario& scenario, const std::filesystem::path& file) {
  return scenario.name.empty() ? file.stem().string() : scenario.name;
}

/// p₀ of the margin family's plugin parameter, from the scenario or the schema's default.
double NominalParameter(const Scenario& scenario, PluginRegistry& registry, const std::string& name) {
  const auto fail = [&](const std::string& message) {
    if (!scenario.compare.margin_parameter_at.where.empty()) scenario.compare.margin_parameter_at.Fail(message);
    throw InputError("compare.margin.parameter: " + message);
  };
  const ParameterSchema& schema = registry.Get(scenario.pde.plugin).Schema();
  const ParameterSpec* spec = schema.Find(name);
  if (spec == nullptr || spec->type != ParameterType::kReal) {
    std::string reals;
    for (const auto& candidate : schema.specs()) {
      if (candidate.type == ParameterType::kReal) reals += ", " + candidate.name;
    }
    fail(fmt::format("'{}' is not a real parameter of the plugin '{}'; expected {}{}", name,
                     scenario.pde.plugin, kGeneratorScale, reals));
  }
  const ParameterSet values = ValidateParameters(schema, scenario.pde.parameters, scenario.pde.plugin, "pde.parameters");
  const double nominal = values.GetReal(name);
  if (nominal == 0.0) fail(fmt::format("'{}' is 0; a relative perturbation p0 (1 + delta) needs p0 != 0", name));
  return nominal;
}

/// The scenario with the simulated PDE moved to δ along the margin family.
Scenario AlongFamily(const Scenario& base, const std::string& parameter, double nominal, double delta) {
  Scenario perturbed = base;
  if (parameter == kGeneratorScale) {
    perturbed.perturb.generator_scale = delta;
  } else {
    perturbed.perturb.parameters[parameter] = RawParameter{fmt::format("{:.17g}", nominal * (1.0 + delta)),
                                                           "compare.margin.parameter"};
  }
  return perturbed;
}

void WriteAnalysisOf(const DesignColumn& result, const Eigen::VectorXcd& eigenvalues, const Comparison& comparison) {
  AnalysisRecord record;
  record.eigenvalues = eigenvalues;
  record.spectral_abscissa = result.spectral_abscissa;
  record.margin_parameter = comparison.margin_parameter;
  if (result.margin) {
    record.has_margin = true;
    record.margin = result.margin->margin();
    record.margin_plus = result.margin->plus;
    record.margin_minus = result.margin->minus;
    record.margin_plus_capped = result.margin->plus_capped;
    record.margin_minus_capped = result.margin->minus_capped;
    record.margin_threshold = comparison.margin_options.threshold;
    record.margin_evaluations = result.margin->evaluations;
  }
  WriteAnalysis(result.file, record);
}

std::string LawOf(const simulation::PreparedDesign& prepared) {
  return prepared.design ? prepared.design->law : "open loop";
}

}  // namespace

std::filesystem::path RunFileFor(const std::filesystem::path& dir, const std::string& name, const std::string& method) {
  return dir / fmt::format("{}_{}.h5", name, method);
}

Comparison CompareDesigns(const std::filesystem::path& scenario_file, PluginRegistry& registry,
                          const CompareOptions& options, const std::shared_ptr<spdlog::logger>& logger) {
  const auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  const Scenario base = LoadScenario(scenario_file, options.overrides);
  Comparison comparison;
  comparison.scenario_name = ScenarioName(base, scenario_file);
  comparison.scenario_file = scenario_file.string();
  comparison.role = base.pde.role;
  comparison.overrides = options.overrides;
  comparison.t_end = base.simulation.t_end;
  comparison.pdeode_version = kVersion;
  comparison.margin_parameter = base.compare.margin_parameter;
  comparison.margin_options.max = base.compare.margin_max;
  comparison.margin_options.tolerance = base.compare.margin_tolerance;
  const bool with_margin = options.margin.value_or(base.compare.margin);
  std::vector<std::string> methods;
  for (const MethodName& method : options.designs.value_or(base.compare.designs)) {
    methods.push_back(synthesis::FindDesignMethod(method).name);  // a misspelt name: refused here
  }
  comparison.markdown = options.output_dir / "comparison.md";
  comparison.csv = options.output_dir / "comparison.csv";

  // Check every output before anything runs: a refused command leaves nothing behind.
  std::vector<std::filesystem::path> outputs{comparison.markdown, comparison.csv};
  for (const std::string& method : methods) outputs.push_back(RunFileFor(options.output_dir, comparison.scenario_name, method));
  if (!options.force) {
    for (const auto& path : outputs) {
      if (std::filesystem::exists(path)) {
        throw InputError(fmt::format("{}: output exists; use --force to overwrite it", path.string()));
      }
    }
  }
  registry.LoadPluginPaths(base.pde.plugin_path);
  const double nominal = comparison.margin_parameter == kGeneratorScale
                             ? 1.0
                             : NominalParameter(base, registry, comparison.margin_parameter);
  std::filesystem::create_directories(options.output_dir);

  // The designs that ran, for the margins and /analysis after all runs; a design is kept only
  // while its margin is still to be searched.
  struct Completed {
    std::size_t column;
    Scenario scenario;
    Eigen::VectorXcd eigenvalues;  // the verification's, for /analysis
    std::optional<simulation::PreparedDesign> prepared;
  };
  std::vector<Completed> completed;
  completed.reserve(methods.size());
  for (const std::string& method : methods) {
    std::vector<std::string> overrides = options.overrides;
    overrides.push_back(fmt::format("design.method={}", method));
    const Scenario scenario = LoadScenario(scenario_file, overrides);
    DesignColumn result;
    result.method = method;
    say(fmt::format("{}: design", method));
    std::optional<simulation::PreparedDesign> prepared;
    try {
      prepared = simulation::PrepareDesign(scenario, registry, logger);
    } catch (const DesignError& error) {
      result.status = std::string("refused: ") + error.what();
      logger->warn("{} design refused: {}", method, error.what());
      comparison.designs.push_back(std::move(result));
      continue;
    } catch (const NumericalError& error) {
      result.status = std::string("failed: ") + error.what();
      logger->warn("{} design failed: {}", method, error.what());
      comparison.designs.push_back(std::move(result));
      continue;
    }
    result.law = LawOf(*prepared);
    if (prepared->design) result.resolution = prepared->design->resolution;
    simulation::ReportVerification(*prepared, options.strict, logger);
    result.design_seconds = prepared->design_seconds;
    result.file = RunFileFor(options.output_dir, comparison.scenario_name, method);
    say(fmt::format("{}: simulate -> {}", method, result.file.string()));
    simulation::RunOptions run;
    run.output = result.file;
    run.force = options.force;
    run.overrides = overrides;
    run.prepared = &*prepared;
    try {
      const auto ran = simulation::RunScenario(scenario, registry, run, logger);
      result.metrics = ran.metrics;
      result.states = ran.state_size;
      result.simulation_seconds = ran.simulation_seconds;
    } catch (const simulation::IntegrationError& error) {
      result.status = std::string("failed: ") + error.what();
      comparison.designs.push_back(std::move(result));
      continue;
    }
    // A regulating loop's metrics are those of e = y_reg - r (docs/regulation.md); its robustness
    // margin is also where it regulates, since every stable loop with the internal model does.
    comparison.tracked_signal = scenario.regulation.enabled               ? "e = y_reg - r"
                                : scenario.pde.role == Role::kActuator ? "w"
                                                                        : "error = w - w_hat";
    // The table's spectrum is that of the simulated (perhaps perturbed) loop, like its trajectory.
    result.spectral_abscissa = -result.metrics.decay_rate_spectrum;
    result.verdict = prepared->verification->verdict;
    result.status = "complete";
    const bool margin_wanted = with_margin && scenario.pde.role == Role::kActuator;
    completed.push_back(Completed{comparison.designs.size(), scenario, prepared->verification->eigenvalues,
                                  margin_wanted ? std::move(prepared) : std::nullopt});
    comparison.designs.push_back(std::move(result));
  }

  // Every run file is written and closed: a reader (the plot) may have them until /analysis is
  // added, below, while the margins are searched.
  std::function<void()> release_files;
  if (options.on_runs_written) release_files = options.on_runs_written(comparison);
  std::size_t analysed = 0;  // /analysis is written for completed[0, analysed)
  const auto write_analysis = [&](std::size_t up_to) {
    if (release_files) std::exchange(release_files, nullptr)();
    for (; analysed < up_to; ++analysed) {
      const Completed& done = completed[analysed];
      WriteAnalysisOf(comparison.designs[done.column], done.eigenvalues, comparison);
    }
  };
  std::size_t searched = 0;
  try {
    for (; searched < completed.size(); ++searched) {
      Completed& done = completed[searched];
      DesignColumn& result = comparison.designs[done.column];
      if (with_margin && done.scenario.pde.role == Role::kSensor) {
        logger->info("no robustness margin for an observer: its error dynamics use the nominal PDE copy");
      }
      if (!done.prepared) continue;
      say(fmt::format("{}: robustness margin along {}", result.method, comparison.margin_parameter));
      // Two threads search the two sides; the plugin (which need not be reentrant) is called
      // under a lock, the spectra run in parallel.
      std::mutex plugin_calls;
      const auto abscissa = [&](double delta) {
        const Scenario moved = AlongFamily(done.scenario, comparison.margin_parameter, nominal, delta);
        std::unique_lock lock(plugin_calls);
        const simulation::ClosedLoop loop = simulation::AssembleScenarioLoop(moved, *done.prepared, registry);
        lock.unlock();
        return LoopAbscissaLike(loop, *done.prepared->verification);
      };
      // At δ = 0 the family is the nominal loop the verification's spectrum was computed on,
      // unless the scenario perturbs the simulated PDE itself.
      MarginOptions search = comparison.margin_options;
      const PerturbSection& own = done.scenario.perturb;
      if (own.parameters.empty() && own.generator_scale == 0.0) {
        search.nominal_abscissa = done.prepared->verification->spectral_abscissa;
      }
      result.margin = SearchMargin(abscissa, search);
      done.prepared.reset();
    }
  } catch (...) {
    write_analysis(searched);  // the plot is waited for; the designs before this one keep their analysis
    throw;
  }
  write_analysis(completed.size());

  std::ofstream(comparison.markdown) << FormatComparisonMarkdown(comparison);
  std::ofstream(comparison.csv) << FormatComparisonCsv(comparison);
  return comparison;
}

namespace {

std::string Number(double value, int digits = 4) {
  if (std::isnan(value)) return "n/a";
  return fmt::format("{:.{}g}", value, digits);
}

std::string MarginText(const DesignColumn& result, bool observer) {
  if (!result.margin) return observer ? "n/a (observer)" : "not computed";
  const auto& m = *result.margin;
  if (!m.nominal_stable) return "0 (nominal loop not stable)";
  const auto side = [](double value, bool capped) { return (capped ? ">= " : "") + Number(value, 3); };
  const bool capped = m.plus <= m.minus ? m.plus_capped : m.minus_capped;
  return fmt::format("{} (+{} / -{})", side(m.margin(), capped), side(m.plus, m.plus_capped),
                     side(m.minus, m.minus_capped));
}

}  // namespace

std::string FormatComparisonMarkdown(const Comparison& comparison) {
  std::string text = fmt::format("# Design comparison: {}\n\nScenario `{}`.\n\n", comparison.scenario_name,
                                 comparison.scenario_file);
  std::string overrides;
  for (const auto& assignment : comparison.overrides) overrides += (overrides.empty() ? "`" : ", `") + assignment + "`";
  std::string resolutions;
  for (const auto& design : comparison.designs) {
    if (design.resolution > 0) resolutions += fmt::format("{}{} {}", resolutions.empty() ? "" : ", ", design.method, design.resolution);
  }
  text += fmt::format("Made with pdeode {}; overrides: {}; t_end = {}; N: {}.\n\n", comparison.pdeode_version,
                      overrides.empty() ? "none" : overrides, Number(comparison.t_end),
                      resolutions.empty() ? "n/a" : resolutions);
  std::string header = "| |", rule = "|---|";
  for (const auto& design : comparison.designs) {
    header += fmt::format(" {} |", design.method);
    rule += "---|";
  }
  text += header + "\n" + rule + "\n";
  const auto row = [&](const std::string& name, const std::function<std::string(const DesignColumn&)>& cell) {
    std::string line = "| " + name + " |";
    for (const auto& design : comparison.designs) line += " " + (design.complete() ? cell(design) : "—") + " |";
    text += line + "\n";
  };
  std::string status = "| status |";
  for (const auto& design : comparison.designs) {
    status += " " + (design.complete() ? std::string("complete") : design.status.substr(0, design.status.find(':'))) + " |";
  }
  text += status + "\n";
  row("decay rate, spectrum", [](const DesignColumn& d) { return Number(d.metrics.decay_rate_spectrum); });
  row("decay rate, fit [window]", [](const DesignColumn& d) {
    if (std::isnan(d.metrics.decay_rate_fit)) return std::string("n/a");
    return fmt::format("{} [{}, {}]", Number(d.metrics.decay_rate_fit), Number(d.metrics.fit_start, 3),
                       Number(d.metrics.fit_end, 3));
  });
  row("verification", [](const DesignColumn& d) { return d.verdict; });
  row("∫\\|u\\|² dt", [](const DesignColumn& d) { return Number(d.metrics.control_energy); });
  row("peak \\|u\\|", [](const DesignColumn& d) { return Number(d.metrics.peak_control); });
  row("time to 1 %", [](const DesignColumn& d) {
    return std::isnan(d.metrics.time_to_1pct) ? std::string("not reached") : Number(d.metrics.time_to_1pct);
  });
  const bool observer = comparison.role == Role::kSensor;
  row(fmt::format("robustness margin ({})", comparison.margin_parameter),
      [observer](const DesignColumn& d) { return MarginText(d, observer); });
  row("design time [s]", [](const DesignColumn& d) { return Number(d.design_seconds, 3); });
  row("simulation time [s]", [](const DesignColumn& d) { return Number(d.simulation_seconds, 3); });
  row("closed-loop states", [](const DesignColumn& d) { return std::to_string(d.states); });
  text += "\n";
  for (const auto& design : comparison.designs) {
    if (design.complete()) {
      text += fmt::format("- **{}**: {}; file `{}`.\n", design.method, design.law, design.file.string());
    } else {
      text += fmt::format("- **{}**: {}\n", design.method, design.status);
    }
  }
  text += fmt::format(
      "\nDefinitions (docs/metrics.md). Decay rate, spectrum: −max Re λ of the simulated discrete "
      "closed loop; fit: least-squares slope of −log‖{0}‖ over the window shown, the second half of "
      "the interval on which ‖{0}‖ stays above 100 atol. ∫|u|² and peak |u| of the PDE's boundary "
      "input. Time to 1 %: last output time with ‖{0}‖ ≥ 1 % of its initial value (\"not reached\" "
      "when ‖{0}(t_end)‖ is above it). "
      "Robustness margin: the largest |δ| such that the loop with the nominal controller stays "
      "exponentially stable (spectral abscissa < −{1:g}) for all tried perturbations in [−δ, δ] "
      "along `{2}` ({3}); bracketed by doubling from 0.1 up to {4:g}, narrowed to {5:g}; "
      "\">=\" means the bound was reached.{6}\n",
      comparison.tracked_signal.empty() ? "w" : comparison.tracked_signal, comparison.margin_options.threshold,
      comparison.margin_parameter,
      comparison.margin_parameter == kGeneratorScale ? "A_h -> (1 + δ) A_h" : "p -> p0 (1 + δ)",
      comparison.margin_options.max, comparison.margin_options.tolerance,
      comparison.tracked_signal == "e = y_reg - r"
          ? " With the internal model every stable loop regulates (docs/regulation.md): the robustness margin is "
            "also the regulation margin."
          : "");
  return text;
}

std::string FormatComparisonCsv(const Comparison& comparison) {
  // The metric columns carry the names of the run files' /metrics and of the batch summary.
  std::string text =
      "design,status,message,verification,decay_rate_spectrum,decay_rate_fit,fit_start,fit_end,"
      "control_energy,peak_control,time_to_1pct,margin,margin_plus,margin_minus,margin_plus_capped,"
      "margin_minus_capped,design_seconds,simulation_seconds,states,file,resolution,t_end,overrides,pdeode_version\n";
  const auto quoted = [](std::string value) {
    std::string out = "\"";
    for (char c : value) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
  };
  std::string overrides;
  // "; " between assignments: one row per line, for line-based tools.
  for (const auto& assignment : comparison.overrides) overrides += (overrides.empty() ? "" : "; ") + assignment;
  const auto provenance = [&](const DesignColumn& d) {
    return fmt::format("{},{:.12g},{},{}", d.resolution > 0 ? std::to_string(d.resolution) : std::string(),
                       comparison.t_end, quoted(overrides), quoted(comparison.pdeode_version));
  };
  for (const auto& d : comparison.designs) {
    const auto g = [](double value) { return std::isnan(value) ? std::string("nan") : fmt::format("{:.12g}", value); };
    if (!d.complete()) {
      const auto colon = d.status.find(": ");
      const std::string status = d.status.substr(0, colon);
      const std::string message = colon == std::string::npos ? std::string() : d.status.substr(colon + 2);
      text += fmt::format("{},{},{},,,,,,,,,,,,,,,,,{}\n", d.method, status, quoted(message), provenance(d));
      continue;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto& m = d.metrics;
    text += fmt::format("{},complete,,{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", d.method, d.verdict,
                        g(m.decay_rate_spectrum), g(m.decay_rate_fit), g(m.fit_start), g(m.fit_end),
                        g(m.control_energy), g(m.peak_control), g(m.time_to_1pct),
                        g(d.margin ? d.margin->margin() : nan), g(d.margin ? d.margin->plus : nan),
                        g(d.margin ? d.margin->minus : nan), d.margin && d.margin->plus_capped ? 1 : 0,
                        d.margin && d.margin->minus_capped ? 1 : 0, g(d.design_seconds),
                        g(d.simulation_seconds), d.states, quoted(d.file.string()));
    text.insert(text.size() - 1, "," + provenance(d));
  }
  return text;
}

}  // namespace pdeode::analysis
