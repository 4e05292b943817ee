#pragma once
/// @file
/// The reusable conformance suite for PDE plugins: one line per plugin configuration.
///
///   #include "pdeode/testing/conformance_suite.h"
///   PDEODE_PLUGIN_CONFORMANCE(DiffusionExample51, "diffusion", {{"input_type", "flux"}});
///   PDEODE_PLUGIN_CONFORMANCE(DiffusionDefaults, "diffusion", {});
///   PDEODE_PLUGIN_CONFORMANCE_AT(MyLag, "/path/to/example_lag.so", "example_lag", {});
///
/// Each line defines the GoogleTest `PluginConformance.<Name>` which
///  1. loads the plugin through the real PluginRegistry (the build's plugin folder
///     PDEODE_TEST_PLUGIN_DIR, or the folder / .so file given to the _AT variant), so the
///     descriptor, fingerprint and factory checks of the host are part of the test;
///  2. checks the schema: every parameter has a doc, and its default, written as text, passes the
///     same strict validation a user's value passes;
///  3. creates the model with the given parameters (strings, exactly as on `--set k=v`);
///  4. checks the shapes the interface promises: Info() against Discretize (B has
///     input_names.size() columns, C has output_names.size() rows, D is q × m, the Gram matrix
///     is N × N, symmetric with a positive diagonal, every profile map has nodes.size() rows and
///     N columns), TransferFunction (and its derivative, when given) q × m, unstable modes with
///     Re ≥ 0 and couplings of sizes q and m, known eigenvalues in order of decreasing real part;
///  5. runs RunConformance (framework/include/pdeode/pde/conformance.h) and fails with the full
///     ToText() report and each line of `failures`.
/// The report (with the observed orders) is always printed, so `ctest -V` shows it.
///
/// Header-only: a test needs GoogleTest and pdeode::framework, nothing else. Link gtest_main.

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "pdeode/core/error.h"
#include "pdeode/pde/conformance.h"
#include "pdeode/pde/operator.h"
#include "pdeode/pde/parameters.h"
#include "pdeode/plugin/registry.h"

