#include "pdeode/pde/parameters.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "pdeode/core/error.h"
#include "pdeode/core/expression.h"
#include "pdeode/core/spelling.h"

namespace pdeode {

const char* ToString(ParameterType type) {
  switch (type) {
    case ParameterType::kReal: return "real";
    case ParameterType::kInteger: return "integer";
    case ParameterType::kBoolean: return "boolean";
    case ParameterType::kChoice: return "choice";
    case ParameterType::kExpression: return "expression in x";
  }
  return "?";
}

std::string ToString(const ParameterValue& value) {
  if (const auto* real = std::get_if<double>(&value)) return fmt::format("{:g}", *real);
  if (const auto* integer = std::get_if<long long>(&value)) return std::to_string(*integer);
  if (const auto* boolean = std::get_if<bool>(&value)) return *boolean ? "true" : "false";
  return std::get<std::string>(value);
}

std::string ParameterSpec::AllowedText() const {
  if (type == ParameterType::kChoice) {
    std::string joined;
    for (const auto& choice : choices) joined += (joined.empty() ? "" : "|") + choice;
    return joined;
  }
  if (type == ParameterType::kBoolean) return "true|false";
  if (type == ParameterType::kExpression) return "expression in x";
  if (!minimum && !maximum) return "any";
  const std::string low = minimum ? fmt::format("{:g}", *minimum) : "-inf";
  const std::string high = maximum ? fmt::format("{:g}", *maximum) : "inf";
  return fmt::format("{}{}, {}{}", minimum && !minimum_exclusive ? "[" : "(", low, high,
                     maximum ? "]" : ")");
}

std::string ParameterSpec::DefaultText() const { return ToString(default_value); }

ParameterSchema& ParameterSchema::Add(ParameterSpec spec) {
  // Plugin code calls the schema and parameter API: its mistakes are plugin errors that the host
  // reports by the plugin's name (plugin/registry.cpp), never an abort of the host.
  if (Find(spec.name) != nullptr) {
    throw PluginError(fmt::format("the schema declares parameter '{}' twice", spec.name));
  }
  specs_.push_back(std::move(spec));
  return *this;
}

ParameterSchema& ParameterSchema::AddReal(std::string name, double default_value,
                                          std::string unit, std::string doc, Range range) {
  ParameterSpec spec;
  spec.name = std::move(name);
  spec.type = ParameterType::kReal;
  spec.default_value = default_value;
  spec.minimum = range.minimum;
  spec.maximum = range.maximum;
  spec.minimum_exclusive = range.minimum_exclusive;
  spec.unit = std::move(unit);
  spec.doc = std::move(doc);
  return Add(std::move(spec));
}

ParameterSchema& ParameterSchema::AddInteger(std::string name, long long default_value,
                                             std::string doc, Range range) {
  ParameterSpec spec;
  spec.name = std::move(name);
  spec.type = ParameterType::kInteger;
  spec.default_value = default_value;
  spec.minimum = range.minimum;
  spec.maximum = range.maximum;
  spec.minimum_exclusive = range.minimum_exclusive;
  spec.doc = std::move(doc);
  return Add(std::move(spec));
}

ParameterSchema& ParameterSchema::AddBoolean(std::string name, bool default_value,
                                             std::string doc) {
  ParameterSpec spec;
  spec.name = std::move(name);
  spec.type = ParameterType::kBoolean;
  spec.default_value = default_value;
  spec.doc = std::move(doc);
  return Add(std::move(spec));
}

ParameterSchema& ParameterSchema::AddChoice(std::string name, std::string default_value,
                                            std::vector<std::string> choices, std::string doc) {
  ParameterSpec spec;
  spec.name = std::move(name);
  spec.type = ParameterType::kChoice;
  spec.default_value = std::move(default_value);
  spec.choices = std::move(choices);
  spec.doc = std::move(doc);
  return Add(std::move(spec));
}

ParameterSchema& ParameterSchema::AddExpression(std::string name, std::string default_value,
                                                std::string unit, std::string doc) {
  ParameterSpec spec;
  spec.name = std::move(name);
  spec.type = ParameterType::kExpression;
  spec.default_value = std::move(default_value);
  spec.unit = std::move(unit);
  spec.doc = std::move(doc);
  return Add(std::move(spec));
}

const ParameterSpec* ParameterSchema::Find(const std::string& name) const {
  for (const auto& spec : specs_) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

std::string ScalarTagProblem(const std::string& tag, const std::string& text, const char* expected,
                             std::initializer_list<const char*> accepted_tags) {
  if (tag.empty() || tag == "?") return {};  // plain: its text decides
  for (const char* accepted : accepted_tags) {
    if (tag == accepted) return {};
  }
  if (tag == "!") {
    return fmt::format("expected {}, got the quoted string \"{}\" (a quoted scalar is text: write it without quotes)",
                       expected, text);
  }
  const std::string shown = tag.rfind("tag:yaml.org,2002:", 0) == 0 ? "!!" + tag.substr(18) : tag;
  return fmt::format("expected {}, got '{}' tagged {} (leave the tag out)", expected, text, shown);
}

namespace {

const ParameterValue& Lookup(const std::map<std::string, ParameterValue>& values,
                             const std::string& name) {
  const auto it = values.find(name);
  if (it == values.end()) throw PluginError(fmt::format("parameter '{}' is read but not declared in the schema", name));
  return it->second;
}

template <typename T>
const T& GetAs(const std::map<std::string, ParameterValue>& values, const std::string& name) {
  const auto* typed = std::get_if<T>(&Lookup(values, name));
  if (typed == nullptr) throw PluginError(fmt::format("parameter '{}' is read with a type other than its schema's", name));
  return *typed;
}

constexpr const char* kYamlFloat = "tag:yaml.org,2002:float";
constexpr const char* kYamlInt = "tag:yaml.org,2002:int";
constexpr const char* kYamlBool = "tag:yaml.org,2002:bool";

bool ParseReal(const std::string& text, double* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return false;
  // ERANGE: an overflow (inf), an underflow to 0 (not what was written), or a subnormal (a number).
  if (errno == ERANGE && (value == 0.0 || std::abs(value) >= std::numeric_limits<double>::min())) return false;
  *out = value;
  return true;
}

bool ParseInteger(const std::string& text, long long* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE) return false;
  *out = value;
  return true;
}

std::string Where(const std::string& plugin, const std::string& key_path,
                  const std::string& name, const RawParameter& raw) {
  std::string where = fmt::format("{}.{} (plugin '{}')", key_path, name, plugin);
  if (!raw.location.empty()) where = raw.location + ": " + where;
  return where;
}

void CheckRange(const ParameterSpec& spec, double value, const std::string& where) {
  const bool below = spec.minimum && (spec.minimum_exclusive ? value <= *spec.minimum
                                                             : value < *spec.minimum);
  const bool above = spec.maximum && value > *spec.maximum;
  if (below || above) {
    throw InputError(fmt::format("{}: value {:g} is out of range; expected {} {}", where, value,
                                 spec.AllowedText(), spec.unit.empty() ? "" : "[" + spec.unit + "]"));
  }
}

ParameterValue Convert(const ParameterSpec& spec, const RawParameter& raw,
                       const std::string& where) {
  switch (spec.type) {
    case ParameterType::kReal: {
      if (auto problem = ScalarTagProblem(raw.tag, raw.text, "a real number", {kYamlFloat, kYamlInt}); !problem.empty()) {
        throw InputError(fmt::format("{}: {}", where, problem));
      }
      double value = 0;
      if (!ParseReal(raw.text, &value)) {
        throw InputError(fmt::format("{}: expected a real number, got '{}'", where, raw.text));
      }
      if (!std::isfinite(value)) {
        throw InputError(fmt::format("{}: expected a finite number, got '{}'", where, raw.text));
      }
      // A physical parameter beyond these magnitudes is a unit mistake, and the plugins' numerics
      // (h², its eigenvalues, G(s)) leave double precision long before the schema's range ends.
      if (value != 0.0 && !(std::abs(value) >= kMinParameterMagnitude && std::abs(value) <= kMaxParameterMagnitude)) {
        throw InputError(fmt::format("{}: {:g} is outside the magnitudes pdeode computes with, 0 or {:g} to {:g} "
                                     "(rescale the units of length or time)",
                                     where, value, kMinParameterMagnitude, kMaxParameterMagnitude));
      }
      CheckRange(spec, value, where);
      return value;
    }
    case ParameterType::kInteger: {
      if (auto problem = ScalarTagProblem(raw.tag, raw.text, "an integer", {kYamlInt}); !problem.empty()) {
        throw InputError(fmt::format("{}: {}", where, problem));
      }
      long long value = 0;
      if (!ParseInteger(raw.text, &value)) {
        throw InputError(fmt::format("{}: expected an integer, got '{}'", where, raw.text));
      }
      CheckRange(spec, static_cast<double>(value), where);
      return value;
    }
    case ParameterType::kBoolean: {
      if (auto problem = ScalarTagProblem(raw.tag, raw.text, "true or false", {kYamlBool}); !problem.empty()) {
        throw InputError(fmt::format("{}: {}", where, problem));
      }
      if (raw.text == "true") return true;
      if (raw.text == "false") return false;
      throw InputError(fmt::format("{}: expected true or false, got '{}'", where, raw.text));
    }
    case ParameterType::kChoice: {
      for (const auto& choice : spec.choices) {
        if (raw.text == choice) return raw.text;
      }
      throw InputError(fmt::format("{}: unknown value '{}'; expected one of {}", where,
                                   raw.text, spec.AllowedText()));
    }
    case ParameterType::kExpression: {
      Expression parsed(raw.text, "x", where);  // throws with the parser's message
      (void)parsed;
      return raw.text;
    }
  }
  PDEODE_DEMAND(false);
}

}  // namespace

double ParameterSet::GetReal(const std::string& name) const {
  return GetAs<double>(values_, name);
}
long long ParameterSet::GetInteger(const std::string& name) const {
  return GetAs<long long>(values_, name);
}
bool ParameterSet::GetBoolean(const std::string& name) const {
  return GetAs<bool>(values_, name);
}
const std::string& ParameterSet::GetString(const std::string& name) const {
  return GetAs<std::string>(values_, name);
}
bool ParameterSet::IsSet(const std::string& name) const {
  const auto it = user_given_.find(name);
  if (it == user_given_.end()) throw PluginError(fmt::format("parameter '{}' is asked about but not declared", name));
  return it->second;
}
void ParameterSet::Set(const std::string& name, ParameterValue value, bool user_given) {
  values_[name] = std::move(value);
  user_given_[name] = user_given;
}

ParameterSet ValidateParameters(const ParameterSchema& schema,
                                const std::map<std::string, RawParameter>& raw,
                                const std::string& plugin, const std::string& key_path) {
  for (const auto& [name, value] : raw) {
    if (schema.Find(name) == nullptr) {
      std::string known;
      std::vector<std::string> names;
      for (const auto& spec : schema.specs()) {
        known += (known.empty() ? "" : ", ") + spec.name;
        names.push_back(spec.name);
      }
      throw InputError(fmt::format("{}: unknown parameter{}; accepted: {}",
                                   Where(plugin, key_path, name, value), DidYouMean(name, names), known));
    }
  }
  ParameterSet result;
  result.SetKeyPath(key_path);
  for (const auto& spec : schema.specs()) {
    const auto it = raw.find(spec.name);
    if (it == raw.end()) {
      result.Set(spec.name, spec.default_value, false);
    } else {
      result.Set(spec.name, Convert(spec, it->second, Where(plugin, key_path, spec.name, it->second)),
                 true);
    }
  }
  return result;
}

}  // namespace pdeode
