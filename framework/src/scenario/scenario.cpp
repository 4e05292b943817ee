#include "pdeode/scenario/scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "pdeode/core/error.h"
#include "pdeode/core/expression.h"

namespace pdeode {

void MatrixEntry::Fail(const InputLocation& fallback, const std::string& message) const {
  if (at) at->Fail(message);
  fallback.Fail(message);
}


const char* ToString(DesignType type) {
  switch (type) {
    case DesignType::kState: return "state";
    case DesignType::kOutput: return "output";
    case DesignType::kObserver: return "observer";
  }
  return "?";
}

namespace {

constexpr double kMaxPoleMagnitude = 1e12;  // design.*.poles

/// A matrix key; a flat list [a, b, c] is read as a column when the key names a column-shaped
/// matrix by convention (F, J in the actuator case are n × 1 for one input), otherwise as a row.
MatrixEntry ReadMatrix(const ScenarioNode& parent, const std::string& key, bool flat_is_column) {
  MatrixEntry entry;
  const auto found = parent.Optional(key);
  if (!found) return entry;
  const auto& node = *found;
  entry.at = node.Locate();
  if (node.IsScalar()) {
    entry.value = Eigen::MatrixXd::Constant(1, 1, node.AsReal());
  } else {
    const auto rows = node.Elements();
    if (!rows.empty() && rows.front().IsScalar()) {
      const Eigen::VectorXd flat = node.AsVector();
      entry.value = flat_is_column ? Eigen::MatrixXd(flat) : Eigen::MatrixXd(flat.transpose());
    } else {
      entry.value = node.AsMatrix();
    }
  }
  return entry;
}

PlantSection ReadPlant(const ScenarioNode& node, Role role) {
  node.ExpectKeys({"E", "F", "G", "H", "J", "w0"});
  PlantSection plant;
  plant.at = node.Locate();
  plant.E = ReadMatrix(node, "E", false);
  if (!plant.E.given()) node.Fail("missing required key 'E'");
  if (plant.E.value.rows() != plant.E.value.cols() || plant.E.value.rows() == 0) {
    plant.E.at->Fail(fmt::format("E must be a square n x n matrix, got {} x {}",
                                   plant.E.value.rows(), plant.E.value.cols()));
  }
  const Eigen::Index n = plant.E.value.rows();
  plant.F = ReadMatrix(node, "F", true);
  plant.G = ReadMatrix(node, "G", false);
  plant.H = ReadMatrix(node, "H", false);
  // J is n × m (a column for one input) in the actuator cascade, p × n (a row) in the sensor one.
  plant.J = ReadMatrix(node, "J", role == Role::kActuator);
  if (!plant.F.given()) node.Fail("missing required key 'F'");
  if (!plant.G.given()) node.Fail("missing required key 'G'");
  if (auto w0 = node.Optional("w0")) {
    plant.initial_state = w0->AsVector(static_cast<int>(n));
  } else {
    plant.initial_state = Eigen::VectorXd::Zero(n);
  }
  return plant;
}

PdeSection ReadPde(const ScenarioNode& node) {
  node.ExpectKeys({"plugin", "role", "resolution", "plugin_path", "parameters"});
  PdeSection pde;
  pde.at = node.Locate();
  pde.plugin = node.Required("plugin").AsString();
  pde.role = node.Required("role").AsChoice({"actuator", "sensor"}) == "actuator" ? Role::kActuator
                                                                                 : Role::kSensor;
  if (auto resolution = node.Optional("resolution")) {
    const long long n = resolution->AsInteger();
    if (n < 2 || n > kMaxResolution) resolution->Fail("expected an integer resolution in [2, 1e7]");
    pde.resolution = static_cast<int>(n);
  }
  if (auto paths = node.Optional("plugin_path")) {
    const std::filesystem::path base = std::filesystem::path(node.source_name()).parent_path();
    const auto add = [&](const ScenarioNode& entry) {
      std::filesystem::path path = entry.AsString();
      pde.plugin_path.push_back(path.is_absolute() ? path : base / path);
    };
    if (paths->IsScalar()) {
      add(*paths);
    } else {
      for (const auto& entry : paths->Elements()) add(entry);
    }
  }
  if (auto parameters = node.Optional("parameters")) {
    pde.parameters = parameters->AsRawParameters();
  }
  return pde;
}

/// A pole: a number, or [re, im] for a complex pole (its conjugate must be listed too).
Complex ReadPole(const ScenarioNode& node) {
  if (node.IsScalar()) return node.AsReal();
  const Eigen::VectorXd pair = node.AsVector(2);
  return {pair(0), pair(1)};
}

GainSection ReadGain(const ScenarioNode& node) {
  node.ExpectKeys({"poles", "lqr", "gain"});
  GainSection gain;
  gain.at = node.Locate();
  int given = 0;
  if (auto poles = node.Optional("poles")) {
    ++given;
    gain.kind = GainSection::Kind::kPoles;
    gain.value_at = poles->Locate();
    const auto elements = poles->Elements();
    gain.poles.resize(static_cast<Eigen::Index>(elements.size()));
    for (std::size_t i = 0; i < elements.size(); ++i) {
      gain.poles(static_cast<Eigen::Index>(i)) = ReadPole(elements[i]);
      const Complex pole = gain.poles(static_cast<Eigen::Index>(i));
      if (pole.real() >= 0) {
        elements[i].Fail("a placed pole must have a negative real part (the closed loop must be "
                         "exponentially stable)");
      }
      if (!(std::abs(pole) <= kMaxPoleMagnitude)) {
        // The gains grow like |pole|^n and the loop's time scale is 1/|pole|: beyond this the
        // placement's arithmetic overflows (from about 1e155 for two inputs) long before.
        elements[i].Fail(fmt::format("|pole| = {:.3g} is beyond {:g}: the gains grow like |pole|^n and no integrator "
                                     "resolves a time scale of 1/|pole|; place poles within a few decades of the "
                                     "plant's and the PDE's rates", std::abs(pole), kMaxPoleMagnitude));
      }
    }
  }
  if (auto lqr = node.Optional("lqr")) {
    ++given;
    lqr->ExpectKeys({"Q", "R"});
    gain.kind = GainSection::Kind::kLqr;
    // A number c stands for c I of the size the design needs (checked when the sizes are known).
    const auto weight = [](const ScenarioNode& value, bool* scaled, bool positive) {
      if (!value.IsScalar()) return value.AsMatrix();
      const double c = value.AsReal();
      if (positive ? !(c > 0.0) : !(c >= 0.0)) {
        value.Fail(fmt::format("a weight given as a number c stands for c I and must be {} 0, got {:g}",
                               positive ? ">" : ">=", c));
      }
      *scaled = true;
      return Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, c));
    };
    gain.q = weight(lqr->Required("Q"), &gain.q_scaled_identity, false);
    gain.r = weight(lqr->Required("R"), &gain.r_scaled_identity, true);
    gain.value_at = lqr->Required("Q").Locate();
    gain.r_at = lqr->Required("R").Locate();
  }
  if (auto explicit_gain = node.Optional("gain")) {
    ++given;
    gain.kind = GainSection::Kind::kExplicit;
    gain.value_at = explicit_gain->Locate();
    gain.gain = ReadMatrix(node, "gain", false).value;
  }
  if (given != 1) node.Fail("give exactly one of 'poles', 'lqr' or 'gain'");
  return gain;
}

