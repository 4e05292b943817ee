// DIR/summary.csv: writing (atomically) and reading back.

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pdeode/batch/summary.h"
#include "pdeode/core/error.h"
#include "pdeode/core/memory.h"

namespace pdeode::batch {

namespace {

const char* const kIdColumn = "run_id";
const char* const kStatusColumn = "status";
const char* const kMessageColumn = "message";
const char* const kVerificationColumn = "verification";

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i == 0 ? "" : ",") + CsvField(fields[i]);
  return line + "\n";
}

/// Splits CSV text into records of fields (quoted fields may hold commas, quotes and newlines).
/// `lines[i]` is the line number where record i starts.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text, const std::string& name,
                                               std::vector<int>* lines) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false, field_started = false;
  int line = 1, record_line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"' && !field_started) {
      quoted = field_started = true;
    } else if (c == ',') {
      record.push_back(field);
      field.clear();
      field_started = false;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      record.push_back(field);
      records.push_back(record);
      lines->push_back(record_line);
      record.clear();
      field.clear();
      field_started = false;
      record_line = ++line;
    } else {
      field += c;
      field_started = true;
    }
  }
  if (quoted) throw InputError(fmt::format("{}:{}: a quoted field is not closed", name, record_line));
  if (field_started || !record.empty()) {
    record.push_back(field);
    records.push_back(record);
    lines->push_back(record_line);
  }
  return records;
}

std::string FormatMetric(const std::optional<double>& value) {
  return value ? fmt::format("{}", *value) : std::string();
}

}  // namespace

void WriteSummaryCsv(const SummaryTable& table, const std::filesystem::path& file) {
  std::string text;
  std::vector<std::string> header = {kIdColumn};
  header.insert(header.end(), table.key_paths.begin(), table.key_paths.end());
  header.push_back(kStatusColumn);
  header.push_back(kMessageColumn);
  header.push_back(kVerificationColumn);
  header.insert(header.end(), table.metric_names.begin(), table.metric_names.end());
  text += CsvLine(header);
  for (const auto& row : table.rows) {
    std::vector<std::string> fields = {row.id};
    fields.insert(fields.end(), row.values.begin(), row.values.end());
    fields.push_back(row.status);
    fields.push_back(row.message);
    fields.push_back(row.verification);
    for (const auto& metric : row.metrics) fields.push_back(FormatMetric(metric));
    text += CsvLine(fields);
  }
  const auto temporary = std::filesystem::path(file.string() + fmt::format(".tmp-{}", getpid()));
  std::error_code error;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::filesystem::remove(temporary, error);  // a full disk must not keep half a summary
      throw IoError(fmt::format("{}: cannot write ({})", temporary.string(), reason));
    }
  }
  std::filesystem::rename(temporary, file, error);
  if (error) {
    const std::string reason = error.message();
    std::filesystem::remove(temporary, error);
    throw IoError(fmt::format("{}: cannot write ({})", file.string(), reason));
  }
}

SummaryTable ReadSummaryCsv(const std::filesystem::path& file) {
  std::error_code error;
  // A FIFO would block the read forever, a device would not end, a folder reads as empty.
  if (std::filesystem::exists(file, error) && !std::filesystem::is_regular_file(file, error)) {
    throw InputError(fmt::format("{}: not a regular file (a folder, FIFO or device), expected a pdeode batch summary",
                                 file.string()));
  }
  // Read whole and parsed into fields, a summary takes about four times its size in memory.
  const auto size = std::filesystem::file_size(file, error);
  if (!error && size > kMaxSummaryBytes) {
    throw InputError(fmt::format("{}: {:.3g} GB, more than the {:.3g} GB a batch summary may have (10^6 runs of "
                                 "1 kB rows): not a pdeode batch summary, or one to split",
                                 file.string(), static_cast<double>(size) / 1e9,
                                 static_cast<double>(kMaxSummaryBytes) / 1e9));
  }
  if (!error) RefuseBeyondMemory(4.0 * static_cast<double>(size), file.string(), "four times the summary's size");
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("{}: cannot open the summary (written by 'pdeode batch')", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  const std::string name = file.string();
  std::vector<int> lines;
  const auto records = ParseCsv(text.str(), name, &lines);
  if (records.empty())
    throw InputError(fmt::format("{}:1: empty file, expected a pdeode batch summary", name));
  const auto& header = records.front();
  const auto status = std::find(header.begin(), header.end(), kStatusColumn);
  if (header.front() != kIdColumn || status == header.end() || status + 1 == header.end() ||
      *(status + 1) != kMessageColumn) {
    throw InputError(
        fmt::format("{}:1: expected the header 'run_id,<swept keys>,status,message,verification,<metrics>' "
                    "of a pdeode batch summary",
                    name));
  }
  SummaryTable table;
  const auto keys = static_cast<std::size_t>(status - header.begin()) - 1;
  table.key_paths.assign(header.begin() + 1, status);
  // Summaries written before the verification column existed have none.
  const bool verified = status + 2 != header.end() && *(status + 2) == kVerificationColumn;
  const std::size_t first_metric = keys + (verified ? 4 : 3);
  table.metric_names.assign(header.begin() + static_cast<long>(first_metric), header.end());
  for (std::size_t r = 1; r < records.size(); ++r) {
    const auto& fields = records[r];
    if (fields.size() != header.size()) {
      throw InputError(fmt::format("{}:{}: {} fields, expected {} (as in the header)", name, lines[r],
                                   fields.size(), header.size()));
    }
    SummaryTable::Row row;
    row.id = fields[0];
    row.values.assign(fields.begin() + 1, fields.begin() + 1 + static_cast<long>(keys));
    row.status = fields[keys + 1];
    row.message = fields[keys + 2];
    if (verified) row.verification = fields[keys + 3];
    for (std::size_t m = 0; m < table.metric_names.size(); ++m) {
      const std::string& field = fields[first_metric + m];
      if (field.empty()) {
        row.metrics.push_back(std::nullopt);
        continue;
      }
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (end != field.c_str() + field.size()) {
        throw InputError(fmt::format("{}:{}: {}: expected a number, got '{}'", name, lines[r],
                                     table.metric_names[m], field));
      }
      row.metrics.push_back(value);
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace pdeode::batch
