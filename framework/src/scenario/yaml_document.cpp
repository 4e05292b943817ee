#include "pdeode/scenario/yaml_document.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include "pdeode/core/error.h"
#include "pdeode/core/logging.h"
#include "pdeode/core/spelling.h"

namespace pdeode {

namespace {

std::string JoinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string FormatMark(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) return source;
  return fmt::format("{}:{}:{}", source, mark.line + 1, mark.column + 1);
}

// YAML spellings of non-finite numbers; strtod would accept "inf" and "nan" too.
bool IsNonFiniteSpelling(const std::string& text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* bad : {".inf", "+.inf", "-.inf", ".nan", "inf", "-inf", "+inf", "nan",
                          "infinity", "-infinity"}) {
    if (lower == bad) return true;
  }
  return false;
}

/// Where a syntax error is: yaml-cpp reports an unclosed '[' or '{' where it gave up (the next
/// line, or the end); the opening bracket is where the user must look.
std::string SyntaxErrorPlace(const std::string& text, const std::string& source_name, const YAML::Exception& error) {
  if (error.msg.find("flow not found") == std::string::npos) return FormatMark(source_name, error.mark);
  std::vector<std::pair<int, int>> open;  // (line, column) of each unclosed bracket
  int line = 1, column = 0;
  char quote = 0;
  bool comment = false;
  for (char c : text) {
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') quote = c;
    else if (c == '#') comment = true;
    else if (c == '[' || c == '{') open.emplace_back(line, column);
    else if ((c == ']' || c == '}') && !open.empty()) open.pop_back();
  }
  if (open.empty()) return FormatMark(source_name, error.mark);
  return fmt::format("{}:{}:{}", source_name, open.back().first, open.back().second);
}

/// A hint for the syntax errors whose yaml-cpp message does not say what to change.
std::string SyntaxErrorHint(const std::string& text, const YAML::Exception& error) {
  if (error.mark.is_null()) return "";
  std::size_t start = 0;
  for (int line = 0; line < error.mark.line && start != std::string::npos; ++line) {
    start = text.find('\n', start);
    if (start != std::string::npos) ++start;
  }
  if (start == std::string::npos) return "";
  const std::string line = text.substr(start, text.find('\n', start) - start);
  if (line.find('\t') != std::string::npos) return " (this line has a tab: YAML indents with spaces)";
  if (error.msg == "bad file") return " (nested too deeply, or not YAML text)";
  if (error.msg.find("flow not found") != std::string::npos) return " (this bracket is never closed)";
  return "";
}

/// Refuses a document whose tree, with aliases expanded as every reader walks them, has more than
/// kMaxScenarioNodes nodes; the walk stops at the bound, so a small file of nested aliases
/// (9 levels of 9 references: 9⁹ leaves) costs no more than a large legal one.
void BoundTree(const YAML::Node& root, const std::string& source_name) {
  std::vector<YAML::Node> pending{root};
  std::size_t visited = 0;
  while (!pending.empty()) {
    const YAML::Node node = pending.back();
    pending.pop_back();
    if (++visited > kMaxScenarioNodes) {
      throw InputError(fmt::format(
          "{}: the document has more than {} values (counting every use of an alias); a scenario "
          "is expected to be far smaller",
          source_name, kMaxScenarioNodes));
    }
    if (node.IsSequence()) {
      for (const auto& element : node) pending.push_back(element);
    } else if (node.IsMap()) {
      for (const auto& entry : node) {
        pending.push_back(entry.first);
        pending.push_back(entry.second);
      }
    }
  }
}

YAML::Node LoadOneDocument(const std::string& text, const std::string& source_name) {
  if (text.size() > kMaxScenarioBytes) {
    throw InputError(fmt::format("{}: {} bytes; a scenario is at most {} bytes", source_name, text.size(),
                                 kMaxScenarioBytes));
  }
  std::vector<YAML::Node> documents = YAML::LoadAll(text);
  if (documents.size() > 1) {
    throw InputError(fmt::format("{}: {} YAML documents (separated by '---'); a scenario is one document",
                                 FormatMark(source_name, documents[1].Mark()), documents.size()));
  }
  YAML::Node root = documents.empty() ? YAML::Node() : documents.front();
  BoundTree(root, source_name);
  return root;
}

}  // namespace