DesignSection ReadDesign(const ScenarioNode& node) {
  node.ExpectKeys({"method", "type", "controller", "observer", "margin_tolerance",
                   "margin_warning", "backstepping", "input_filter"});
  DesignSection design;
  design.at = node.Locate();
  design.type_at = node.Required("type").Locate();
  const ScenarioNode method = node.Required("method");
  design.method = MethodName{method.AsString(), method.Locate()};
  const std::string type = node.Required("type").AsChoice({"state", "output", "observer"});
  design.type = type == "state"    ? DesignType::kState
                : type == "output" ? DesignType::kOutput
                                   : DesignType::kObserver;
  if (auto controller = node.Optional("controller")) design.controller = ReadGain(*controller);
  if (auto observer = node.Optional("observer")) design.observer = ReadGain(*observer);
  if (design.type != DesignType::kObserver && design.controller.kind == GainSection::Kind::kNone) {
    node.Fail(fmt::format("design type '{}' needs a 'controller' section (poles, lqr or gain)", type));
  }
  if (design.type != DesignType::kState && design.observer.kind == GainSection::Kind::kNone) {
    node.Fail(fmt::format("design type '{}' needs an 'observer' section (poles, lqr or gain)", type));
  }
  if (design.type == DesignType::kObserver && design.controller.kind != GainSection::Kind::kNone) {
    design.controller.at.Fail("an observer design has no controller; remove this section");
  }
  if (design.type == DesignType::kState && design.observer.kind != GainSection::Kind::kNone) {
    design.observer.at.Fail("a state-feedback design has no observer; use type: output");
  }
  if (auto tolerance = node.Optional("margin_tolerance")) {
    design.margin_tolerance = tolerance->AsReal();
    if (design.margin_tolerance <= 0) tolerance->Fail("expected a positive tolerance");
  }
  if (auto warning = node.Optional("margin_warning")) {
    design.margin_warning = warning->AsReal();
    if (design.margin_warning <= 0) warning->Fail("expected a positive threshold");
  }
  if (auto filter = node.Optional("input_filter")) {
    design.input_filter_at = filter->Locate();
    const std::string text = filter->IsScalar() ? filter->AsString() : std::string();
    if (text == "auto" || text == "off") {
      design.input_filter.mode = text == "auto" ? InputFilter::Mode::kAuto : InputFilter::Mode::kOff;
    } else {
      if (!filter->IsScalar()) filter->Fail("expected auto, off, or the filter pole p > 0");
      double pole = 0.0;
      try {
        pole = filter->AsReal();
      } catch (const InputError&) {
        filter->Fail(fmt::format("expected auto, off, or the filter pole p > 0, got '{}'", text));
      }
      if (!(pole > 0.0)) filter->Fail(fmt::format("expected a filter pole p > 0 (x_u' = p (v - x_u)), got {:g}", pole));
      // Far beyond any PDE rate the filter is a stiff copy of its input: −p would dominate ‖A_h‖
      // and the loop's eigenvalue problem without changing the design (p → ∞ is `off`).
      if (pole > 1e6) filter->Fail(fmt::format("a filter pole p = {:g} > 1e6 is no filter at all; use off", pole));
      design.input_filter = {InputFilter::Mode::kPole, pole};
    }
  }
  if (auto backstepping = node.Optional("backstepping")) {
    backstepping->ExpectKeys({"law", "string_damping"});
    design.backstepping.at = backstepping->Locate();
    if (auto law = backstepping->Optional("law")) {
      design.backstepping.law = law->AsChoice({"auto", "transport", "heat", "heat_neumann", "string"});
    }
    if (auto damping = backstepping->Optional("string_damping")) {
      design.backstepping.string_damping = damping->AsReal();
      if (!(design.backstepping.string_damping > 0)) damping->Fail("expected c > 0");
    }
  }
  return design;
}

