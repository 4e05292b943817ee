#pragma once
// Shared pieces of the comparison tests: a registry with the built plugins, scratch folders, the
// comparison scenarios of scenarios/, and an independent recomputation of the run metrics.

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pdeode/plugin/registry.h"
#include "pdeode/storage/h5_file.h"
#include "tests/common/scratch_dir.h"

namespace pdeode::analysis::testing {

namespace fs = std::filesystem;

inline std::shared_ptr<spdlog::logger> QuietLogger() {
  return std::make_shared<spdlog::logger>("compare-test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

inline std::unique_ptr<PluginRegistry> BuiltPlugins() {
  auto registry = std::make_unique<PluginRegistry>(QuietLogger());
  registry->ScanFolder(PDEODE_TEST_PLUGIN_DIR);
  return registry;
}

inline std::string ScenarioFile(const std::string& name) {
  return std::string(PDEODE_SOURCE_DIR) + "/scenarios/" + name;
}

using pdeode::testing::ScratchDir;

/// comparison.csv as maps column → text, one per data row.
inline std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  const auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      if (quoted) {
        if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          cell += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    return cells;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

/// The run metrics recomputed from /trajectory alone, by the definitions of docs/metrics.md
/// (written again here, not called). `atol`: the scenario's simulation.atol.
struct Recomputed {
  double decay_rate_fit{0}, fit_start{0}, fit_end{0}, control_energy{0}, peak_control{0}, time_to_1pct{0};
};
inline Recomputed RecomputeMetrics(const H5File& file, double atol = 1e-10) {
  const Eigen::MatrixXd t = file.ReadMatrix("/trajectory/t");
  const Eigen::MatrixXd w = file.ReadMatrix("/trajectory/w");
  const Eigen::MatrixXd u = file.ReadMatrix("/trajectory/u");
  Recomputed r;
  const Eigen::Index rows = t.rows();
  const double w0 = w.row(0).norm();
  const double floor = std::max(100 * atol, 1e-12 * w0);
  Eigen::Index above = 0;  // output times before ‖w‖ first drops to the floor
  while (above < rows && w.row(above).norm() > floor) ++above;
  for (Eigen::Index k = 0; k < rows; ++k) {
    if (k > 0) r.control_energy += 0.5 * (t(k, 0) - t(k - 1, 0)) * (u.row(k).squaredNorm() + u.row(k - 1).squaredNorm());
    r.peak_control = std::max(r.peak_control, u.row(k).cwiseAbs().maxCoeff());
    if (w.row(k).norm() >= 0.01 * w0) r.time_to_1pct = t(k, 0);
  }
  if (w.row(rows - 1).norm() >= 0.01 * w0) r.time_to_1pct = std::numeric_limits<double>::quiet_NaN();
  const double middle = 0.5 * (t(0, 0) + t(above - 1, 0));
  std::vector<double> ts, ys;
  for (Eigen::Index k = 0; k < above; ++k) {
    if (t(k, 0) < middle) continue;
    ts.push_back(t(k, 0));
    ys.push_back(std::log(w.row(k).norm()));
  }
  r.fit_start = ts.front();
  r.fit_end = ts.back();
  // Least squares y = a − σ t through a 2-column QR (not the normal equations of metrics.cpp).
  Eigen::MatrixXd design(static_cast<Eigen::Index>(ts.size()), 2);
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(ts.size()));
  for (std::size_t i = 0; i < ts.size(); ++i) {
    design(static_cast<Eigen::Index>(i), 0) = 1.0;
    design(static_cast<Eigen::Index>(i), 1) = ts[i];
    rhs(static_cast<Eigen::Index>(i)) = ys[i];
  }
  r.decay_rate_fit = -design.colPivHouseholderQr().solve(rhs)(1);
  return r;
}

/// max Re λ of an (n × 2) [re, im] eigenvalue dataset.
inline double MaxRealPart(const Eigen::MatrixXd& eigenvalues) { return eigenvalues.col(0).maxCoeff(); }

}  // namespace pdeode::analysis::testing