ScenarioNode::ScenarioNode(std::shared_ptr<Source> source, const YAML::Node& node,
                           std::string path)
    : source_(std::move(source)), node_(std::make_unique<YAML::Node>(node)), path_(std::move(path)) {}

ScenarioNode::~ScenarioNode() = default;

ScenarioNode::ScenarioNode(const ScenarioNode& other)
    : source_(other.source_), node_(std::make_unique<YAML::Node>(*other.node_)), path_(other.path_) {}

ScenarioNode& ScenarioNode::operator=(const ScenarioNode& other) {
  if (this != &other) {
    source_ = other.source_;
    node_ = std::make_unique<YAML::Node>(*other.node_);
    path_ = other.path_;
  }
  return *this;
}

namespace {

/// Line ends as yaml-cpp reads them: CR LF (Windows) and a lone CR (classic Mac OS, which YAML
/// counts as a line break too) become LF; yaml-cpp took a file of CR-only lines for one line.
std::string WithLfLineEnds(const std::string& text) {
  if (text.find('\r') == std::string::npos) return text;
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\r') {
      out += text[i];
    } else if (i + 1 == text.size() || text[i + 1] != '\n') {
      out += '\n';
    }
  }
  return out;
}

}  // namespace

ScenarioNode ScenarioNode::LoadString(const std::string& raw_text, const std::string& source_name) {
  const std::string text = WithLfLineEnds(raw_text);
  // yaml-cpp reads past a NUL in a comment; YAML allows none, and a batch sends the text to its
  // MPI ranks in NUL-separated fields.
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw InputError(fmt::format("{}:{}: contains a NUL byte; a scenario is YAML text", source_name, line));
  }
  auto source = std::make_shared<Source>(Source{source_name, text, {}});
  try {
    YAML::Node root = LoadOneDocument(text, source_name);
    return ScenarioNode(std::move(source), root, "");
  } catch (const YAML::Exception& error) {
    throw InputError(fmt::format("{}: YAML syntax error: {}{}", SyntaxErrorPlace(text, source_name, error),
                                 error.msg, SyntaxErrorHint(text, error)));
  }
}

namespace {

/// The text of a named pipe (`mkfifo`, or a shell's `<(...)`), at most `limit` + 1 bytes. Opened
/// without blocking: a pipe nobody writes to would otherwise hang in open() without a word, so
/// after a second without data the wait is said.
std::string ReadPipe(const std::filesystem::path& file, std::size_t limit) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("{}: cannot open scenario file ({})", file.string(), std::strerror(errno)));
  std::string text;
  bool said = false;
  char buffer[65536];
  while (text.size() <= limit) {
    pollfd wait{fd, POLLIN, 0};
    const int ready = ::poll(&wait, 1, said ? -1 : 1000);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      GetLogger("pdeode.scenario")->warn("{}: a pipe with no data yet: waiting for a writer (Ctrl-C to stop)",
                                         file.string());
      said = true;
      continue;
    }
    if (ready < 0) break;
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (got <= 0) break;  // the writer closed it
    text.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return text;
}

}  // namespace

ScenarioNode ScenarioNode::LoadFile(const std::filesystem::path& file) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) {
    throw InputError(fmt::format("{}: is a folder, expected a scenario file", file.string()));
  }
  const auto size = std::filesystem::file_size(file, error);
  if (!error && size > kMaxScenarioBytes) {
    throw InputError(fmt::format("{}: {} bytes; a scenario is at most {} bytes", file.string(), size, kMaxScenarioBytes));
  }
  // Read at most one byte more than the limit: a pipe or a device (/dev/zero) has no size to
  // check beforehand, and must not fill the memory.
  std::string text;
  if (std::filesystem::is_fifo(file, error)) {
    text = ReadPipe(file, kMaxScenarioBytes);
  } else {
    std::ifstream stream(file, std::ios::binary);
    if (!stream) {
      throw InputError(fmt::format("{}: cannot open scenario file", file.string()));
    }
    text.assign(kMaxScenarioBytes + 1, '\0');
    stream.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(stream.gcount()));
  }
  if (text.size() > kMaxScenarioBytes) {
    throw InputError(fmt::format("{}: more than {} bytes; a scenario is at most {} bytes", file.string(),
                                 kMaxScenarioBytes, kMaxScenarioBytes));
  }
  return LoadString(text, file.string());
}