SimulationSection ReadSimulation(const ScenarioNode& node) {
  node.ExpectKeys({"t_end", "dt_output", "rtol", "atol", "max_step", "integrator", "loop", "input",
                   "disturbance", "initial_profiles", "time_unit"});
  SimulationSection simulation;
  if (auto value = node.Optional("time_unit")) simulation.time_unit = value->AsChoice({"s", "ms", "min", "h", "d", "1"});
  if (auto input = node.Optional("input")) simulation.input_at = input->Locate();
  if (auto disturbance = node.Optional("disturbance")) simulation.disturbance_at = disturbance->Locate();
  const auto positive = [&](const char* key, double* target) {
    if (auto value = node.Optional(key)) {
      *target = value->AsReal();
      if (!(*target > 0)) value->Fail("expected a positive number");
    }
  };
  positive("t_end", &simulation.t_end);
  positive("dt_output", &simulation.dt_output);
  positive("rtol", &simulation.rtol);
  positive("atol", &simulation.atol);
  simulation.max_step_at = node.Locate();
  if (auto value = node.Optional("max_step")) {
    simulation.max_step_at = value->Locate();
    simulation.max_step = value->AsReal();
    if (simulation.max_step < 0) value->Fail("expected a non-negative number (0: no limit)");
  }
  if (simulation.dt_output > simulation.t_end) {
    node.Required("dt_output").Fail("dt_output is larger than t_end");
  }
  if (simulation.t_end / simulation.dt_output > kMaxOutputTimes) {
    (node.Has("dt_output") ? node.Required("dt_output") : node.Required("t_end"))
        .Fail(fmt::format("t_end / dt_output = {:.3g} output times; at most {:.0e} are stored (raise dt_output)",
                          simulation.t_end / simulation.dt_output, kMaxOutputTimes));
  }
  // The stored samples are t = k dt_output, k = 0 … t_end / dt_output, and the last one is t_end:
  // a horizon between two samples has no sample of its own.
  const double intervals = simulation.t_end / simulation.dt_output;
  if (std::abs(intervals - std::round(intervals)) > 1e-9 * intervals) {
    (node.Has("t_end") ? node.Required("t_end") : node.Required("dt_output"))
        .Fail(fmt::format("t_end = {:g} is not a whole number of output intervals dt_output = {:g} ({:.6g} of "
                          "them); the run stores t = k dt_output up to t_end: choose t_end = {:g} or {:g}, or "
                          "another dt_output",
                          simulation.t_end, simulation.dt_output, intervals,
                          std::max(1.0, std::floor(intervals)) * simulation.dt_output,
                          std::ceil(intervals) * simulation.dt_output));
  }
  if (simulation.rtol >= 1.0) {
    node.Required("rtol").Fail(fmt::format("expected a relative tolerance below 1, got {:g}", simulation.rtol));
  }
  simulation.integrator_at = node.Locate();
  if (auto value = node.Optional("integrator")) {
    simulation.integrator_at = value->Locate();
    const std::string name = value->AsChoice({"auto", "bdf", "rk4", "erk", "adams", "characteristic"});
    simulation.integrator = name == "auto"    ? SimulationSection::Integrator::kAuto
                            : name == "bdf"   ? SimulationSection::Integrator::kBdf
                            : name == "rk4"   ? SimulationSection::Integrator::kRk4
                            : name == "erk"   ? SimulationSection::Integrator::kErk
                            : name == "adams" ? SimulationSection::Integrator::kAdams
                                              : SimulationSection::Integrator::kCharacteristic;
  }
  if (auto value = node.Optional("loop")) {
    simulation.loop = value->AsChoice({"closed", "open"}) == "closed" ? SimulationSection::Loop::kClosed
                                                                      : SimulationSection::Loop::kOpen;
  }
  // Expressions are parsed here once, so a malformed one is reported with its file:line.
  const auto checked = [](const ScenarioNode& entry, const char* variable) {
    const std::string text = entry.AsString();
    Expression(text, variable, entry.Location() + ": " + entry.path());
    return text;
  };
  const auto expressions = [&](const char* key, std::vector<std::string>* target) {
    if (auto value = node.Optional(key)) {
      if (value->IsScalar()) {
        target->push_back(checked(*value, "t"));
      } else {
        for (const auto& entry : value->Elements()) target->push_back(checked(entry, "t"));
      }
    }
  };
  expressions("input", &simulation.input);
  expressions("disturbance", &simulation.disturbance);
  if (auto profiles = node.Optional("initial_profiles")) {
    // In x, or x and y on a plate; which one the PDE is is known only once it is discretized
    // (InitialPdeState refuses a y on an interval there).
    for (const auto& [name, value] : profiles->Entries()) {
      const std::string text = value.AsString();
      Expression(text, "x", "y", value.Location() + ": " + value.path());
      simulation.initial_profiles[name] = text;
    }
  }
  return simulation;
}

