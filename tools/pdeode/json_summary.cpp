#include "json_summary.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pdeode::cli {

namespace {

using Json = nlohmann::ordered_json;  // keys in the order of the text summaries

/// JSON has no NaN or infinity.
Json Number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json Complexes(const Eigen::VectorXcd& values) {
  Json list = Json::array();
  for (const auto& z : values) list.push_back(Json::array({Number(z.real()), Number(z.imag())}));
  return list;
}

/// Above this many values a matrix is described by its shape only: the run file has it.
constexpr Eigen::Index kLargestListed = 10000;

/// The method's record as JSON members: matrices as lists of rows, eigenvalues as [re, im].
class JsonRecordSink final : public synthesis::RecordSink {
 public:
  explicit JsonRecordSink(Json& object) : object_(object) {}
  void Matrix(const std::string& name, const Eigen::MatrixXd& value) override {
    if (value.size() > kLargestListed) {
      object_[name] = Json{{"rows", value.rows()}, {"cols", value.cols()}, {"omitted", "too large; see /design"}};
      return;
    }
    Json rows = Json::array();
    for (Eigen::Index i = 0; i < value.rows(); ++i) {
      Json row = Json::array();
      for (Eigen::Index j = 0; j < value.cols(); ++j) row.push_back(Number(value(i, j)));
      rows.push_back(std::move(row));
    }
    object_[name] = std::move(rows);
  }
  void Vector(const std::string& name, const Eigen::VectorXd& value) override {
    if (value.size() > kLargestListed) {
      object_[name] = Json{{"size", value.size()}, {"omitted", "too large; see /design"}};
      return;
    }
    Json list = Json::array();
    for (const double x : value) list.push_back(Number(x));
    object_[name] = std::move(list);
  }
  void Eigenvalues(const std::string& name, const Eigen::VectorXcd& value) override {
    object_[name] = Complexes(value);
  }
  void Text(const std::string& name, const std::string& value) override { object_[name] = value; }
  void Real(const std::string& name, double value) override { object_[name] = Number(value); }
  void Integer(const std::string& name, std::int64_t value) override { object_[name] = value; }