ScenarioNode ScenarioNode::Child(const YAML::Node& node, const std::string& path) const {
  return ScenarioNode(source_, node, path);
}

std::string ScenarioNode::Location() const {
  for (const auto& overridden : source_->overridden) {
    const bool inside = path_ == overridden || (path_.size() > overridden.size() &&
                                                path_.compare(0, overridden.size(), overridden) == 0 &&
                                                (path_[overridden.size()] == '.' || path_[overridden.size()] == '['));
    if (inside) return "--set " + overridden;
  }
  return FormatMark(source_->name, node_->Mark());
}

InputLocation ScenarioNode::Locate() const {
  const std::string location = Location();
  // An override's location ("--set key") already names the key.
  if (path_.empty() || location == "--set " + path_) return InputLocation{location};
  return InputLocation{fmt::format("{}: {}", location, path_)};
}

void ScenarioNode::Fail(const std::string& message) const { Locate().Fail(message); }

bool ScenarioNode::IsMap() const { return node_->IsMap(); }
bool ScenarioNode::IsSequence() const { return node_->IsSequence(); }
bool ScenarioNode::IsScalar() const { return node_->IsScalar(); }
bool ScenarioNode::IsNull() const { return !node_->IsDefined() || node_->IsNull(); }

std::string ScenarioNode::Describe() const {
  if (IsNull()) return "nothing";
  if (IsMap()) return "a map";
  if (IsSequence()) return "a sequence";
  return fmt::format("the scalar '{}'", node_->Scalar());
}

std::vector<std::pair<std::string, ScenarioNode>> ScenarioNode::Entries() const {
  if (!IsMap()) Fail(fmt::format("expected a map of keys, got {}", Describe()));
  std::vector<std::pair<std::string, ScenarioNode>> entries;
  std::set<std::string> seen;
  for (const auto& entry : *node_) {
    if (!entry.first.IsScalar()) {
      Child(entry.first, path_).Fail("keys must be plain names");
    }
    const std::string key = entry.first.Scalar();
    if (!seen.insert(key).second) {
      Child(entry.first, JoinKey(path_, key)).Fail("duplicate key");
    }
    entries.emplace_back(key, Child(entry.second, JoinKey(path_, key)));
  }
  return entries;
}

void ScenarioNode::ExpectKeys(std::initializer_list<const char*> allowed) const {
  std::set<std::string> allowed_set(allowed.begin(), allowed.end());
  std::string allowed_text;
  for (const char* key : allowed) allowed_text += (allowed_text.empty() ? "" : ", ") + std::string(key);
  if (!IsMap()) Fail(fmt::format("expected a map with keys {}, got {}", allowed_text, Describe()));
  std::set<std::string> seen;
  for (const auto& entry : *node_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    const ScenarioNode key_node = Child(entry.first, JoinKey(path_, key));
    if (allowed_set.count(key) == 0) {
      key_node.Fail(fmt::format("unknown key{}; expected one of: {}",
                                DidYouMean(key, std::vector<std::string>(allowed.begin(), allowed.end())),
                                allowed_text));
    }
    if (!seen.insert(key).second) key_node.Fail("duplicate key");
  }
}

bool ScenarioNode::Has(const std::string& key) const {
  return IsMap() && (*node_)[key].IsDefined();
}

std::optional<ScenarioNode> ScenarioNode::Optional(const std::string& key) const {
  if (!IsMap()) Fail(fmt::format("expected a map, got {}", Describe()));
  const YAML::Node child = (*node_)[key];
  if (!child.IsDefined()) return std::nullopt;
  return Child(child, JoinKey(path_, key));
}