PerturbSection ReadPerturb(const ScenarioNode& node) {
  node.ExpectKeys({"parameters", "generator_scale"});
  PerturbSection perturb;
  perturb.at = node.Locate();
  if (auto parameters = node.Optional("parameters")) perturb.parameters = parameters->AsRawParameters();
  if (auto scale = node.Optional("generator_scale")) {
    perturb.generator_scale = scale->AsReal();
    if (perturb.generator_scale <= -1) scale->Fail("expected delta > -1 ((1 + delta) A must stay a generator)");
  }
  return perturb;
}

CompareSection ReadCompare(const ScenarioNode& node) {
  node.ExpectKeys({"designs", "margin"});
  CompareSection compare;
  if (auto designs = node.Optional("designs")) {
    compare.designs.clear();
    for (const auto& element : designs->Elements()) {
      MethodName method{element.AsString(), element.Locate()};
      for (const auto& listed : compare.designs) {
        if (listed.name == method.name) element.Fail("this design is listed twice");
      }
      compare.designs.push_back(std::move(method));
    }
    if (compare.designs.empty()) designs->Fail("expected a list of designs (sylvester, backstepping)");
  }
  if (auto margin = node.Optional("margin")) {
    margin->ExpectKeys({"parameter", "max", "tolerance", "enabled"});
    if (auto parameter = margin->Optional("parameter")) {
      compare.margin_parameter = parameter->AsString();
      compare.margin_parameter_at = parameter->Locate();
    }
    if (auto max = margin->Optional("max")) {
      compare.margin_max = max->AsReal();
      if (!(compare.margin_max > 0)) max->Fail("expected a positive bound");
    }
    if (auto tolerance = margin->Optional("tolerance")) {
      compare.margin_tolerance = tolerance->AsReal();
      if (!(compare.margin_tolerance > 0)) tolerance->Fail("expected a positive width");
    }
    if (auto enabled = margin->Optional("enabled")) {
      compare.margin = enabled->AsBoolean();
    }
  }
  return compare;
}

