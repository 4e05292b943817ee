#include "pdeode/batch/sweep.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "pdeode/batch/canonical_yaml.h"
#include "pdeode/batch/run_id.h"

namespace pdeode::batch {

namespace {

/// The values of one swept key, as canonical YAML texts.
struct SweptKey {
  std::string key_path;
  std::vector<std::string> values;
  ScenarioNode node;
};

/// 12 significant digits, then the shortest text that reads back as that double.
std::string RangeValueText(double value) {
  const double rounded = std::stod(fmt::format("{:.12g}", value));
  return fmt::format("{}", rounded == 0.0 ? 0.0 : rounded);  // no "-0"
}

std::vector<std::string> ExpandRange(const ScenarioNode& range) {
  range.ExpectKeys({"from", "to", "count", "step"});
  const double from = range.Required("from").AsReal();
  const double to = range.Required("to").AsReal();
  const auto count = range.Optional("count");
  const auto step = range.Optional("step");
  if (count.has_value() == step.has_value()) {
    range.Fail("a range takes exactly one of 'count' and 'step' besides 'from' and 'to'");
  }
  std::vector<std::string> values;
  if (count) {
    const long long n = count->AsInteger();
    if (n < 1) count->Fail(fmt::format("expected a count of at least 1, got {}", n));
    if (n == 1 && from != to) count->Fail("a range of count 1 needs from == to");
    if (static_cast<unsigned long long>(n) > kMaxSweepRuns) {
      count->Fail(fmt::format("at most {} values", kMaxSweepRuns));
    }
    for (long long i = 0; i < n; ++i) {
      // The last value is `to` exactly, not from + (n-1) * h with its round-off.
      const double value =
          i == n - 1 ? to : from + (to - from) * static_cast<double>(i) / static_cast<double>(n - 1);
      values.push_back(RangeValueText(value));
    }
    return values;
  }
  const double h = step->AsReal();
  if (h == 0.0) step->Fail("expected a non-zero step");
  if ((to - from) * h < 0.0) {
    step->Fail(fmt::format("a step of {} never goes from {} to {}", h, from, to));
  }
  // Up to `to` inclusive, with a tolerance for the round-off of (to - from) / h.
  const double steps = std::floor((to - from) / h + 1e-9);
  if (steps + 1 > static_cast<double>(kMaxSweepRuns)) {
    step->Fail(fmt::format("this range has more than {} values", kMaxSweepRuns));
  }
  for (long long i = 0; i <= static_cast<long long>(steps); ++i) {
    values.push_back(RangeValueText(from + static_cast<double>(i) * h));
  }
  return values;
}

SweptKey ReadSweptKey(const std::string& key_path, const ScenarioNode& node) {
  SweptKey key{key_path, {}, node};
  if (node.IsMap()) {
    key.values = ExpandRange(node);
  } else if (node.IsSequence()) {
    for (const auto& element : node.Elements()) key.values.push_back(CanonicalYaml(element));
    if (key.values.empty()) node.Fail("expected at least one value");
  } else {
    node.Fail("expected a list of values, e.g. [1, 2], or a range {from, to, count} or {from, to, step}");
  }
  return key;
}

void CheckKeyPath(const std::string& key_path, const ScenarioNode& node,
                  const std::vector<SweptKey>& earlier) {
  const auto bad = [&](const std::string& why) {
    node.Fail(fmt::format("'{}' cannot be swept: {}", key_path, why));
  };
  // Scenario keys are identifiers; '=' in particular would end the key of the `key=value` override.
  const bool plain =
      key_path.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") ==
      std::string::npos;
  if (!plain || key_path.empty() || key_path.front() == '.' || key_path.back() == '.' ||
      key_path.find("..") != std::string::npos) {
    bad("expected a key path like pde.parameters.length");
  }
  if (key_path == "sweep" || key_path.rfind("sweep.", 0) == 0)
    bad("the sweep section is not a scenario value");
  for (const auto& other : earlier) {
    const auto inside = [](const std::string& outer, const std::string& inner) {
      return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
             inner[outer.size()] == '.';
    };
    if (inside(other.key_path, key_path) || inside(key_path, other.key_path)) {
      bad(fmt::format("it overlaps the swept key '{}' ({})", other.key_path, other.node.Location()));
    }
  }
}

std::vector<std::vector<std::size_t>> GridIndices(const std::vector<SweptKey>& keys,
                                                  const ScenarioNode& values) {
  std::size_t total = 1;
  for (const auto& key : keys) {
    if (total > kMaxSweepRuns / key.values.size()) {
      values.Fail(fmt::format("the grid has more than {} runs", kMaxSweepRuns));
    }
    total *= key.values.size();
  }
  std::vector<std::vector<std::size_t>> indices;
  indices.reserve(total);
  std::vector<std::size_t> index(keys.size(), 0);
  for (std::size_t run = 0; run < total; ++run) {
    indices.push_back(index);
    // Odometer with the last key turning fastest.
    for (std::size_t k = keys.size(); k-- > 0;) {
      if (++index[k] < keys[k].values.size()) break;
      index[k] = 0;
    }
  }
  return indices;
}

std::vector<std::vector<std::size_t>> ZipIndices(const std::vector<SweptKey>& keys) {
  const SweptKey& first = keys.front();
  for (const auto& key : keys) {
    if (key.values.size() != first.values.size()) {
      key.node.Fail(fmt::format("zip needs equally many values for every key: {} here, {} for '{}' ({})",
                                key.values.size(), first.values.size(), first.key_path,
                                first.node.Location()));
    }
  }
  std::vector<std::vector<std::size_t>> indices;
  for (std::size_t i = 0; i < first.values.size(); ++i) indices.emplace_back(keys.size(), i);
  return indices;
}

}  // namespace

Sweep ExpandSweep(const ScenarioNode& node) {
  node.ExpectKeys({"mode", "values"});
  Sweep sweep;
  if (auto mode = node.Optional("mode")) {
    sweep.mode = mode->AsChoice({"grid", "zip"}) == "zip" ? SweepMode::kZip : SweepMode::kGrid;
  }
  const ScenarioNode values = node.Required("values");
  if (!values.IsMap()) values.Fail("expected a map from key paths to lists of values or ranges");
  std::vector<SweptKey> keys;
  for (const auto& [key_path, value] : values.Entries()) {
    CheckKeyPath(key_path, value, keys);
    keys.push_back(ReadSweptKey(key_path, value));
    sweep.key_paths.push_back(key_path);
  }
  if (keys.empty()) values.Fail("expected at least one swept key path");

  const auto indices = sweep.mode == SweepMode::kGrid ? GridIndices(keys, values) : ZipIndices(keys);
  std::map<std::string, std::size_t> seen;  // id -> run number, to refuse repeated runs
  for (const auto& index : indices) {
    SweepRun run;
    std::vector<std::pair<std::string, std::string>> pairs;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      run.assignments.push_back({keys[k].key_path, keys[k].values[index[k]]});
      pairs.emplace_back(keys[k].key_path, keys[k].values[index[k]]);
    }
    run.id = StableRunId(pairs);
    const auto [where, fresh] = seen.emplace(run.id, sweep.runs.size());
    if (!fresh) {
      std::string listing;
      for (const auto& assignment : run.assignments) listing += " " + assignment.Override();
      values.Fail(fmt::format("runs {} and {} are the same run ({}): a value is listed twice",
                              where->second + 1, sweep.runs.size() + 1, listing.substr(1)));
    }
    sweep.runs.push_back(std::move(run));
  }
  return sweep;
}

}  // namespace pdeode::batch
