#pragma once
/// @file
/// The strict YAML reader: the one place in pdeode that reads YAML (yaml-cpp).
///
/// A `ScenarioNode` is a YAML node that knows its file, its line and column and its key path
/// (`pde.parameters.a`, `plant.E[1]`), so every error it raises says where and what was expected:
///     scenarios/ex.yaml:12:7: plant.E: row 2 has 2 entries, expected 3
/// Strictness (after Drake's yaml_io): unknown keys, duplicate keys, missing required keys,
/// wrong types, ragged or wrongly sized matrices and non-finite numbers are all errors.

#include <Eigen/Dense>

#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/pde/parameters.h"

namespace YAML {
class Node;
}

namespace pdeode {

/// What the reader accepts at most (docs/scenario-format.md, "Limits"): far above any scenario,
/// low enough that reading one costs bounded memory and time.
inline constexpr std::size_t kMaxScenarioBytes = 1u << 20;   ///< 1 MiB of text
inline constexpr std::size_t kMaxScenarioNodes = 100000;      ///< values, aliases expanded

class ScenarioNode {
 public:
  /// Parses a file. @throws InputError "file:line:col: ..." for syntax errors or a missing file.
  static ScenarioNode LoadFile(const std::filesystem::path& file);
  /// Parses text; `source_name` stands in for the file name in messages.
  static ScenarioNode LoadString(const std::string& text, const std::string& source_name);

  ~ScenarioNode();
  ScenarioNode(const ScenarioNode& other);
  ScenarioNode& operator=(const ScenarioNode& other);

  const std::string& path() const { return path_; }  ///< "" for the document root
  /// "file:line:col".
  std::string Location() const;
  /// This node's place, for errors found after parsing (Fail on it = Fail here).
  InputLocation Locate() const;
  const std::string& source_name() const { return source_->name; }
  const std::string& source_text() const { return source_->text; }

  bool IsMap() const;
  bool IsSequence() const;
  bool IsScalar() const;
  bool IsNull() const;

  // --- maps ---
  /// Fails unless this is a map whose keys are all in `allowed` (and unique).
  void ExpectKeys(std::initializer_list<const char*> allowed) const;
  bool Has(const std::string& key) const;
  /// @throws InputError "missing required key" at this node's location.
  ScenarioNode Required(const std::string& key) const;
  std::optional<ScenarioNode> Optional(const std::string& key) const;
  /// The entries of a map in file order.
  std::vector<std::pair<std::string, ScenarioNode>> Entries() const;

  // --- sequences ---
  std::vector<ScenarioNode> Elements() const;

  // --- scalars ---
  /// The YAML tag: "?" plain, "!" quoted, or an explicit one (tag:yaml.org,2002:str, !custom).
  std::string Tag() const;
  double AsReal() const;         ///< finite; plain (a quoted or tagged-as-text scalar is refused)
  long long AsInteger() const;
  bool AsBoolean() const;
  std::string AsString() const;  ///< any scalar, as written
  /// One of `choices`; the error lists them.
  std::string AsChoice(std::initializer_list<const char*> choices) const;

  // --- numbers in bulk ---
  /// A sequence of finite numbers (a bare number is accepted where at most one entry is
  /// expected). `expected_size` < 0 means any size.
  Eigen::VectorXd AsVector(int expected_size = -1) const;
  /// A sequence of equally long sequences of finite numbers (a single row may be written flat
  /// when `rows` is 1). `rows`/`cols` < 0 mean any.
  Eigen::MatrixXd AsMatrix(int rows = -1, int cols = -1) const;
  /// A map of scalars, converted later by a ParameterSchema.
  std::map<std::string, RawParameter> AsRawParameters() const;

  /// Applies `key.path=value` (value parsed as YAML, so `[1, 2]` is a list) to this document,
  /// creating missing map keys. The strict readers then check it like any other value.
  /// @throws InputError for a malformed assignment or a path through a non-map.
  void Override(const std::string& assignment);

  /// Throws InputError "location: path: message".
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  struct Source {
    std::string name;
    std::string text;
    std::vector<std::string> overridden;  ///< key paths set by Override (located at "--set")
  };
  ScenarioNode(std::shared_ptr<Source> source, const YAML::Node& node, std::string path);
  ScenarioNode Child(const YAML::Node& node, const std::string& path) const;
  std::string Describe() const;  ///< "a map", "a sequence", "a scalar", "null"

  std::shared_ptr<Source> source_;
  std::unique_ptr<YAML::Node> node_;
  std::string path_;
};

/// Whether a plain scalar's text is a YAML 1.2 core-schema integer that fits int64 ("-12").
bool IsYamlIntegerLiteral(const std::string& text);
/// Whether it is a YAML 1.2 float: decimal or exponent notation, or .inf / .nan in YAML's spellings.
bool IsYamlRealLiteral(const std::string& text);

}  // namespace pdeode