StorageSection ReadStorage(const ScenarioNode& node) {
  node.ExpectKeys({"compression", "profiles", "controller"});
  StorageSection storage;
  if (auto compression = node.Optional("compression")) {
    storage.compression = compression->AsChoice({"deflate", "none"}) == "none" ? StorageSection::Compression::kNone
                                                                              : StorageSection::Compression::kDeflate;
  }
  if (auto profiles = node.Optional("profiles")) {
    profiles->ExpectKeys({"every", "nodes"});
    if (auto every = profiles->Optional("every")) {
      storage.profile_every = every->AsInteger();
      if (storage.profile_every < 1) every->Fail("expected a positive whole number of output rows");
    }
    if (auto nodes = profiles->Optional("nodes")) {
      const std::string text = nodes->AsString();
      if (text == "all") {
        storage.profile_nodes = StorageSection::kAllNodes;
      } else if (text == "none") {
        storage.profile_nodes = StorageSection::kNoNodes;
      } else {
        const bool whole = !text.empty() && text.size() < 19 &&
                           std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
        storage.profile_nodes = whole ? nodes->AsInteger() : 0;
        if (storage.profile_nodes < 2) {
          nodes->Fail(fmt::format("expected all, none, or a node count of at least 2, got '{}'", text));
        }
      }
    }
  }
  if (auto controller = node.Optional("controller")) {
    storage.store_controller = controller->AsChoice({"all", "none"}) == "all";
  }
  return storage;
}

/// Distinct finite frequencies ω ≥ 0 (each exosystem block once).
std::vector<double> ReadFrequencies(const ScenarioNode& node) {
  if (node.IsScalar()) node.Fail("expected a list of frequencies, e.g. [0, 1.5] (0: constants, omega > 0: sinusoids)");
  std::vector<double> frequencies;
  for (const auto& element : node.Elements()) {
    const double omega = element.AsReal();
    if (omega < 0.0) {
      element.Fail(fmt::format("expected a frequency omega >= 0, got {:g} (a sinusoid of frequency omega has "
                               "both +omega and -omega; list omega once)", omega));
    }
    if (omega > 1e8) element.Fail(fmt::format("a frequency of {:.9g} rad/s is beyond any model's bandwidth; at most 1e8", omega));
    for (const double listed : frequencies) {
      if (listed == omega) element.Fail(fmt::format("the frequency {:g} is listed twice", omega + 0.0));
      // Two blocks this close make a nearly double eigenvalue of the internal model, which no
      // input can tell apart (the design would blame a transmission zero).
      if (std::abs(listed - omega) < 1e-6 * std::max(1.0, std::max(listed, omega))) {
        element.Fail(fmt::format("the frequencies {:g} and {:g} are closer than 1e-6 (relative): list one of them",
                                 listed, omega));
      }
    }
    frequencies.push_back(omega);
  }
  if (frequencies.empty()) node.Fail("expected at least one frequency");
  // Each frequency adds its eigenvalues on the imaginary axis to the design's E1; beyond a few
  // dozen, the Π B1 contour quadrature around them needs minutes (35 frequencies: over 3 minutes).
  constexpr std::size_t kMaxFrequencies = 24;
  if (frequencies.size() > kMaxFrequencies) {
    node.Fail(fmt::format("{} frequencies; at most {} are supported (each adds an internal-model block to the "
                          "design)", frequencies.size(), kMaxFrequencies));
  }
  return frequencies;
}

