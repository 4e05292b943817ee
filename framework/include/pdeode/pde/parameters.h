#pragma once
/// @file
/// The parameter schema a plugin publishes, and strict validation of user values against it.
///
/// Values arrive as text with a location (a YAML scalar with its file:line, or a `--set k=v` from
/// the command line) and are converted by the declared type here, so a scenario file and the
/// command line obey exactly the same rules. An unknown key, a wrong type, a value out of range
/// or an expression that does not parse is an InputError naming the plugin and the key path.

#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace pdeode {

enum class ParameterType {
  kReal,        ///< a finite double
  kInteger,     ///< an integer
  kBoolean,     ///< true / false
  kChoice,      ///< one of a published list of names
  kExpression,  ///< a muparser expression in x (a constant is an expression too)
};

/// "real", "integer", ...: the names used in messages and in `pdeode plugins --verbose`.
const char* ToString(ParameterType type);

using ParameterValue = std::variant<double, long long, bool, std::string>;

/// A real parameter is 0 or of a magnitude in [kMinParameterMagnitude, kMaxParameterMagnitude]
/// (checked before the schema's range): beyond, it is a unit mistake, and a plugin's numerics leave
/// double precision (a length of 1e-300 has h² = 0).
inline constexpr double kMinParameterMagnitude = 1e-30;
inline constexpr double kMaxParameterMagnitude = 1e30;

/// One entry of a schema: the analogue of MOOSE's addParam / Drake's DeclareNumericParameter.
struct ParameterSpec {
  std::string name;
  ParameterType type{ParameterType::kReal};
  ParameterValue default_value;       ///< every parameter has a default
  std::optional<double> minimum;      ///< for real / integer
  std::optional<double> maximum;
  bool minimum_exclusive{false};      ///< (min, ...] instead of [min, ...]
  std::vector<std::string> choices;   ///< for kChoice
  std::string unit;                   ///< e.g. "m", "1/s", "" for dimensionless
  std::string doc;                    ///< one line

  /// "[0, inf)", "(0, 10]", "dirichlet|neumann|robin", "any": for messages and listings.
  std::string AllowedText() const;
  /// The default rendered as text.
  std::string DefaultText() const;
};

/// The allowed values of a real or integer parameter, by name:
/// `Range::Above(0.0)` is (0, inf), `Range::AtLeast(0.0)` [0, inf), `Range::Between(1, 50)`
/// [1, 50], `Range::AboveUpTo(0, 100)` (0, 100], `Range::AtMost(1)` (-inf, 1], `Range::Any()`.
struct Range {
  std::optional<double> minimum;
  std::optional<double> maximum;
  bool minimum_exclusive{false};

  static Range Any() { return {}; }
  static Range AtLeast(double low) { return {low, std::nullopt, false}; }
  static Range Above(double low) { return {low, std::nullopt, true}; }
  static Range AtMost(double high) { return {std::nullopt, high, false}; }
  static Range Between(double low, double high) { return {low, high, false}; }
  static Range AboveUpTo(double low, double high) { return {low, high, true}; }
};

/// The ordered list of parameters of one plugin.
class ParameterSchema {
 public:
  ParameterSchema& AddReal(std::string name, double default_value, std::string unit,
                           std::string doc, Range range = Range::Any());
  ParameterSchema& AddInteger(std::string name, long long default_value, std::string doc,
                              Range range = Range::Any());
  ParameterSchema& AddBoolean(std::string name, bool default_value, std::string doc);
  ParameterSchema& AddChoice(std::string name, std::string default_value,
                             std::vector<std::string> choices, std::string doc);
  ParameterSchema& AddExpression(std::string name, std::string default_value, std::string unit,
                                 std::string doc);

  const std::vector<ParameterSpec>& specs() const { return specs_; }
  const ParameterSpec* Find(const std::string& name) const;

 private:
  ParameterSchema& Add(ParameterSpec spec);
  std::vector<ParameterSpec> specs_;
};

/// A user-supplied value before validation.
struct RawParameter {
  std::string text;      ///< the scalar as written
  std::string location;  ///< "scenario.yaml:12:5" or "--set"; may be empty
  /// How a YAML file wrote it: "!" quoted (a string, never a number), a tag such as
  /// "tag:yaml.org,2002:str", or empty for a plain scalar or text from the command line.
  std::string tag{};
};

/// Why a scalar written with `tag` (RawParameter::tag, a YAML node's tag) cannot be read as
/// `expected` ("a number", "an integer", "true or false"), or empty when it can: a quoted scalar
/// is a string, and a tag other than YAML's own for that kind makes it something else.
std::string ScalarTagProblem(const std::string& tag, const std::string& text, const char* expected,
                             std::initializer_list<const char*> accepted_tags);

/// Validated values, one per schema entry (defaults filled in). Typed getters demand that the
/// name exists with that type: asking for an undeclared name is a bug in the plugin.
class ParameterSet {
 public:
  double GetReal(const std::string& name) const;
  long long GetInteger(const std::string& name) const;
  bool GetBoolean(const std::string& name) const;
  const std::string& GetString(const std::string& name) const;  ///< choice or expression
  /// True if the user gave this value (false when the default was taken).
  bool IsSet(const std::string& name) const;

  const std::map<std::string, ParameterValue>& values() const { return values_; }
  void Set(const std::string& name, ParameterValue value, bool user_given);

  /// Where the values were given, for a plugin's own messages: `Key("a")` is "pde.parameters.a"
  /// for the designed-for PDE, "perturb.parameters.a" for a perturbed one.
  std::string Key(const std::string& name) const { return key_path_ + "." + name; }
  void SetKeyPath(std::string key_path) { key_path_ = std::move(key_path); }

 private:
  std::string key_path_{"pde.parameters"};
  std::map<std::string, ParameterValue> values_;
  std::map<std::string, bool> user_given_;
};

/// Checks `raw` against `schema` and returns the complete set.
/// @param plugin     plugin name, for messages
/// @param key_path   where the values live, for messages (e.g. "pde.parameters")
/// @throws InputError naming plugin, key path and location for an unknown key, a wrong type,
///         an out-of-range value, an unknown choice or an expression that does not parse.
ParameterSet ValidateParameters(const ParameterSchema& schema,
                                const std::map<std::string, RawParameter>& raw,
                                const std::string& plugin, const std::string& key_path);

/// Renders a value as text (for listings and HDF5 attributes).
std::string ToString(const ParameterValue& value);

}  // namespace pdeode
