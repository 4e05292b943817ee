// `pdeode report DIR [--x key.path --y metric] [-o plot.png] [--json]`: the summary of a batch as
// an aligned table (or one JSON object), and a metric drawn against a swept key
// (tools/plot_report.py, matplotlib).

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "json_summary.h"
#include "pdeode/batch/summary.h"
#include "pdeode/core/error.h"
#include "plot_script.h"

namespace pdeode::cli {

namespace {

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::string Cell(const std::optional<double>& value) { return value ? fmt::format("{:.6g}", *value) : "-"; }

void PrintTable(const batch::SummaryTable& table) {
  std::vector<std::string> header = table.key_paths;
  header.push_back("status");
  header.insert(header.end(), table.metric_names.begin(), table.metric_names.end());
  header.push_back("run_id");
  std::vector<std::vector<std::string>> cells;
  for (const auto& row : table.rows) {
    std::vector<std::string> line = row.values;
    line.push_back(row.status);
    for (const auto& metric : row.metrics) line.push_back(Cell(metric));
    line.push_back(row.id);
    cells.push_back(std::move(line));
  }
  std::vector<std::size_t> widths;
  for (const auto& name : header) widths.push_back(name.size());
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], line[c].size());
  }
  const auto print = [&](const std::vector<std::string>& line) {
    std::string text;
    for (std::size_t c = 0; c < line.size(); ++c) {
      // Numbers read best right-aligned; names, values and ids left-aligned.
      const bool metric = c > table.key_paths.size() && c + 1 < line.size();
      text += (c == 0 ? "" : "  ") + (metric ? fmt::format("{:>{}}", line[c], widths[c])
                                             : fmt::format("{:<{}}", line[c], widths[c]));
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    std::printf("%s\n", text.c_str());
  };
  print(header);
  for (const auto& line : cells) print(line);
  bool heading = false;
  for (const auto& row : table.rows) {
    if (row.status == "complete") continue;
    if (!heading) std::printf("\nnot complete:\n");
    heading = true;
    std::printf("  %s: %s%s%s\n", row.id.c_str(), row.status.c_str(), row.message.empty() ? "" : ": ",
                row.message.c_str());
  }
}

}  // namespace

CommandAction AddReportCommand(CLI::App& app, HostContext& /*context*/) {
  struct Options {
    std::string directory;
    std::string x, y;
    std::string output;
    bool json{false};
  };
  auto options = std::make_shared<Options>();
  auto* command = app.add_subcommand(
      "report",
      "print the summary of a batch (DIR/summary.csv, written by 'pdeode batch') as a table; "
      "with --x and --y, also plot a metric against a swept key (PNG, needs python3-matplotlib)");
  command->add_option("dir", options->directory, "the batch's output folder (or its summary.csv)")
      ->required();
  auto* x = command->add_option("--x", options->x,
                                "swept key path for the horizontal axis, e.g. pde.parameters.length");
  auto* y = command->add_option("--y", options->y, "metric for the vertical axis, e.g. decay_rate_spectrum (docs/metrics.md)");
  x->needs(y);
  y->needs(x);
  command->add_option("-o,--output", options->output, "PNG to write (default DIR/<metric>_vs_<key>.png)");
  command->add_flag("--json", options->json,
                    "print the table's rows (swept values, status, metrics) as one JSON object instead of "
                    "the table (docs/json-output.md)");
  return [options]() {
    std::filesystem::path csv = options->directory;
    if (std::filesystem::is_directory(csv)) csv /= "summary.csv";
    const batch::SummaryTable table = batch::ReadSummaryCsv(csv);
    // With --json, stdout holds the JSON object alone; the plot script's messages go to stderr.
    const auto print = [&]() {
      if (options->json) {
        std::fputs(ReportJson(table, csv).c_str(), stdout);
      } else {
        PrintTable(table);
      }
    };
    if (options->x.empty()) {
      print();
      return 0;
    }
    // The plot's keys are checked before anything is printed: a typo is one line, not a table and then an error.
    if (std::find(table.key_paths.begin(), table.key_paths.end(), options->x) == table.key_paths.end()) {
      throw InputError(fmt::format("--x {}: not a swept key of {}; expected one of: {}", options->x,
                                   csv.string(), Joined(table.key_paths)));
    }
    if (std::find(table.metric_names.begin(), table.metric_names.end(), options->y) ==
        table.metric_names.end()) {
      throw InputError(fmt::format(
          "--y {}: not a metric of {}; expected one of: {}", options->y, csv.string(),
          table.metric_names.empty() ? "(none: no run is complete)" : Joined(table.metric_names)));
    }
    const std::string output =
        options->output.empty()
            ? (csv.parent_path() / fmt::format("{}_vs_{}.png", options->y, options->x)).string()
            : options->output;
    const std::filesystem::path folder = std::filesystem::path(output).parent_path();
    std::error_code error;
    if (!folder.empty() && !std::filesystem::is_directory(folder, error)) {
      std::filesystem::create_directories(folder, error);  // as run -o does
      if (error) {
        throw InputError(fmt::format("-o {}: cannot create the folder '{}' ({})", output, folder.string(), error.message()));
      }
    }
    print();
    // A missing matplotlib is a warning with the command to run: the table was printed.
    RunPlotScript(PlotScriptPath("PDEODE_PLOT_REPORT_SCRIPT", "plot_report.py"),
                  {csv.string(), "--x", options->x, "--y", options->y, "-o", output}, options->json);
    return 0;
  };
}

}  // namespace pdeode::cli