/// `pde_disturbance: {inputs: [k, ...], signals: [d_k(t), ...]}`: PDE inputs (numbered from 1) that
/// the controller leaves alone, each driven by its signal.
void ReadPdeDisturbance(const ScenarioNode& node, RegulationSection* regulation) {
  node.ExpectKeys({"inputs", "signals"});
  const ScenarioNode inputs = node.Required("inputs");
  regulation->pde_disturbance_inputs_at = inputs.Locate();
  const auto elements = inputs.IsScalar() ? std::vector<ScenarioNode>{inputs} : inputs.Elements();
  for (const auto& element : elements) {
    const long long input = element.AsInteger();
    if (input < 1 || input > 1024) {
      element.Fail(fmt::format("expected the number of a PDE input (1 for the first), got {}", input));
    }
    for (const Eigen::Index listed : regulation->pde_disturbance_inputs) {
      if (listed == input - 1) element.Fail(fmt::format("the input {} is listed twice", input));
    }
    regulation->pde_disturbance_inputs.push_back(static_cast<Eigen::Index>(input - 1));
  }
  if (elements.empty()) inputs.Fail("expected at least one PDE input");
  const ScenarioNode signals = node.Required("signals");
  regulation->pde_disturbance_at = signals.Locate();
  for (const auto& entry : signals.IsScalar() ? std::vector<ScenarioNode>{signals} : signals.Elements()) {
    const std::string text = entry.AsString();
    Expression(text, "t", entry.Location() + ": " + entry.path());
    regulation->pde_disturbance.push_back(text);
  }
  if (regulation->pde_disturbance.size() != regulation->pde_disturbance_inputs.size()) {
    signals.Fail(fmt::format("{} signal(s) for {} input(s): one signal d(t) per listed input",
                             regulation->pde_disturbance.size(), regulation->pde_disturbance_inputs.size()));
  }
}

RegulationSection ReadRegulation(const ScenarioNode& node) {
  node.ExpectKeys({"frequencies", "reference", "output", "disturbance", "Bd", "pde_disturbance"});
  RegulationSection regulation;
  regulation.enabled = true;
  regulation.at = node.Locate();
  const ScenarioNode frequencies = node.Required("frequencies");
  regulation.frequencies_at = frequencies.Locate();
  regulation.frequencies = ReadFrequencies(frequencies);
  const auto expressions = [&](const char* key, std::vector<std::string>* target, InputLocation* at) {
    const auto value = node.Optional(key);
    if (!value) return;
    *at = value->Locate();
    const auto add = [target](const ScenarioNode& entry) {
      const std::string text = entry.AsString();
      Expression(text, "t", entry.Location() + ": " + entry.path());
      target->push_back(text);
    };
    if (value->IsScalar()) {
      add(*value);
    } else {
      for (const auto& entry : value->Elements()) add(entry);
    }
  };
  expressions("reference", &regulation.reference, &regulation.reference_at);
  expressions("disturbance", &regulation.disturbance, &regulation.disturbance_at);
  if (auto output = node.Optional("output")) {
    output->ExpectKeys({"G", "H"});
    regulation.G = ReadMatrix(*output, "G", false);
    regulation.H = ReadMatrix(*output, "H", false);
    if (!regulation.G.given() && !regulation.H.given()) {
      output->Fail("expected 'G' and/or 'H' (the regulated output e = G w + H y_pde - r)");
    }
  }
  regulation.Bd = ReadMatrix(node, "Bd", true);
  if (!regulation.disturbance.empty() && !regulation.Bd.given()) {
    node.Required("disturbance").Fail("plant disturbances need 'Bd' (n x number of disturbances): where they enter "
                                      "the plant; a disturbance at the PDE's input is simulation.disturbance");
  }
  if (regulation.Bd.given() && regulation.disturbance.empty()) {
    regulation.Bd.at->Fail("Bd without 'disturbance': give the disturbances d(t) that enter the plant as Bd d");
  }
  if (auto pde = node.Optional("pde_disturbance")) ReadPdeDisturbance(*pde, &regulation);
  return regulation;
}

// `text` for a message: control bytes as '?', at most 60 bytes.
std::string Printable(const std::string& text) {
  std::string shown = text.substr(0, 60);
  for (char& c : shown) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) c = '?';
  }
  return text.size() > 60 ? shown + "..." : shown;
}

