#include "pdeode/simulation/made_for.h"

#include <fmt/format.h>

#include "pdeode/pde/parameters.h"

namespace pdeode::simulation {

namespace {

// Every double as its shortest text that reads back as the same double (fmt's "{}"): two
// entries agree exactly when the values do, and 0.1 reads 0.1.

std::string Exact(double x) { return fmt::format("{}", x); }

std::string Exact(const ParameterValue& value) {
  if (const auto* real = std::get_if<double>(&value)) return Exact(*real);
  return ToString(value);
}

/// "[a, b; c, d]" as synthesis::FormatMatrix writes it, every value exact.
std::string Exact(const Eigen::MatrixXd& m) {
  std::string text;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    text += i ? "; " : "";
    for (Eigen::Index j = 0; j < m.cols(); ++j) text += (j ? ", " : "") + Exact(m(i, j));
  }
  return "[" + text + "]";
}

std::string ComplexList(const Eigen::VectorXcd& values) {
  std::string text;
  for (const auto& z : values) {
    text += text.empty() ? "" : ", ";
    text += z.imag() == 0.0 ? Exact(z.real()) : Exact(z.real()) + (z.imag() < 0 ? "" : "+") + Exact(z.imag()) + "i";
  }
  return "[" + text + "]";
}

std::string GainText(const GainSection& gain) {
  switch (gain.kind) {
    case GainSection::Kind::kNone: return "none";
    case GainSection::Kind::kPoles: return "poles " + ComplexList(gain.poles);
    case GainSection::Kind::kLqr:
      return "lqr Q " + Exact(gain.q) + (gain.q_scaled_identity ? " I" : "") + " R " + Exact(gain.r) +
             (gain.r_scaled_identity ? " I" : "");
    case GainSection::Kind::kExplicit: return "gain " + Exact(gain.gain);
  }
  return "?";
}

std::string FilterText(const InputFilter& filter) {
  switch (filter.mode) {
    case InputFilter::Mode::kAuto: return "auto";
    case InputFilter::Mode::kOff: return "off";
    case InputFilter::Mode::kPole: return "pole " + Exact(filter.pole);
  }
  return "?";
}

}  // namespace

synthesis::DesignMadeFor DesignMadeForScenario(const Scenario& scenario, const PluginRegistry& registry,
                                               int resolution) {
  const PdePlugin& plugin = registry.Get(scenario.pde.plugin);
  std::string version;
  for (const auto& listing : registry.List()) {
    if (listing.name == scenario.pde.plugin) version = listing.version;
  }
  synthesis::DesignMadeFor made_for = {
      {"pde.plugin", scenario.pde.plugin},
      {"pde.plugin_version", version},
      {"pde.role", ToString(scenario.pde.role)},
      {"pde.resolution", std::to_string(resolution)},
  };
  const ParameterSet parameters =
      ValidateParameters(plugin.Schema(), scenario.pde.parameters, scenario.pde.plugin, "pde.parameters");
  for (const auto& [name, value] : parameters.values()) made_for.emplace_back("pde.parameters." + name, Exact(value));
  const auto& plant = scenario.plant;
  for (const auto& [name, entry] : {std::pair{"E", &plant.E}, {"F", &plant.F}, {"G", &plant.G}, {"H", &plant.H},
                                    {"J", &plant.J}}) {
    made_for.emplace_back(std::string("plant.") + name, Exact(entry->value));
  }
  const auto& design = scenario.design;
  made_for.emplace_back("design.method", design.method.name);
  made_for.emplace_back("design.type", ToString(design.type));
  made_for.emplace_back("design.controller", GainText(design.controller));
  made_for.emplace_back("design.observer", GainText(design.observer));
  made_for.emplace_back("design.input_filter", FilterText(design.input_filter));
  made_for.emplace_back("design.backstepping",
                        "law " + design.backstepping.law + " string_damping " + Exact(design.backstepping.string_damping));
  // A regulating design is made for its internal model (frequencies) and regulated output; the
  // references and disturbances are signals of the run, not of the design.
  if (scenario.regulation.enabled) {
    const auto& regulation = scenario.regulation;
    std::string frequencies;
    for (const double omega : regulation.frequencies) frequencies += (frequencies.empty() ? "" : " ") + Exact(omega);
    made_for.emplace_back("regulation.frequencies", frequencies);
    // Neither given: the measured output (plant.G, plant.H); one given: the other is zero.
    const bool chosen = regulation.G.given() || regulation.H.given();
    made_for.emplace_back("regulation.output.G",
                          regulation.G.given() ? Exact(regulation.G.value) : chosen ? "zero" : "plant.G");
    made_for.emplace_back("regulation.output.H",
                          regulation.H.given() ? Exact(regulation.H.value) : chosen ? "zero" : "plant.H");
    // The inputs left to disturbances are not in the design's B (their signals are the run's).
    std::string undriven;
    for (const Eigen::Index input : regulation.pde_disturbance_inputs) {
      undriven += (undriven.empty() ? "" : " ") + std::to_string(input + 1);
    }
    made_for.emplace_back("regulation.pde_disturbance.inputs", undriven.empty() ? "none" : undriven);
  }
  return made_for;
}

}  // namespace pdeode::simulation
