#include "pdeode/batch/canonical_yaml.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace pdeode::batch {

std::string FlowScalar(const std::string& text) {
  // Characters that end or change a plain scalar inside flow collections, or at its start.
  // A scalar spelt as YAML's null reached here quoted (a plain one is a null node, written ~): it
  // stays the string it was.
  const bool null_spelling = text == "null" || text == "Null" || text == "NULL";
  const bool needs_quotes = text.empty() || null_spelling || text.find_first_of(",[]{}#:\"'\n\t\\") != std::string::npos ||
                            text.front() == ' ' || text.back() == ' ' ||
                            std::string("&*!|>%@`?-~").find(text.front()) != std::string::npos;
  // A leading '-' is fine for numbers (-1.5), which are the common case.
  const bool negative_number =
      text.size() > 1 && text.front() == '-' && text.find_first_of(",[]{}#:\"'\n\t\\ ") == std::string::npos;
  // "..." and "---" at the start end or begin a YAML document, wherever they stand.
  const bool document_marker = text.rfind("...", 0) == 0 || text.rfind("---", 0) == 0;
  if (!document_marker && (!needs_quotes || negative_number)) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (c == '\n') {
      quoted += "\\n";
      continue;
    }
    if (c == '\t') {
      quoted += "\\t";
      continue;
    }
    quoted += c;
  }
  return quoted + "\"";
}

std::string CanonicalYaml(const ScenarioNode& node, const std::string& skip_key) {
  if (node.IsNull()) return "~";
  if (node.IsScalar()) return FlowScalar(node.AsString());
  std::string text;
  if (node.IsSequence()) {
    for (const auto& element : node.Elements()) {
      text += (text.empty() ? "" : ", ") + CanonicalYaml(element);
    }
    return "[" + text + "]";
  }
  auto entries = node.Entries();
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [key, value] : entries) {
    if (!skip_key.empty() && key == skip_key) continue;
    text += (text.empty() ? "" : ", ") + FlowScalar(key) + ": " + CanonicalYaml(value);
  }
  return "{" + text + "}";
}

}  // namespace pdeode::batch