// The scenario's name names its default output (out/<name>.h5, out/<name>-compare/): one file
// name, so that no scenario writes outside the output folder.
std::string ReadName(const ScenarioNode& node) {
  const std::string name = node.AsString();
  const auto fail = [&](const std::string& why) {
    node.Fail(fmt::format("name '{}' {}; expected one file name (letters, digits, '.', '_', '-', ...; at most 200 "
                          "bytes, no '/')", Printable(name), why));
  };
  if (name.empty()) fail("is empty");
  if (name.size() > 200) fail(fmt::format("has {} bytes", name.size()));
  if (name == "." || name == "..") fail("is a folder reference");
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\') fail("contains a path separator");
    if (byte < 0x20 || byte == 0x7f) fail("contains a control character");
  }
  return name;
}

Scenario ReadScenario(const ScenarioNode& root) {
  if (root.IsNull()) root.Fail("the scenario file is empty");
  root.ExpectKeys({"name", "description", "plant", "pde", "design", "simulation", "perturb",
                   "compare", "storage", "regulation", "sweep"});
  Scenario scenario;
  scenario.source_name = root.source_name();
  scenario.text = root.source_text();
  if (auto name = root.Optional("name")) scenario.name = ReadName(*name);
  if (auto description = root.Optional("description")) scenario.description = description->AsString();
  scenario.pde = ReadPde(root.Required("pde"));
  if (auto regulation = root.Optional("regulation"); regulation && scenario.pde.role != Role::kActuator) {
    regulation->Fail("regulation is for actuator cascades (pde.role: actuator): through a sensor PDE the "
                     "regulated output is seen only through the sensor");
  }
  if (auto plant = root.Optional("plant"); plant || !root.Has("regulation")) {
    scenario.plant = ReadPlant(root.Required("plant"), scenario.pde.role);
  } else {
    // A PDE alone: the regulation's internal model is the whole ODE part.
    scenario.plant.given = false;
    scenario.plant.at = root.Locate();
  }
  scenario.design = ReadDesign(root.Required("design"));
  const bool actuator = scenario.pde.role == Role::kActuator;
  if (actuator && scenario.design.type == DesignType::kObserver) {
    scenario.design.type_at.Fail(
        "an actuator cascade takes design type 'state' or 'output'; 'observer' is for pde.role: "
        "sensor");
  }
  if (!actuator && scenario.design.type != DesignType::kObserver) {
    scenario.design.type_at.Fail(
        "a sensor cascade takes design type 'observer'");
  }
  if (auto simulation = root.Optional("simulation")) {
    scenario.simulation = ReadSimulation(*simulation);
    // Each cascade has one exogenous signal: the actuator's disturbance on u, the sensor plant's input.
    if (actuator && simulation->Has("input")) {
      simulation->Required("input").Fail("an actuator cascade has no plant input besides the control; "
                                         "use simulation.disturbance (added to u)");
    }
    if (!actuator && simulation->Has("disturbance")) {
      simulation->Required("disturbance").Fail("a sensor cascade's exogenous signal is the plant's input: "
                                               "use simulation.input");
    }
  }
  if (auto perturb = root.Optional("perturb")) scenario.perturb = ReadPerturb(*perturb);
  if (auto compare = root.Optional("compare")) scenario.compare = ReadCompare(*compare);
  if (auto storage = root.Optional("storage")) scenario.storage = ReadStorage(*storage);
  if (auto regulation = root.Optional("regulation")) {
    scenario.regulation = ReadRegulation(*regulation);
  }
  scenario.sweep = root.Optional("sweep");
  return scenario;
}

}  // namespace

const char* ToString(SimulationSection::Integrator integrator) {
  switch (integrator) {
    case SimulationSection::Integrator::kAuto: return "auto";
    case SimulationSection::Integrator::kBdf: return "bdf";
    case SimulationSection::Integrator::kAdams: return "adams";
    case SimulationSection::Integrator::kErk: return "erk";
    case SimulationSection::Integrator::kRk4: return "rk4";
    case SimulationSection::Integrator::kCharacteristic: return "characteristic";
  }
  return "?";
}

Scenario LoadScenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  ScenarioNode root = ScenarioNode::LoadFile(file);
  for (const auto& assignment : overrides) root.Override(assignment);
  return ReadScenario(root);
}

Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  ScenarioNode root = ScenarioNode::LoadString(text, source_name);
  for (const auto& assignment : overrides) root.Override(assignment);
  return ReadScenario(root);
}

}  // namespace pdeode
