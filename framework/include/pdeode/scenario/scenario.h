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

/// A matrix as read, with the node it came from (for dimension errors found later).
struct MatrixEntry {
  Eigen::MatrixXd value;
  std::optional<ScenarioNode> node;  ///< empty when the key was absent (a default was used)
  /// Throws InputError at the key's location (or at `fallback` when the key was absent).
  [[noreturn]] void Fail(const ScenarioNode& fallback, const std::string& message) const;
};

/// `plant:` — ẇ = Ew + F C_Λ z + J u, y = Gw + H C_Λ z (actuator);
///            ẇ = Ew + F u, ż = Az + B(Gw + Hu), y = C_Λ z + J w (sensor).
struct PlantSection {
  MatrixEntry E, F, G, H, J;
  Eigen::VectorXd initial_state;  ///< `w0`, default zero
  std::optional<ScenarioNode> node;
};

/// `pde:`
struct PdeSection {
  std::string plugin;
  Role role{Role::kActuator};
  int resolution{0};  ///< 0: the plugin's default
  std::vector<std::filesystem::path> plugin_path;  ///< searched after the default path
  std::map<std::string, RawParameter> parameters;
  std::optional<ScenarioNode> node;
};

/// How a gain is chosen: placed poles, LQR weights, or given explicitly.
struct GainSection {
  enum class Kind { kNone, kPoles, kLqr, kExplicit };
  Kind kind{Kind::kNone};
  Eigen::VectorXcd poles;
  Eigen::MatrixXd q, r;     ///< LQR weights
  Eigen::MatrixXd gain;     ///< explicit K (m × n1) or L (n1 × p)
  std::optional<ScenarioNode> node;
};

enum class DesignMethod { kSylvester, kBackstepping };
enum class DesignType { kState, kOutput, kObserver };
const char* ToString(DesignMethod method);
const char* ToString(DesignType type);

/// `design:`
struct DesignSection {
  DesignMethod method{DesignMethod::kSylvester};
  DesignType type{DesignType::kState};
  GainSection controller;  ///< K: E1 + (ΠB1 + J1) K Hurwitz (actuator)
  GainSection observer;    ///< L: E + L G (actuator, output feedback) or E1 + L(C1Π + J1) (sensor)
  double margin_tolerance{1e-8};  ///< a PBH margin below this (relative) refuses the design
  double margin_warning{1e-3};    ///< below this it warns
  std::optional<ScenarioNode> node;
};

struct Scenario {
  std::string source_name;  ///< file name (or the name given to LoadScenarioText)
  std::string text;         ///< the full YAML text (stored in every HDF5 file)
  std::string name;
  std::string description;
  PlantSection plant;
  PdeSection pde;
  DesignSection design;
  std::optional<ScenarioNode> simulation;  ///< read by the simulation layer
  std::optional<ScenarioNode> perturb;
};

/// Reads and checks a scenario file. @throws InputError with file:line:column and key path.
Scenario LoadScenario(const std::filesystem::path& file);
/// The same from text (tests, --set overrides).
Scenario LoadScenarioText(const std::string& text, const std::string& source_name);

}  // namespace pdeode
