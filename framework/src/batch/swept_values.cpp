// The swept values of a summary as data: a column of numbers is stored and printed as numbers
// (DIR/index.h5, `batch --json`, `report --json`), so a sweep over pde.parameters.a reads back
// as float64 rather than as text to parse. Values are the canonical YAML text of the sweep.

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <limits>
#include <regex>

#include "pdeode/batch/summary.h"

namespace pdeode::batch {

namespace {

bool IsIntegerLiteral(const std::string& value) {
  static const std::regex integer("[-+]?[0-9]+");
  if (!std::regex_match(value, integer)) return false;
  errno = 0;
  (void)std::strtoll(value.c_str(), nullptr, 10);
  return errno != ERANGE;  // beyond int64: a real, as the scenario reader would take it
}

/// A YAML 1.2 float: decimal or exponent notation, or .inf / .nan in the spellings YAML allows.
bool IsRealLiteral(const std::string& value) {
  static const std::regex real("[-+]?([0-9]+(\\.[0-9]*)?|\\.[0-9]+)([eE][-+]?[0-9]+)?");
  static const std::regex special("[-+]?\\.(inf|Inf|INF)|\\.(nan|NaN|NAN)");
  return std::regex_match(value, real) || std::regex_match(value, special);
}

}  // namespace

ColumnType SweptColumnType(const std::vector<std::string>& values) {
  if (values.empty()) return ColumnType::kText;
  bool integers = true;
  for (const auto& value : values) {
    if (!IsRealLiteral(value)) return ColumnType::kText;
    integers = integers && IsIntegerLiteral(value);
  }
  return integers ? ColumnType::kInteger : ColumnType::kReal;
}

std::vector<std::string> SweptColumn(const SummaryTable& table, std::size_t key) {
  std::vector<std::string> values;
  values.reserve(table.rows.size());
  for (const auto& row : table.rows) values.push_back(row.values.at(key));
  return values;
}

long long SweptInteger(const std::string& value) { return std::strtoll(value.c_str(), nullptr, 10); }

double SweptReal(const std::string& value) {
  // strtod does not know YAML's spellings of infinity and NaN.
  const std::size_t dot = value.find('.');
  if (dot != std::string::npos && dot + 1 < value.size() && std::isalpha(static_cast<unsigned char>(value[dot + 1]))) {
    if (value[dot + 1] == 'n' || value[dot + 1] == 'N') return std::numeric_limits<double>::quiet_NaN();
    return value.front() == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  return std::strtod(value.c_str(), nullptr);
}

}  // namespace pdeode::batch