ScenarioNode ScenarioNode::Required(const std::string& key) const {
  auto child = Optional(key);
  if (!child) Fail(fmt::format("missing required key '{}'", key));
  return *child;
}

std::vector<ScenarioNode> ScenarioNode::Elements() const {
  if (!IsSequence()) Fail(fmt::format("expected a sequence, got {}", Describe()));
  std::vector<ScenarioNode> elements;
  for (std::size_t i = 0; i < node_->size(); ++i) {
    elements.push_back(Child((*node_)[i], fmt::format("{}[{}]", path_, i)));
  }
  return elements;
}

std::string ScenarioNode::Tag() const { return node_->Tag(); }

std::string ScenarioNode::AsString() const {
  if (!IsScalar()) Fail(fmt::format("expected a scalar, got {}", Describe()));
  return node_->Scalar();
}

double ScenarioNode::AsReal() const {
  if (!IsScalar()) Fail(fmt::format("expected a number, got {}", Describe()));
  const std::string& text = node_->Scalar();
  if (auto problem = ScalarTagProblem(Tag(), text, "a number", {"tag:yaml.org,2002:float", "tag:yaml.org,2002:int"});
      !problem.empty()) {
    Fail(problem);
  }
  if (IsNonFiniteSpelling(text)) Fail(fmt::format("expected a finite number, got '{}'", text));
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    Fail(fmt::format("expected a number, got '{}'", text));
  }
  // strtod reports ERANGE for a subnormal too: that is a number; one that underflows to 0 is not
  // what was written.
  if (errno == ERANGE && value == 0.0) {
    Fail(fmt::format("'{}' is smaller than any double (it would be 0): write 0, or a number of at least 1e-307",
                     text));
  }
  if (!std::isfinite(value) || (errno == ERANGE && std::abs(value) >= std::numeric_limits<double>::min())) {
    Fail(fmt::format("expected a finite number, got '{}'", text));
  }
  return value;
}

long long ScenarioNode::AsInteger() const {
  if (!IsScalar()) Fail(fmt::format("expected an integer, got {}", Describe()));
  const std::string& text = node_->Scalar();
  if (auto problem = ScalarTagProblem(Tag(), text, "an integer", {"tag:yaml.org,2002:int"}); !problem.empty()) {
    Fail(problem);
  }
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    Fail(fmt::format("expected an integer, got '{}'", text));
  }
  return value;
}

bool ScenarioNode::AsBoolean() const {
  const std::string text = AsString();
  if (auto problem = ScalarTagProblem(Tag(), text, "true or false", {"tag:yaml.org,2002:bool"}); !problem.empty()) {
    Fail(problem);
  }
  if (text == "true") return true;
  if (text == "false") return false;
  Fail(fmt::format("expected true or false, got '{}'", text));
}

std::string ScenarioNode::AsChoice(std::initializer_list<const char*> choices) const {
  const std::string text = AsString();
  std::string listed;
  for (const char* choice : choices) {
    if (text == choice) return text;
    listed += (listed.empty() ? "" : ", ") + std::string(choice);
  }
  Fail(fmt::format("unknown value '{}'; expected one of: {}", text, listed));
}

Eigen::VectorXd ScenarioNode::AsVector(int expected_size) const {
  Eigen::VectorXd vector;
  if (IsScalar() && expected_size <= 1) {
    vector.resize(1);
    vector(0) = AsReal();
  } else {
    const auto elements = Elements();
    vector.resize(static_cast<Eigen::Index>(elements.size()));
    for (std::size_t i = 0; i < elements.size(); ++i) vector(i) = elements[i].AsReal();
  }
  if (expected_size >= 0 && vector.size() != expected_size) {
    Fail(fmt::format("has {} entries, expected {}", vector.size(), expected_size));
  }
  return vector;
}

