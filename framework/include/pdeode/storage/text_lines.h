#pragma once
/// @file
/// Lists of texts stored as one string attribute, a line each (overrides, warnings, findings,
/// target sources, record entries, …: docs/hdf5-layout.md).

#include <sstream>
#include <string>
#include <vector>

namespace pdeode {

inline std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += (text.empty() ? "" : "\n") + line;
  return text;
}

/// The non-empty lines of `text`.
inline std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

}  // namespace pdeode
