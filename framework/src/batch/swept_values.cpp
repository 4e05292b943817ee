// The swept values of a summary as data: a column of numbers is stored and printed as numbers
// (DIR/index.h5, `batch --json`, `report --json`), so a sweep over pde.parameters.a reads back
// as float64 rather than as text to parse. Values are the canonical YAML text of the sweep.

#include <cctype>
#include <cstdlib>
#include <limits>

#include "pdeode/batch/summary.h"
#include "pdeode/scenario/yaml_document.h"

namespace pdeode::batch {

ColumnType SweptColumnType(const std::vector<std::string>& values) {
  if (values.empty()) return ColumnType::kText;
  bool integers = true;
  for (const auto& value : values) {
    if (!IsYamlRealLiteral(value)) return ColumnType::kText;
    integers = integers && IsYamlIntegerLiteral(value);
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