Eigen::MatrixXd ScenarioNode::AsMatrix(int rows, int cols) const {
  const auto row_nodes = Elements();
  // A flat list of numbers is one row (only where one row is expected or allowed).
  const bool flat = !row_nodes.empty() && row_nodes.front().IsScalar();
  Eigen::MatrixXd matrix;
  if (flat) {
    if (rows > 1) {
      Fail(fmt::format("expected a {}x{} matrix written as a list of rows, e.g. [[1, 0], [0, 1]]",
                       rows, cols < 0 ? 0 : cols));
    }
    matrix = AsVector(cols).transpose();
  } else {
    const int row_count = static_cast<int>(row_nodes.size());
    if (rows >= 0 && row_count != rows) {
      Fail(fmt::format("has {} rows, expected {}", row_count, rows));
    }
    int col_count = cols;
    for (int i = 0; i < row_count; ++i) {
      const auto entries = row_nodes[i].Elements();
      if (col_count < 0) col_count = static_cast<int>(entries.size());
      if (static_cast<int>(entries.size()) != col_count) {
        row_nodes[i].Fail(fmt::format("row {} has {} entries, expected {}{}", i + 1,
                                      entries.size(), col_count,
                                      cols < 0 ? " (rows must have equal length)" : ""));
      }
      if (i == 0) matrix.resize(row_count, col_count);
      for (int j = 0; j < col_count; ++j) matrix(i, j) = entries[j].AsReal();
    }
    if (row_count == 0) matrix.resize(0, cols < 0 ? 0 : cols);
  }
  if (rows >= 0 && matrix.rows() != rows) {
    Fail(fmt::format("has {} rows, expected {}", matrix.rows(), rows));
  }
  return matrix;
}

void ScenarioNode::Override(const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError(fmt::format("--set '{}': expected key.path=value", assignment));
  }
  const std::string path = assignment.substr(0, equals);
  source_->overridden.push_back(path);
  YAML::Node value;
  try {
    value = LoadOneDocument(assignment.substr(equals + 1), "--set " + path);
  } catch (const YAML::Exception& error) {
    throw InputError(fmt::format("--set '{}': the value is not valid YAML: {}", assignment, error.msg));
  }
  // yaml-cpp nodes are handles: walking with operator[] on copies edits the shared tree.
  YAML::Node current = *node_;
  std::string walked;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw InputError(fmt::format("--set '{}': empty key in '{}'", assignment, path));
    if (current.IsDefined() && !current.IsNull() && !current.IsMap()) {
      throw InputError(fmt::format("--set '{}': '{}' is not a map", assignment, walked));
    }
    walked = walked.empty() ? key : walked + "." + key;
    if (dot == std::string::npos) {
      current[key] = value;
      return;
    }
    YAML::Node next = current[key];
    if (!next.IsDefined() || next.IsNull()) {
      current[key] = YAML::Node(YAML::NodeType::Map);
      next = current[key];
      source_->overridden.push_back(walked);  // created by this --set: errors there name it
    }
    current.reset(next);
    start = dot + 1;
  }
}

std::map<std::string, RawParameter> ScenarioNode::AsRawParameters() const {
  std::map<std::string, RawParameter> raw;
  if (IsNull()) return raw;
  for (const auto& [key, value] : Entries()) {
    if (!value.IsScalar()) value.Fail(fmt::format("expected a single value, got {}", value.Describe()));
    raw[key] = RawParameter{value.AsString(), value.Location(), value.Tag()};
  }
  return raw;
}

bool IsYamlIntegerLiteral(const std::string& text) {
  static const std::regex integer("[-+]?[0-9]+");
  if (!std::regex_match(text, integer)) return false;
  errno = 0;
  (void)std::strtoll(text.c_str(), nullptr, 10);
  return errno != ERANGE;  // beyond int64: a real, as the scenario reader takes it
}

bool IsYamlRealLiteral(const std::string& text) {
  static const std::regex real("[-+]?([0-9]+(\\.[0-9]*)?|\\.[0-9]+)([eE][-+]?[0-9]+)?");
  static const std::regex special("[-+]?\\.(inf|Inf|INF)|\\.(nan|NaN|NAN)");
  return std::regex_match(text, real) || std::regex_match(text, special);
}

}  // namespace pdeode