 private:
  Json& object_;
};

/// T(i ω_k) of a regulating loop (docs/regulation.md); empty for stabilization.
Json RegulationJson(const analysis::Verification& verification) {
  Json transfers = Json::array();
  for (const auto& transfer : verification.regulation) {
    transfers.push_back({{"omega", Number(transfer.omega)},
                         {"norm", Number(transfer.norm)},
                         {"relative", Number(transfer.relative)}});
  }
  return transfers;
}

Json VerificationJson(const analysis::Verification& verification) {
  Json targets = Json::array();
  for (const auto& check : verification.targets) {
    targets.push_back({{"target", Json::array({Number(check.target.real()), Number(check.target.imag())})},
                       {"what", check.what},
                       {"nearest", Json::array({Number(check.nearest.real()), Number(check.nearest.imag())})},
                       {"distance", Number(check.distance)},
                       {"met", check.met}});
  }
  return {{"verdict", verification.verdict},
          {"spectral_abscissa", Number(verification.spectral_abscissa)},
          {"promised_abscissa", Number(verification.promised_abscissa)},
          {"pde_abscissa", Number(verification.pde_abscissa)},
          {"pde_part", verification.pde_what},
          {"tolerance", Number(verification.tolerance)},
          {"spectrum_method", verification.spectrum_method},
          {"targets", std::move(targets)},
          {"findings", verification.findings},
          {"regulation", RegulationJson(verification)}};
}

Json MetricsJson(const simulation::RunMetrics& m) {
  return {{"decay_rate_spectrum", Number(m.decay_rate_spectrum)},
          {"decay_rate_fit", Number(m.decay_rate_fit)},
          {"fit_start", Number(m.fit_start)},
          {"fit_end", Number(m.fit_end)},
          {"control_energy", Number(m.control_energy)},
          {"peak_control", Number(m.peak_control)},
          {"time_to_1pct", Number(m.time_to_1pct)},
          {"final_norm", Number(m.final_norm)},
          {"initial_norm", Number(m.initial_norm)}};
}

std::string NameOf(const Scenario& scenario) { return scenario.name.empty() ? scenario.source_name : scenario.name; }

/// A swept value as data: a number when its whole column is numbers (as in DIR/index.h5), else
/// its canonical YAML text.
Json SweptValue(const std::string& text, batch::ColumnType type) {
  switch (type) {
    case batch::ColumnType::kInteger:
      return batch::SweptInteger(text);
    case batch::ColumnType::kReal:
      return Number(batch::SweptReal(text));
    case batch::ColumnType::kText:
      break;
  }
  return text;
}

/// The table's rows: run_id, file (beside the summary), values {key: value}, status, message,
/// verification (null when there is none), metrics {name: number or null}.
Json SummaryRowsJson(const batch::SummaryTable& table, const std::filesystem::path& directory) {
  std::vector<batch::ColumnType> types;
  for (std::size_t k = 0; k < table.key_paths.size(); ++k) {
    types.push_back(batch::SweptColumnType(batch::SweptColumn(table, k)));
  }
  Json rows = Json::array();
  for (const auto& row : table.rows) {
    Json values = Json::object();
    for (std::size_t k = 0; k < table.key_paths.size(); ++k) {
      values[table.key_paths[k]] = SweptValue(row.values.at(k), types[k]);
    }
    Json metrics = Json::object();
    for (std::size_t m = 0; m < table.metric_names.size(); ++m) {
      const auto& value = row.metrics.at(m);
      metrics[table.metric_names[m]] = value ? Number(*value) : Json(nullptr);
    }
    rows.push_back({{"run_id", row.id},
                    {"file", (directory / (row.id + ".h5")).string()},
                    {"values", std::move(values)},
                    {"status", row.status},
                    {"message", row.message},
                    {"verification", row.verification.empty() ? Json(nullptr) : Json(row.verification)},
                    {"metrics", std::move(metrics)}});
  }
  return rows;
}

/// One line; a plugin's or the user's text that is not UTF-8 gets U+FFFD instead of an exception.
std::string Dump(const Json& object) { return object.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n"; }

}  // namespace

std::string BatchJson(const batch::SummaryTable& table, const std::string& scenario_file,
                      const std::filesystem::path& directory, const std::filesystem::path& csv,
                      const std::filesystem::path& index, const BatchInvocation& invocation) {
  const std::size_t complete = table.CountWithStatus("complete");
  const std::size_t failed = table.CountWithStatus("failed");
  const auto missed = static_cast<std::size_t>(std::count_if(
      table.rows.begin(), table.rows.end(), [](const auto& row) { return row.verification == "missed"; }));
  Json object = {{"scenario_file", scenario_file},
                 {"directory", directory.string()},
                 {"sweep_mode", table.sweep_mode},
                 {"summary_csv", csv.string()},
                 {"index", index.string()},
                 {"runs", table.rows.size()},
                 {"complete", complete},
                 {"failed", failed},
                 {"other", table.rows.size() - complete - failed},
                 {"verification_missed", missed}};
  object["this_time"] = {{"done", invocation.done},
                         {"failed", invocation.failed},
                         {"skipped", invocation.skipped},
                         {"seconds", Number(invocation.seconds)}};
  object["swept_keys"] = table.key_paths;
  object["metric_names"] = table.metric_names;
  object["rows"] = SummaryRowsJson(table, directory);
  return Dump(object);
}

std::string ReportJson(const batch::SummaryTable& table, const std::filesystem::path& csv) {
  Json object = {{"summary_csv", csv.string()},
                 {"runs", table.rows.size()},
                 {"complete", table.CountWithStatus("complete")},
                 {"failed", table.CountWithStatus("failed")},
                 {"other", table.rows.size() - table.CountWithStatus("complete") - table.CountWithStatus("failed")}};
  object["swept_keys"] = table.key_paths;
  object["metric_names"] = table.metric_names;
  object["rows"] = SummaryRowsJson(table, csv.parent_path());
  return Dump(object);
}

std::string DesignJson(const Scenario& scenario, const synthesis::DesignResult& design,
                       const analysis::Verification* verification) {
  Json record = Json::object();
  if (design.record) {
    JsonRecordSink sink(record);
    design.record->Store(sink);
  }
  Json object = {{"scenario", NameOf(scenario)},
                 {"scenario_file", scenario.source_name},
                 {"plugin", scenario.pde.plugin},
                 {"method", design.method},
                 {"law", design.law},
                 {"type", ToString(design.type)},
                 {"role", ToString(design.role)},
                 {"resolution", design.resolution},
                 {"design_seconds", Number(design.design_seconds)},
                 {"warnings", design.warnings},
                 {"record", std::move(record)}};
  object["verification"] = verification ? VerificationJson(*verification) : Json(nullptr);
  return Dump(object);
}

std::string RunJson(const Scenario& scenario, const std::filesystem::path& file, const simulation::RunResult& result) {
  Json object = {{"scenario", NameOf(scenario)},
                 {"scenario_file", scenario.source_name},
                 {"file", file.string()},
                 {"xdmf", result.xdmf.empty() ? Json(nullptr) : Json(result.xdmf.string())},
                 {"plugin", scenario.pde.plugin},
                 {"design_method", result.design_method.empty() ? Json(nullptr) : Json(result.design_method)},
                 {"law", result.law.empty() ? Json(nullptr) : Json(result.law)}};
  object["verification"] = result.verification ? VerificationJson(*result.verification) : Json(nullptr);
  object["integrator"] = {{"method", ToString(result.method)},
                          {"fixed_step", result.fixed_step > 0 ? Number(result.fixed_step) : Json(nullptr)},
                          {"states", result.state_size},
                          {"steps", result.stats.steps},
                          {"rhs_evaluations", result.stats.rhs_evaluations},
                          {"linear_setups", result.stats.linear_setups},
                          {"linear_iterations", result.stats.linear_iterations}};
  object["output_rows"] = result.output_rows;
  object["design_seconds"] = Number(result.design_seconds);
  object["simulation_seconds"] = Number(result.simulation_seconds);
  object["tracked_signal"] = result.regulation                       ? "regulation_error = y_reg - r"
                             : scenario.pde.role == Role::kSensor ? "error = w - w_hat"
                                                                  : "w";
  object["metrics"] = MetricsJson(result.metrics);
  if (result.regulation) {
    const auto& r = *result.regulation;
    object["metrics"]["steady_state_error"] = Number(r.steady_state_error);
    object["metrics"]["error_energy"] = Number(r.error_energy);
    object["metrics"]["peak_error"] = Number(r.peak_error);
    object["metrics"]["time_to_1pct_peak"] = Number(r.time_to_1pct_peak);
    object["metrics"]["envelope_decay_rate"] = Number(r.envelope_decay_rate);
    object["metrics"]["regulation_transfer"] = Number(r.transfer);
  }
  return Dump(object);
}

std::string ComparisonJson(const analysis::Comparison& comparison) {
  Json designs = Json::array();
  for (const auto& column : comparison.designs) {
    Json design = {{"method", column.method},
                   {"status", column.status},
                   {"law", column.law},
                   {"file", column.file.empty() ? Json(nullptr) : Json(column.file.string())}};
    if (column.complete()) {
      design["states"] = column.states;
      design["verification"] = column.verdict;
      design["spectral_abscissa"] = Number(column.spectral_abscissa);
      design["metrics"] = MetricsJson(column.metrics);
      design["design_seconds"] = Number(column.design_seconds);
      design["simulation_seconds"] = Number(column.simulation_seconds);
    }
    if (column.margin) {
      design["margin"] = {{"margin", Number(column.margin->margin())},
                          {"plus", Number(column.margin->plus)},
                          {"minus", Number(column.margin->minus)},
                          {"plus_capped", column.margin->plus_capped},
                          {"minus_capped", column.margin->minus_capped},
                          {"evaluations", column.margin->evaluations}};
    } else {
      design["margin"] = nullptr;
    }
    designs.push_back(std::move(design));
  }
  const Json object = {{"scenario", comparison.scenario_name},
                       {"scenario_file", comparison.scenario_file},
                       {"role", ToString(comparison.role)},
                       {"tracked_signal", comparison.tracked_signal},
                       {"margin_parameter", comparison.margin_parameter},
                       {"table_markdown", comparison.markdown.string()},
                       {"table_csv", comparison.csv.string()},
                       {"designs", std::move(designs)}};
  return Dump(object);
}

std::string PluginsJson(const std::vector<PluginListing>& plugins) {
  Json list = Json::array();
  for (const auto& plugin : plugins) {
    Json parameters = Json::array();
    if (plugin.schema != nullptr) {
      for (const auto& spec : plugin.schema->specs()) {
        Json parameter;
        parameter["name"] = spec.name;
        parameter["type"] = ToString(spec.type);
        parameter["default"] = spec.DefaultText();
        parameter["allowed"] = spec.AllowedText();
        parameter["choices"] = spec.choices;
        parameter["minimum"] = spec.minimum ? Number(*spec.minimum) : Json(nullptr);
        parameter["maximum"] = spec.maximum ? Number(*spec.maximum) : Json(nullptr);
        parameter["unit"] = spec.unit;
        parameter["doc"] = spec.doc;
        parameters.push_back(std::move(parameter));
      }
    }
    Json entry;
    entry["name"] = plugin.name;
    entry["version"] = plugin.version;
    entry["file"] = plugin.file.string();
    entry["description"] = plugin.description;
    entry["parameters"] = std::move(parameters);
    list.push_back(std::move(entry));
  }
  Json out;
  out["plugins"] = std::move(list);
  return Dump(out);
}

}  // namespace pdeode::cli
