#pragma once
/// @file
/// The scenario file: the plant, the PDE, the design (and, later, the simulation). Read strictly
/// by `LoadScenario`; the format is documented in docs/scenario-format.md.
///
/// Dimensions that depend on the PDE (q outputs, m inputs of the plugin) are checked when the
/// problem is assembled (synthesis/problem.h), with the location of the offending key.

#include <Eigen/Dense>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pdeode/pde/operator.h"
#include "pdeode/scenario/yaml_document.h"

namespace pdeode {

/// A matrix as read, with where it was written (for dimension errors found later).
struct MatrixEntry {
  Eigen::MatrixXd value;
  std::optional<InputLocation> at;  ///< empty when the key was absent (a default was used)
  bool given() const { return at.has_value(); }
  /// Throws InputError at the key's location (or at `fallback` when the key was absent).
  [[noreturn]] void Fail(const InputLocation& fallback, const std::string& message) const;
};

/// `plant:` — ẇ = Ew + F C_Λ z + J u, y = Gw + H C_Λ z (actuator);
///            ẇ = Ew + F u, ż = Az + B(Gw + Hu), y = C_Λ z + J w (sensor).
/// Absent (`given` false) only with a `regulation:` section: a PDE alone, whose ODE part is the
/// internal model (docs/regulation.md).
struct PlantSection {
  bool given{true};
  MatrixEntry E, F, G, H, J;
  Eigen::VectorXd initial_state;  ///< `w0`, default zero
  InputLocation at;
};

/// `pde:`
struct PdeSection {
  std::string plugin;
  Role role{Role::kActuator};
  int resolution{0};  ///< 0: the plugin's default
  std::vector<std::filesystem::path> plugin_path;  ///< searched after the default path
  std::map<std::string, RawParameter> parameters;
  InputLocation at;
};

/// How a gain is chosen: placed poles, LQR weights, or given explicitly.
struct GainSection {
  enum class Kind { kNone, kPoles, kLqr, kExplicit };
  Kind kind{Kind::kNone};
  Eigen::VectorXcd poles;
  Eigen::MatrixXd q, r;     ///< LQR weights
  bool q_scaled_identity{false}, r_scaled_identity{false};  ///< given as a number c: c I (q, r are 1 × 1)
  Eigen::MatrixXd gain;     ///< explicit K (m × n1) or L (n1 × p)
  InputLocation at;        ///< the section
  InputLocation value_at;  ///< its `poles`, `lqr.Q` or `gain` key
  InputLocation r_at;      ///< `lqr.R`
};

enum class DesignType { kState, kOutput, kObserver };
const char* ToString(DesignType type);

/// A design method named in the scenario (`design.method`, an entry of `compare.designs`): the
/// name is checked against the registered methods (synthesis/design.h) by the bind step.
struct MethodName {
  std::string name;
  InputLocation at;  ///< where it was written (empty for a default)
};

/// `design.backstepping:` — options of the backstepping laws (framework/.../backstepping.h).
struct BacksteppingSection {
  std::string law{"auto"};     ///< auto | transport | heat | heat_neumann | string
  double string_damping{1.0};  ///< c > 0 of docs/backstepping.md §3a (target w_x(0) = c w_t(0))
  InputLocation at;
};

/// `design:`
/// `design.input_filter` — the first-order filter x_u' = p (v − x_u) of Remark 3.8 in front of an
/// actuator PDE's input (the paper's filter is p = 1): `auto` inserts it, with p = 1, exactly when
/// the plugin declares the input not admissible; `off` never; a number p > 0 always. Applies to
/// the Sylvester designs (backstepping acts on the input directly).
struct InputFilter {
  enum class Mode { kAuto, kOff, kPole };
  Mode mode{Mode::kAuto};
  double pole{1.0};
};

struct DesignSection {
  MethodName method{"sylvester", {}};
  DesignType type{DesignType::kState};
  GainSection controller;  ///< K: E1 + (ΠB1 + J1) K Hurwitz (actuator)
  GainSection observer;    ///< L: E + L G (actuator, output feedback) or E1 + L(C1Π + J1) (sensor)
  double margin_tolerance{1e-8};  ///< a PBH margin below this (relative) refuses the design
  double margin_warning{1e-3};    ///< below this it warns
  BacksteppingSection backstepping;
  InputFilter input_filter;
  InputLocation at;
  InputLocation type_at;
  InputLocation input_filter_at;
};

/// The most output times a run stores (t_end / dt_output): a bound on the rows of a run file.
inline constexpr double kMaxOutputTimes = 1e7;

/// `simulation:` — how `pdeode run` integrates the closed loop.
struct SimulationSection {
  enum class Integrator { kAuto, kBdf, kRk4, kErk, kAdams, kCharacteristic };
  enum class Loop { kClosed, kOpen };
  double t_end{20.0};
  double dt_output{0.05};
  double rtol{1e-8};
  double atol{1e-10};
  double max_step{0.0};  ///< 0: no limit
  Integrator integrator{Integrator::kAuto};
  Loop loop{Loop::kClosed};
  std::vector<std::string> input;        ///< sensor: plant input u(t), one expression per column of F
  std::vector<std::string> disturbance;  ///< actuator: added to the control u(t)
  std::map<std::string, std::string> initial_profiles;  ///< profile name → expression in x
  /// `time_unit`: the unit of t in the run file (CF `units` of /trajectory/t): s, ms, min, h, d,
  /// or 1 for a nondimensional time. It names what t_end and dt_output count; nothing is scaled.
  std::string time_unit{"s"};
  InputLocation input_at, disturbance_at;  ///< `simulation.input`, `simulation.disturbance`
  InputLocation integrator_at;             ///< `simulation.integrator` (or the section when absent)
  InputLocation max_step_at;               ///< `simulation.max_step` (or the section when absent)
};
const char* ToString(SimulationSection::Integrator integrator);

/// `perturb:` — the simulated PDE differs from the designed-for one (Theorems 3.4 and 3.7).
struct PerturbSection {
  std::map<std::string, RawParameter> parameters;  ///< plugin parameters overridden in simulation
  double generator_scale{0.0};                      ///< δ: A_h ← (1 + δ) A_h
  InputLocation at;
};

/// `storage:` — how a run file stores its trajectory (docs/hdf5-layout.md).
struct StorageSection {
  /// `none` (default): uncompressed, written at no measurable cost; `deflate`: byte shuffle +
  /// deflate level 1 (20 % smaller and 20 % faster than deflate alone on Example 5.1's profiles),
  /// files 1.5 to 1.7 times smaller for about twice the integration's CPU time (docs/integrators.md).
  enum class Compression { kDeflate, kNone };
  Compression compression{Compression::kNone};
  /// `profiles.every`: the PDE profiles are stored at every k-th output row (t, w, u, y at all).
  long long profile_every{1};
  /// `profiles.nodes`: `all` (0), `none` (−1), or a count c ≥ 2: every s-th node with
  /// s = ⌈(M − 1)/(c − 1)⌉ of the plugin's M nodes, and always the last one.
  long long profile_nodes{0};
  static constexpr long long kAllNodes = 0;
  static constexpr long long kNoNodes = -1;
  /// `controller`: `all` stores the output-feedback controller's state (its copy of the discrete
  /// cascade, as many values a row as the PDE has states) at every output row; `none` does not.
  bool store_controller{true};
};

/// `compare:` — what `pdeode compare` runs and how it measures robustness.
struct CompareSection {
  std::vector<MethodName> designs{{"sylvester", {}}, {"backstepping", {}}};
  /// The perturbation family of the robustness margin: `generator_scale` (A_h ← (1 + δ) A_h) or
  /// the name of a numeric plugin parameter p (p ← p₀ (1 + δ)).
  std::string margin_parameter{"generator_scale"};
  double margin_max{10.0};        ///< search δ ∈ (−min(1, max), max)
  double margin_tolerance{1e-3};  ///< bisection stops at this width (absolute, in δ)
  bool margin{true};              ///< false: skip the search
  InputLocation margin_parameter_at;  ///< `compare.margin.parameter` (empty: the default)
};

/// `regulation:` — output regulation (docs/regulation.md): the regulated output
/// e = G_r w + H_r C_Λ z − r(t) is driven to zero for every reference and disturbance generated by
/// an exosystem with the listed frequencies, by an internal model η' = G1 η + G2 e appended to the
/// plant before the design (synthesis/regulation.h). Actuator cascades only.
struct RegulationSection {
  bool enabled{false};
  std::vector<double> frequencies;       ///< ω_k ≥ 0, distinct: 0 for constants, ω for sinusoids
  std::vector<std::string> reference;    ///< r(t), one expression per regulated output (missing: 0)
  MatrixEntry G, H;                      ///< `output.G` (p_r × n), `output.H` (p_r × q); default plant.G, plant.H
  std::vector<std::string> disturbance;  ///< plant disturbances d(t), entering as Bd d
  MatrixEntry Bd;                        ///< n × (number of disturbances)
  /// `pde_disturbance`: PDE inputs the controller does not drive (0-based here, numbered from 1 in
  /// the file) and the signals d_z(t) that drive them; the design sees the PDE through the others.
  std::vector<Eigen::Index> pde_disturbance_inputs;
  std::vector<std::string> pde_disturbance;
  InputLocation at, frequencies_at, reference_at, disturbance_at, pde_disturbance_at, pde_disturbance_inputs_at;
};

struct Scenario {
  std::string source_name;  ///< file name (or the name given to LoadScenarioText)
  std::string text;         ///< the full YAML text (stored in every HDF5 file)
  std::string name;
  std::string description;
  PlantSection plant;
  PdeSection pde;
  DesignSection design;
  SimulationSection simulation;
  PerturbSection perturb;
  CompareSection compare;
  StorageSection storage;
  RegulationSection regulation;
  /// `sweep:` as written; interpreted by the batch runner (pdeode/batch), ignored by one run.
  std::optional<ScenarioNode> sweep;
};

/// Reads and checks a scenario file. @throws InputError with file:line:column and key path.
/// `overrides` are `key.path=value` assignments (from `--set`) applied to the YAML first; each
/// key path must exist in the file or be a valid key of its section.
Scenario LoadScenario(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides = {});
/// The same from text (tests).
Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<std::string>& overrides = {});

}  // namespace pdeode