namespace pdeode::conformance_suite {

/// Parameter assignments as on the command line: {{"key", "value"}, ...}.
using Assignments = std::vector<std::pair<std::string, std::string>>;

/// One plugin configuration to check.
struct PluginCase {
  std::string plugin;                  ///< the registered plugin name
  Assignments parameters;              ///< user values (strings, validated by the schema)
  std::filesystem::path location;      ///< plugin folder (scanned) or one plugin file
  ConformanceOptions options{};        ///< resolutions, points, slack (defaults as plugin-check)
};

namespace detail {

inline std::string Describe(const PluginCase& c) {
  std::string text = "plugin '" + c.plugin + "'";
  if (c.parameters.empty()) return text + " (defaults)";
  text += " with";
  for (const auto& [key, value] : c.parameters) text += " " + key + "=" + value;
  return text;
}

inline std::string Shape(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

inline std::string FormatComplex(Complex z) {
  std::ostringstream out;
  out << z.real() << (z.imag() < 0 ? "" : "+") << z.imag() << "i";
  return out.str();
}

/// A registry that logs into a string (shown only when something goes wrong).
struct Registry {
  std::ostringstream log;
  std::shared_ptr<spdlog::logger> logger;
  std::unique_ptr<PluginRegistry> registry;
  Registry() {
    logger = std::make_shared<spdlog::logger>(
        "pdeode.conformance", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
    logger->set_level(spdlog::level::debug);
    registry = std::make_unique<PluginRegistry>(logger);
  }
};

/// Every parameter has a doc; every default, rendered as text, validates on its own.
inline void CheckSchema(const std::string& plugin, const ParameterSchema& schema) {
  EXPECT_FALSE(schema.specs().empty()) << plugin << ": the schema declares no parameter";
  for (const auto& spec : schema.specs()) {
    SCOPED_TRACE("parameter '" + spec.name + "'");
    EXPECT_FALSE(spec.name.empty()) << plugin << ": a parameter without a name";
    EXPECT_FALSE(spec.doc.empty()) << plugin << ": parameter '" << spec.name << "' has no doc";
    EXPECT_EQ(schema.Find(spec.name), &spec)
        << plugin << ": parameter '" << spec.name << "' is declared twice";
    // The default value itself against the declared range (the text below is rounded to 6
    // digits, so check the number too).
    double number = 0.0;
    bool numeric = false;
    if (const auto* real = std::get_if<double>(&spec.default_value)) {
      number = *real;
      numeric = true;
      EXPECT_EQ(spec.type, ParameterType::kReal) << "default of '" << spec.name << "' is a real";
    } else if (const auto* integer = std::get_if<long long>(&spec.default_value)) {
      number = static_cast<double>(*integer);
      numeric = true;
      EXPECT_EQ(spec.type, ParameterType::kInteger)
          << "default of '" << spec.name << "' is an integer";
    }
    if (numeric) {
      EXPECT_TRUE(std::isfinite(number)) << "default of '" << spec.name << "' is not finite";
      if (spec.minimum) {
        EXPECT_TRUE(spec.minimum_exclusive ? number > *spec.minimum : number >= *spec.minimum)
            << "default " << number << " of '" << spec.name << "' is outside "
            << spec.AllowedText();
      }
      if (spec.maximum) {
        EXPECT_LE(number, *spec.maximum) << "default " << number << " of '" << spec.name
                                         << "' is outside " << spec.AllowedText();
      }
    }
    if (spec.type == ParameterType::kChoice) {
      EXPECT_NE(std::find(spec.choices.begin(), spec.choices.end(), spec.DefaultText()),
                spec.choices.end())
          << "default '" << spec.DefaultText() << "' of '" << spec.name << "' is not one of "
          << spec.AllowedText();
    }
    const std::map<std::string, RawParameter> raw{
        {spec.name, RawParameter{spec.DefaultText(), "schema default"}}};
    try {
      const ParameterSet set = ValidateParameters(schema, raw, plugin, "schema");
      EXPECT_EQ(ToString(set.values().at(spec.name)), spec.DefaultText())
          << plugin << ": the default of '" << spec.name << "' does not survive validation";
    } catch (const Error& error) {
      ADD_FAILURE() << plugin << ": the default of '" << spec.name << "' ("
                    << spec.DefaultText() << ", allowed " << spec.AllowedText()
                    << ") does not validate: " << error.what();
    }
  }
  try {
    ValidateParameters(schema, {}, plugin, "schema");
  } catch (const Error& error) {
    ADD_FAILURE() << plugin << ": the empty parameter set does not validate: " << error.what();
  }
}

inline bool AllFinite(const Eigen::MatrixXcd& m) { return m.allFinite(); }

/// Info() against the discrete view at one resolution.
inline void CheckDiscreteShapes(const ModelInfo& info, const DiscreteSystem& system,
                                int resolution) {
  SCOPED_TRACE("Discretize(" + std::to_string(resolution) + ")");
  const Eigen::Index m = static_cast<Eigen::Index>(info.input_names.size());
  const Eigen::Index q = static_cast<Eigen::Index>(info.output_names.size());
  const Eigen::Index n = system.A.rows();
  ASSERT_GT(n, 0) << "A_h is empty";
  EXPECT_EQ(system.A.cols(), n) << "A_h is " << Shape(system.A.rows(), system.A.cols());
  EXPECT_EQ(system.B.rows(), n) << "B_h is " << Shape(system.B.rows(), system.B.cols())
                                << ", A_h has " << n << " states";
  EXPECT_EQ(system.B.cols(), m) << "B_h has " << system.B.cols() << " columns, Info() names " << m
                                << " inputs";
  EXPECT_EQ(system.C.rows(), q) << "C_h has " << system.C.rows() << " rows, Info() names " << q
                                << " outputs";
  EXPECT_EQ(system.C.cols(), n) << "C_h is " << Shape(system.C.rows(), system.C.cols());
  EXPECT_EQ(system.D.rows(), q) << "D_h is " << Shape(system.D.rows(), system.D.cols())
                                << ", expected " << Shape(q, m);
  EXPECT_EQ(system.D.cols(), m) << "D_h is " << Shape(system.D.rows(), system.D.cols())
                                << ", expected " << Shape(q, m);
  EXPECT_EQ(system.state_size(), n);
  const auto finite = [](const SparseMatrix& s) {
    for (Eigen::Index k = 0; k < s.outerSize(); ++k) {
      for (SparseMatrix::InnerIterator it(s, k); it; ++it) {
        if (!std::isfinite(it.value())) return false;
      }
    }
    return true;
  };
  EXPECT_TRUE(finite(system.A) && finite(system.B) && finite(system.C) && finite(system.D))
      << "the discrete system has a non-finite entry";

  // Gram matrix: N x N, symmetric, positive diagonal.
  ASSERT_EQ(system.gram.rows(), n) << "gram is " << Shape(system.gram.rows(), system.gram.cols())
                                   << ", expected " << Shape(n, n);
  ASSERT_EQ(system.gram.cols(), n) << "gram is " << Shape(system.gram.rows(), system.gram.cols())
                                   << ", expected " << Shape(n, n);
  const Eigen::MatrixXd gram(system.gram);
  const double scale = std::max(gram.cwiseAbs().maxCoeff(), 1e-300);
  EXPECT_LE((gram - gram.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale)
      << "gram is not symmetric";
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(gram(i, i) > 0.0)) {
      ADD_FAILURE() << "gram(" << i << ", " << i << ") = " << gram(i, i) << " is not positive";
      break;
    }
  }

  // Profiles: nodes.size() x N each, names unique and non-empty.
  EXPECT_FALSE(system.profiles.empty() && system.nodes.size() > 0)
      << "nodes are given but no profile map";
  std::vector<std::string> names;
  for (const auto& profile : system.profiles) {
    EXPECT_FALSE(profile.name.empty()) << "a profile without a name";
    EXPECT_EQ(profile.map.rows(), system.nodes.size())
        << "profile '" << profile.name << "' has " << profile.map.rows() << " rows for "
        << system.nodes.size() << " nodes";
    EXPECT_EQ(profile.map.cols(), n) << "profile '" << profile.name << "' has "
                                     << profile.map.cols() << " columns for " << n << " states";
    names.push_back(profile.name);
  }
  std::sort(names.begin(), names.end());
  EXPECT_TRUE(std::adjacent_find(names.begin(), names.end()) == names.end())
      << "two profiles have the same name";
  for (Eigen::Index i = 1; i < system.nodes.size(); ++i) {
    if (!(system.nodes(i) >= system.nodes(i - 1))) {
      ADD_FAILURE() << "nodes are not in increasing order at index " << i;
      break;
    }
  }
}

/// The exact view: shapes of G and dG/ds (checked against a central difference), modes,
/// eigenvalue ordering.
inline void CheckExactView(const PdeModel& model, const ModelInfo& info,
                           const std::vector<Complex>& points, int eigenvalue_count) {
  const Eigen::Index m = static_cast<Eigen::Index>(info.input_names.size());
  const Eigen::Index q = static_cast<Eigen::Index>(info.output_names.size());
  for (const Complex s : points) {
    SCOPED_TRACE("s = " + FormatComplex(s));
    const Eigen::MatrixXcd g = model.TransferFunction(s);
    EXPECT_EQ(g.rows(), q) << "TransferFunction is " << Shape(g.rows(), g.cols())
                           << ", expected q x m = " << Shape(q, m);
    EXPECT_EQ(g.cols(), m) << "TransferFunction is " << Shape(g.rows(), g.cols())
                           << ", expected q x m = " << Shape(q, m);
    EXPECT_TRUE(AllFinite(g)) << "TransferFunction is not finite";
    const Eigen::MatrixXcd dg = model.TransferFunctionDerivative(s);
    if (dg.size() == 0) continue;
    ASSERT_EQ(dg.rows(), q) << "TransferFunctionDerivative is " << Shape(dg.rows(), dg.cols());
    ASSERT_EQ(dg.cols(), m) << "TransferFunctionDerivative is " << Shape(dg.rows(), dg.cols());
    const double h = 1e-4 * std::max(1.0, std::abs(s));
    const Eigen::MatrixXcd fd =
        (model.TransferFunction(s + h) - model.TransferFunction(s - h)) / (2.0 * h);
    double error = 0.0;
    for (Eigen::Index i = 0; i < dg.size(); ++i) {
      error = std::max(error, std::abs(dg(i) - fd(i)) / std::max(std::abs(dg(i)), 1.0));
    }
    EXPECT_LE(error, 1e-5) << "TransferFunctionDerivative disagrees with the central difference "
                              "of TransferFunction (relative error "
                           << error << ")";
  }
  for (const auto& mode : model.UnstableModes()) {
    SCOPED_TRACE("unstable mode " + std::to_string(mode.eigenvalue));
    EXPECT_GE(mode.eigenvalue, 0.0) << "an unstable mode must have Re >= 0";
    EXPECT_EQ(mode.output_coupling.size(), q) << "output coupling C phi needs q entries";
    EXPECT_EQ(mode.input_coupling.size(), m) << "input coupling <B, psi> needs m entries";
  }
  const auto eigenvalues = model.KnownEigenvalues(eigenvalue_count);
  EXPECT_LE(static_cast<int>(eigenvalues.size()), eigenvalue_count)
      << "KnownEigenvalues(" << eigenvalue_count << ") returned more eigenvalues";
  for (std::size_t i = 1; i < eigenvalues.size(); ++i) {
    const double tolerance = 1e-9 * std::max(1.0, std::abs(eigenvalues[i]));
    EXPECT_LE(eigenvalues[i].real(), eigenvalues[i - 1].real() + tolerance)
        << "KnownEigenvalues are not in order of decreasing real part at index " << i;
  }
}

inline std::string OrdersLine(const ConformanceReport& report) {
  std::ostringstream out;
  out << "observed orders (declared " << report.declared_order << "):";
  for (const auto& check : report.transfer) {
    out << "  s=" << FormatComplex(check.s) << ": ";
    if (std::isinf(check.observed_order)) {
      out << "exact";
    } else {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.2f", check.observed_order);
      out << buffer;
    }
  }
  return out.str();
}

}  // namespace detail

/// Runs the whole suite on one configuration (what each PDEODE_PLUGIN_CONFORMANCE line calls).
inline void CheckPlugin(const PluginCase& c) {
  SCOPED_TRACE(detail::Describe(c));
  detail::Registry host;
  namespace fs = std::filesystem;
  // 1. Load through the host's registry (descriptor, fingerprint, factory).
  try {
    if (fs::is_directory(c.location)) {
      host.registry->ScanFolder(c.location);
    } else {
      ASSERT_TRUE(fs::exists(c.location)) << "no plugin folder or file " << c.location;
      host.registry->LoadFile(c.location);
    }
  } catch (const Error& error) {
    FAIL() << "loading " << c.location << " failed: " << error.what();
  }
  ASSERT_TRUE(host.registry->Has(c.plugin))
      << "no plugin '" << c.plugin << "' in " << c.location << "; registry log:\n"
      << host.log.str();
  const PdePlugin& plugin = host.registry->Get(c.plugin);
  EXPECT_FALSE(plugin.Description().empty()) << "Description() is empty";

  // 2. The schema.
  {
    SCOPED_TRACE("schema");
    detail::CheckSchema(c.plugin, plugin.Schema());
  }

  // 3. The model.
  std::map<std::string, RawParameter> raw;
  for (const auto& [key, value] : c.parameters) {
    raw[key] = RawParameter{value, "PDEODE_PLUGIN_CONFORMANCE"};
  }
  PdeModelPtr model;
  try {
    model = host.registry->CreateModel(c.plugin, raw, "parameters");
  } catch (const Error& error) {
    FAIL() << "CreateModel failed: " << error.what();
  }
  ASSERT_TRUE(model != nullptr);
  const ModelInfo info = model->Info();
  EXPECT_FALSE(info.roles.empty()) << "Info().roles is empty";
  EXPECT_FALSE(info.input_names.empty()) << "Info().input_names is empty";
  EXPECT_FALSE(info.output_names.empty()) << "Info().output_names is empty";
  EXPECT_FALSE(info.description.empty()) << "Info().description is empty";
  EXPECT_GE(info.default_resolution, 2) << "Info().default_resolution";
  EXPECT_GT(info.declared_order, 0.0) << "Info().declared_order";
  EXPECT_TRUE(std::isfinite(info.stable_part_abscissa)) << "Info().stable_part_abscissa";

  // 4. Shapes of both views.
  std::vector<int> resolutions = c.options.resolutions;
  if (resolutions.empty()) {
    const int n = std::max(info.default_resolution, 8);
    resolutions = {n / 2, n, 2 * n};
  }
  for (int resolution : resolutions) {
    const DiscreteSystem system = model->Discretize(resolution);
    detail::CheckDiscreteShapes(info, system, resolution);
  }
  if (::testing::Test::HasFatalFailure()) return;
  detail::CheckExactView(*model, info,
                         c.options.points.empty() ? DefaultConformancePoints() : c.options.points,
                         c.options.eigenvalue_count);
  if (::testing::Test::HasFailure()) return;  // shapes first: RunConformance assumes them

  // 5. The conformance check proper.
  ConformanceReport report;
  try {
    report = RunConformance(*model, c.plugin, c.options);
  } catch (const Error& error) {
    FAIL() << "RunConformance threw: " << error.what();
  }
  std::cout << report.ToText() << "  " << detail::OrdersLine(report) << "\n" << std::flush;
  ::testing::Test::RecordProperty("observed_orders", detail::OrdersLine(report));
  if (!report.passed()) {
    std::string failures;
    for (const auto& line : report.failures) failures += "\n  - " + line;
    ADD_FAILURE() << "conformance failed for " << detail::Describe(c) << ":" << failures << "\n"
                  << report.ToText();
  }
}

inline void CheckPlugin(const std::filesystem::path& location, const std::string& plugin,
                        const Assignments& parameters) {
  CheckPlugin(PluginCase{plugin, parameters, location, {}});
}

}  // namespace pdeode::conformance_suite

/// PDEODE_PLUGIN_CONFORMANCE(TestName, "plugin", {{"key", "value"}, ...});  ({} = defaults)
/// Loads the plugin from the build's plugin folder (PDEODE_TEST_PLUGIN_DIR).
#define PDEODE_PLUGIN_CONFORMANCE(TestName, plugin_name, ...)                             \
  TEST(PluginConformance, TestName) {                                                     \
    ::pdeode::conformance_suite::CheckPlugin(PDEODE_CONFORMANCE_DEFAULT_DIR, plugin_name, \
                                             ::pdeode::conformance_suite::Assignments     \
                                             __VA_ARGS__);                                \
  }                                                                                       \
  static_assert(true, "")

/// PDEODE_PLUGIN_CONFORMANCE_AT(TestName, folder_or_file, "plugin", {{"key", "value"}, ...});
#define PDEODE_PLUGIN_CONFORMANCE_AT(TestName, location, plugin_name, ...)                \
  TEST(PluginConformance, TestName) {                                                     \
    ::pdeode::conformance_suite::CheckPlugin(location, plugin_name,                       \
                                             ::pdeode::conformance_suite::Assignments     \
                                             __VA_ARGS__);                                \
  }                                                                                       \
  static_assert(true, "")

#ifdef PDEODE_TEST_PLUGIN_DIR
#define PDEODE_CONFORMANCE_DEFAULT_DIR ::std::filesystem::path(PDEODE_TEST_PLUGIN_DIR)
#else
#define PDEODE_CONFORMANCE_DEFAULT_DIR                                                      \
  ([]() -> ::std::filesystem::path {                                                        \
    static_assert(sizeof(int) == 0,                                                         \
                  "define PDEODE_TEST_PLUGIN_DIR or use PDEODE_PLUGIN_CONFORMANCE_AT"); \
    return {};                                                                              \
  }())
#endif
