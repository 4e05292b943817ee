#include "pdeode/batch/summary.h"

#include <algorithm>
#include <map>
#include <set>

#include "pdeode/batch/batch_plan.h"
#include "pdeode/storage/run_file.h"

namespace pdeode::batch {

std::size_t SummaryTable::CountWithStatus(const std::string& status) const {
  return static_cast<std::size_t>(
      std::count_if(rows.begin(), rows.end(), [&](const Row& row) { return row.status == status; }));
}

SummaryTable CollectSummary(const BatchPlan& plan) {
  SummaryTable table;
  table.key_paths = plan.sweep.key_paths;
  table.sweep_mode = plan.sweep.mode == SweepMode::kGrid ? "grid" : "zip";
  std::vector<RunRecord> records;
  std::set<std::string> names;
  for (const auto& run : plan.runs) {
    records.push_back(ReadRunRecord(run.file));
    for (const auto& [name, value] : records.back().metrics) names.insert(name);
  }
  table.metric_names.assign(names.begin(), names.end());
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const auto& run = plan.runs[i];
    const auto& record = records[i];
    SummaryTable::Row row;
    row.id = run.sweep_run.id;
    for (const auto& assignment : run.sweep_run.assignments) row.values.push_back(assignment.value);
    row.status = ToString(record.state);
    row.message = record.message;
    row.verification = record.verification;
    const std::map<std::string, double> metrics(record.metrics.begin(), record.metrics.end());
    for (const auto& name : table.metric_names) {
      const auto found = metrics.find(name);
      row.metrics.push_back(found == metrics.end() ? std::nullopt : std::optional<double>(found->second));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace pdeode::batch
