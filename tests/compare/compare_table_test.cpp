// The comparison table (analysis/compare.h) against numbers recomputed from the run files, and
// the comparison scenarios' closed loops against what their comments promise.

#include <gtest/gtest.h>

#include "compare_test_util.h"
#include "pdeode/analysis/compare.h"
#include "pdeode/core/error.h"
#include "pdeode/core/version.h"

namespace pdeode::analysis::testing {
namespace {

double Cell(const std::map<std::string, std::string>& row, const std::string& column) {
  return std::stod(row.at(column));
}

void ExpectRelative(double expected, double actual, double tolerance, const std::string& what) {
  EXPECT_LE(std::abs(expected - actual), tolerance * std::max(1.0, std::abs(expected)))
      << what << ": table " << actual << ", recomputed " << expected;
}

/// CompareDesigns on scenarios/`file` into `dir`, with `overrides` and without the margin search.
Comparison CompareWithoutMargin(const ScratchDir& dir, const std::string& file,
                                const std::vector<std::string>& overrides) {
  auto registry = BuiltPlugins();
  CompareOptions options;
  options.output_dir = dir.path();
  options.overrides = overrides;
  options.margin = false;
  return CompareDesigns(ScenarioFile(file), *registry, options, QuietLogger());
}

TEST(CompareTable, NumbersAreRecomputableFromTheRunFiles) {
  ScratchDir dir;
  auto registry = BuiltPlugins();
  CompareOptions options;
  options.output_dir = dir.path();
  options.overrides = {"pde.resolution=40", "simulation.t_end=8"};
  const Comparison comparison =
      CompareDesigns(ScenarioFile("compare_heat_dirichlet.yaml"), *registry, options, QuietLogger());
  ASSERT_EQ(comparison.designs.size(), 2u);
  const auto rows = ReadCsv(comparison.csv);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) {
    SCOPED_TRACE(row.at("design"));
    ASSERT_EQ(row.at("status"), "complete");
    const H5File file(row.at("file"), H5File::Mode::kReadOnly);
    EXPECT_EQ(file.GetStringAttribute("/", "status"), "complete");
    EXPECT_EQ(file.GetStringAttribute("/design", "method"), row.at("design"));
    // What the table was made from: enough to make it again.
    EXPECT_EQ(row.at("resolution"), "40");
    EXPECT_EQ(row.at("t_end"), "8");
    EXPECT_EQ(row.at("overrides"), "pde.resolution=40; simulation.t_end=8");
    EXPECT_EQ(row.at("pdeode_version"), kVersion);
    // Twelve significant digits in the CSV; the recomputation sums in the same order except the
    // decay fit (QR here, normal equations in the host), whose conditioning on t ∈ [4, 8] costs
    // a few more digits: 1e-9 relative covers both.
    const Recomputed r = RecomputeMetrics(file);
    ExpectRelative(r.decay_rate_fit, Cell(row, "decay_rate_fit"), 1e-9, "decay rate (fit)");
    ExpectRelative(r.fit_start, Cell(row, "fit_start"), 1e-12, "fit window start");
    ExpectRelative(r.fit_end, Cell(row, "fit_end"), 1e-12, "fit window end");
    ExpectRelative(r.control_energy, Cell(row, "control_energy"), 1e-10, "integral of |u|^2");
    ExpectRelative(r.peak_control, Cell(row, "peak_control"), 1e-10, "peak |u|");
    ExpectRelative(r.time_to_1pct, Cell(row, "time_to_1pct"), 1e-10, "time to 1%");
    ExpectRelative(-MaxRealPart(file.ReadMatrix("/analysis/eigenvalues")), Cell(row, "decay_rate_spectrum"), 1e-10,
                   "decay rate (spectrum)");
    ExpectRelative(file.GetRealAttribute("/analysis", "margin"), Cell(row, "margin"), 1e-10, "margin");
    ExpectRelative(file.GetRealAttribute("/design", "design_seconds"), Cell(row, "design_seconds"), 1e-10,
                   "design time");
  }
  // The Markdown table says the same, rounded.
  std::ifstream markdown(comparison.markdown);
  const std::string text((std::istreambuf_iterator<char>(markdown)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| decay rate, spectrum |"), std::string::npos);
  EXPECT_NE(text.find("| sylvester | backstepping |"), std::string::npos);
}

TEST(CompareTable, HeatDirichletLoopsHaveTheirTargetSpectra) {
  // Both designs place σ(E1 + ...) = {-1.5, -2}. Sylvester: Π_h solves the discrete Sylvester
  // equation exactly, so the discrete loop's spectrum is σ(E1 + Π_h B_h K) ∪ σ(A_h with the
  // filter), whose rightmost point is the filter pole -1 (to round-off). Backstepping:
  // {-1.5, -2} ∪ the target rod (-π²/4 ≈ -2.47), the ODE part up to the O(h²) discretisation
  // (observed 2.7e-3 at N = 40; tests/backstepping checks the order).
  ScratchDir dir;
  const Comparison comparison = CompareWithoutMargin(dir, "compare_heat_dirichlet.yaml", {"pde.resolution=40", "simulation.t_end=8"});
  ASSERT_TRUE(comparison.designs[0].complete());
  ASSERT_TRUE(comparison.designs[1].complete());
  EXPECT_NEAR(-comparison.designs[0].spectral_abscissa, 1.0, 1e-9);
  EXPECT_NEAR(-comparison.designs[1].spectral_abscissa, 1.5, 5e-3);
  // The Sylvester loop carries the filter state: one more discrete state.
  EXPECT_EQ(comparison.designs[0].states, comparison.designs[1].states + 1);
  EXPECT_FALSE(comparison.designs[0].margin.has_value());
  // The filter's output starts at 0; the backstepping input starts at K_w w(0) ≠ 0.
  const H5File sylvester(comparison.designs[0].file, H5File::Mode::kReadOnly);
  const H5File backstepping(comparison.designs[1].file, H5File::Mode::kReadOnly);
  EXPECT_EQ(sylvester.ReadMatrix("/trajectory/u")(0, 0), 0.0);
  const Eigen::MatrixXd k_w = backstepping.ReadMatrix("/design/K_w");
  EXPECT_NEAR(backstepping.ReadMatrix("/trajectory/u")(0, 0), k_w(0, 0) * 1.0 + k_w(0, 1) * 0.0, 1e-12);
}

TEST(CompareTable, TransportDesignsCoincideAsBsSection6Says) {
  // One input: the poles fix K, and K_N = K e^{ED} makes the two laws the same (docs/backstepping.md §6). The
  // runs then agree up to the discretisation of the predictor's integral (trapezoid, O(h²)).
  ScratchDir dir;
  const Comparison comparison = CompareWithoutMargin(dir, "compare_transport_delay.yaml", {"pde.resolution=100", "simulation.t_end=10"});
  ASSERT_TRUE(comparison.designs[0].complete());
  ASSERT_TRUE(comparison.designs[1].complete());
  const auto& s = comparison.designs[0].metrics;
  const auto& b = comparison.designs[1].metrics;
  // ∫|u|² and the spectra agree to the O(h²) discretisation (h = 0.01: 1e-3). The peak is u(0)
  // with z(·, 0) = 0: K e^{ED} w(0) for both laws, since the predictor's quadrature has no term
  // at the input node (docs/backstepping.md §7; the old trapezoid term with its algebraic loop
  // made the backstepping peak 1/(1 − (h/2) K F) ≈ 1 + O(h) too small).
  EXPECT_NEAR(b.control_energy / s.control_energy, 1.0, 1e-3);
  EXPECT_NEAR(b.peak_control / s.peak_control, 1.0, 1e-12);
  EXPECT_NEAR(comparison.designs[0].spectral_abscissa, comparison.designs[1].spectral_abscissa, 1e-3);
  // K is placed with the exact ΠB1 while the loop runs with Π_h B_h: O(h²) again.
  EXPECT_NEAR(-comparison.designs[0].spectral_abscissa, 1.0, 1e-3);
}

TEST(CompareTable, StringRefusesSylvesterAndRunsBackstepping) {
  ScratchDir dir;
  const Comparison comparison = CompareWithoutMargin(dir, "compare_string.yaml", {"pde.resolution=80", "simulation.t_end=4"});
  ASSERT_EQ(comparison.designs.size(), 2u);
  const auto& sylvester = comparison.designs[0];
  EXPECT_EQ(sylvester.status.rfind("refused: ", 0), 0u) << sylvester.status;
  EXPECT_NE(sylvester.status.find("not exponentially stable"), std::string::npos) << sylvester.status;
  EXPECT_TRUE(sylvester.file.empty());
  EXPECT_FALSE(fs::exists(RunFileFor(dir.path(), "compare_string", "sylvester")));
  const auto& backstepping = comparison.designs[1];
  ASSERT_TRUE(backstepping.complete()) << backstepping.status;
  // The target string with w_x(0) = c w_t(0), c = 0.5: Re λ = ln|(1 − c)/(1 + c)|/2 = −ln(3)/2.
  EXPECT_NEAR(-backstepping.spectral_abscissa, std::log(3.0) / 2, 2e-2);
  const auto rows = ReadCsv(comparison.csv);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "refused");
  EXPECT_NE(rows[0].at("message").find("not exponentially stable"), std::string::npos);
  EXPECT_EQ(rows[0].at("decay_rate_spectrum"), "");
}

TEST(CompareTable, PlantJRefusesTheBacksteppingColumnOnly) {
  // plant.J ≠ 0 (the control also enters the ODE) is covered by Remark 3.10, not by
  // docs/backstepping.md: the table keeps the Sylvester column and marks backstepping refused,
  // with the same status / message columns as a batch summary (docs/metrics.md).
  ScratchDir dir;
  const Comparison comparison = CompareWithoutMargin(
      dir, "compare_transport_delay.yaml", {"pde.resolution=60", "simulation.t_end=3", "plant.J=[[0], [0.1]]"});
  ASSERT_EQ(comparison.designs.size(), 2u);
  EXPECT_TRUE(comparison.designs[0].complete()) << comparison.designs[0].status;
  EXPECT_EQ(comparison.designs[1].status.rfind("refused: ", 0), 0u) << comparison.designs[1].status;
  const auto rows = ReadCsv(comparison.csv);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "complete");
  EXPECT_EQ(rows[0].at("message"), "");
  EXPECT_EQ(rows[1].at("status"), "refused");
  EXPECT_NE(rows[1].at("message").find("plant.J must be zero"), std::string::npos) << rows[1].at("message");
  EXPECT_EQ(rows[1].at("decay_rate_spectrum"), "");
  EXPECT_TRUE(fs::exists(comparison.markdown));
  EXPECT_FALSE(fs::exists(RunFileFor(dir.path(), "compare_transport_delay", "backstepping")));
}

TEST(CompareTable, ExampleFiveOneRefusesBacksteppingClearly) {
  ScratchDir dir;
  auto registry = BuiltPlugins();
  CompareOptions options;
  options.output_dir = dir.path();
  options.designs = std::vector<MethodName>{{"backstepping", {}}};
  const Comparison comparison =
      CompareDesigns(ScenarioFile("natarajan_ex51.yaml"), *registry, options, QuietLogger());
  ASSERT_EQ(comparison.designs.size(), 1u);
  EXPECT_NE(comparison.designs[0].status.find("not the setting of §2a"), std::string::npos)
      << comparison.designs[0].status;
}

TEST(CompareTable, ExistingOutputsAreRefusedBeforeAnythingRuns) {
  ScratchDir dir;
  auto registry = BuiltPlugins();
  CompareOptions options;
  options.output_dir = dir.path();
  options.overrides = {"pde.resolution=30", "simulation.t_end=2"};
  options.margin = false;
  CompareDesigns(ScenarioFile("compare_heat_dirichlet.yaml"), *registry, options, QuietLogger());
  const auto run_file = RunFileFor(dir.path(), "compare_heat_dirichlet", "sylvester");
  const auto before = fs::last_write_time(run_file);
  try {
    CompareDesigns(ScenarioFile("compare_heat_dirichlet.yaml"), *registry, options, QuietLogger());
    ADD_FAILURE() << "a second compare into the same folder must be refused without --force";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("use --force"), std::string::npos) << error.what();
  }
  EXPECT_EQ(fs::last_write_time(run_file), before);
  options.force = true;
  EXPECT_NO_THROW(CompareDesigns(ScenarioFile("compare_heat_dirichlet.yaml"), *registry, options, QuietLogger()));
}

TEST(CompareTable, BadMarginParameterIsReportedAtItsKey) {
  ScratchDir dir;
  auto registry = BuiltPlugins();
  CompareOptions options;
  options.output_dir = dir.path();
  options.overrides = {"compare.margin.parameter=input_type"};
  try {
    CompareDesigns(ScenarioFile("compare_heat_dirichlet.yaml"), *registry, options, QuietLogger());
    ADD_FAILURE() << "a choice parameter cannot carry a relative perturbation";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("compare.margin.parameter"), std::string::npos) << message;
    EXPECT_NE(message.find("not a real parameter"), std::string::npos) << message;
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace pdeode::analysis::testing
