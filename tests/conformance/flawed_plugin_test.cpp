// Plugins with one deliberate defect each (tests/verification/lumped_mass_rod.cpp, built once per
// defect by tests/conformance/CMakeLists.txt): every defect must be caught by the GoogleTest kit
// and by `pdeode plugin-check` (with --each where it hides at the defaults), with its reason; an
// honest first-order scheme declared as order 1 must pass; and a plugin that breaks the contract
// (a wrongly sized B_h, a non-finite G(s), a non-symmetric Gram matrix) must be refused by the
// host in every command with exit 2 and a message naming the plugin and the method (also a
// profile input map of the wrong size).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <sstream>

#include <string>
#include <vector>

#include "pdeode/pde/conformance.h"
#include "pdeode/testing/conformance_suite.h"
#include "tests/simulation/sim_test_util.h"

namespace {

using pdeode::conformance_suite::Assignments;
using pdeode::conformance_suite::ConformanceFailures;
using pdeode::conformance_suite::PluginCase;
using pdeode::simulation::testing::CliResult;
using pdeode::simulation::testing::RunCli;

std::vector<std::string> Failures(const std::string& defect, const Assignments& parameters = {}) {
  return ConformanceFailures(
      PluginCase{"lumped_mass_rod_" + defect, parameters, PDEODE_FLAWED_PLUGIN_DIR, {}});
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

/// Whether some failure line contains `needle`.
bool Names(const std::vector<std::string>& failures, const std::string& needle) {
  for (const auto& line : failures) {
    if (line.find(needle) != std::string::npos) return true;
  }
  return false;
}

TEST(FlawedPluginKit, TheCorrectRodPassesAtAndOffItsDefaults) {
  EXPECT_TRUE(Failures("correct").empty()) << Joined(Failures("correct"));
  EXPECT_TRUE(Failures("correct", {{"reaction", "0.5"}}).empty()) << Joined(Failures("correct", {{"reaction", "0.5"}}));
  EXPECT_TRUE(Failures("correct", {{"reaction", "-0.5"}, {"mass", "2"}}).empty());
}

TEST(FlawedPluginKit, EachDefectIsCaughtWithItsReason) {
  const auto mass = Failures("mass_in_g");
  EXPECT_TRUE(Names(mass, "G_h(s) at s =")) << Joined(mass);
  const auto eigenvalues = Failures("eigenvalues");
  EXPECT_TRUE(Names(eigenvalues, "eigenvalue -")) << Joined(eigenvalues);
  const auto abscissa = Failures("abscissa_doubled");
  EXPECT_TRUE(Names(abscissa, "spectrum: max Re sigma(A_h)")) << Joined(abscissa);
  const auto coupling = Failures("correct", {{"wrong_coupling", "true"}});
  EXPECT_TRUE(Names(coupling, "unstable mode 0: the residue of G")) << Joined(coupling);
  EXPECT_TRUE(Names(coupling, "discrete input coupling")) << Joined(coupling);
}

TEST(FlawedPluginKit, ASignErrorThatVanishesAtTheDefaultsShowsOffThem) {
  EXPECT_TRUE(Failures("reaction_sign").empty()) << "r = 0 hides the sign of r";
  const auto off = Failures("reaction_sign", {{"reaction", "0.5"}});
  EXPECT_TRUE(Names(off, "G_h(s) at s =")) << Joined(off);
}

TEST(FlawedPluginKit, AnHonestFirstOrderSchemeDeclaredAsSuchPasses) {
  const auto failures = Failures("first_order");
  EXPECT_TRUE(failures.empty()) << Joined(failures);
}

TEST(FlawedPluginKit, ContractBreachesNameTheMethod) {
  EXPECT_TRUE(Names(Failures("b_shape"), "Discretize(50): B_h is 50 x 1, expected 51 x 1"))
      << Joined(Failures("b_shape"));
  EXPECT_TRUE(Names(Failures("nonfinite_g"), "TransferFunction(")) << Joined(Failures("nonfinite_g"));
  EXPECT_TRUE(Names(Failures("asymmetric_gram"), "gram is not symmetric")) << Joined(Failures("asymmetric_gram"));
  EXPECT_TRUE(Names(Failures("input_map_shape"), "profile 'z' has a 50 x 1 input map, expected 51 x 1"))
      << Joined(Failures("input_map_shape"));
}

// ---- plugin-check on the command line ----------------------------------------------------------

CliResult PluginCheck(const std::string& defect, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"--plugin-path", PDEODE_FLAWED_PLUGIN_DIR, "plugin-check",
                                   "lumped_mass_rod_" + defect};
  args.insert(args.end(), extra.begin(), extra.end());
  return RunCli(args);
}

TEST(FlawedPluginCheck, TextOutputGivesEveryReason) {
  const CliResult correct = PluginCheck("correct", {"--each"});
  EXPECT_EQ(correct.exit_code, 0) << correct.out << correct.err;
  EXPECT_NE(correct.out.find("reaction="), std::string::npos) << "--each varies the real parameters:\n" << correct.out;

  const CliResult mass = PluginCheck("mass_in_g");
  EXPECT_EQ(mass.exit_code, 1) << mass.out << mass.err;
  EXPECT_NE(mass.out.find("    - G_h(s) at s = "), std::string::npos) << mass.out;

  const CliResult abscissa = PluginCheck("abscissa_doubled");
  EXPECT_EQ(abscissa.exit_code, 1);
  EXPECT_NE(abscissa.out.find("    - spectrum: max Re sigma(A_h)"), std::string::npos) << abscissa.out;

  const CliResult coupling = PluginCheck("correct", {"--set", "wrong_coupling=true"});
  EXPECT_EQ(coupling.exit_code, 1);
  EXPECT_NE(coupling.out.find("    - unstable mode 0: the residue of G"), std::string::npos) << coupling.out;

  const CliResult first_order = PluginCheck("first_order", {"--each"});
  EXPECT_EQ(first_order.exit_code, 0) << first_order.out;
}

TEST(FlawedPluginCheck, JsonOutputParsesAndCarriesTheSameChecks) {
  // The JSON a script reads must be valid JSON with the same verdict and reasons as the text.
  const CliResult mass = PluginCheck("mass_in_g", {"--json"});
  EXPECT_EQ(mass.exit_code, 1) << mass.out << mass.err;
  const nlohmann::json report = nlohmann::json::parse(mass.out);
  EXPECT_EQ(report.at("plugin"), "lumped_mass_rod_mass_in_g");
  EXPECT_FALSE(report.at("passed").get<bool>());
  ASSERT_FALSE(report.at("failures").empty());
  EXPECT_EQ(report.at("failures")[0].get<std::string>().rfind("G_h(s) at s = ", 0), 0u) << mass.out;
  ASSERT_FALSE(report.at("transfer").empty());
  EXPECT_EQ(report.at("transfer")[0].at("errors").size(), report.at("resolutions").size());

  const CliResult correct = PluginCheck("correct", {"--json", "--each"});  // one object per line
  EXPECT_EQ(correct.exit_code, 0) << correct.out << correct.err;
  std::istringstream lines(correct.out);
  int objects = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const nlohmann::json each = nlohmann::json::parse(line);
    EXPECT_TRUE(each.at("passed").get<bool>()) << line;
    ++objects;
  }
  EXPECT_GT(objects, 1);
}

TEST(ConformanceJson, MessagesWithQuotesNewlinesAndControlsStayOneValidValue) {
  pdeode::ConformanceReport report;
  report.plugin = "odd\"name";
  report.failures = {"line one\nline two \"quoted\" back\\slash \t tab \x01", "\xff not UTF-8"};
  report.declared_order = std::numeric_limits<double>::quiet_NaN();
  const std::string text = report.ToJson();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;  // one line
  const nlohmann::json parsed = nlohmann::json::parse(text);
  EXPECT_EQ(parsed.at("plugin"), "odd\"name");
  EXPECT_EQ(parsed.at("failures")[0], report.failures[0]);
  EXPECT_TRUE(parsed.at("declared_order").is_null());
  EXPECT_EQ(parsed.at("failures")[1].get<std::string>().substr(0, 3), "\xEF\xBF\xBD");  // U+FFFD
}

TEST(FlawedPluginCheck, EachFindsTheDefectThatHidesAtTheDefaults) {
  const CliResult defaults = PluginCheck("reaction_sign");
  EXPECT_EQ(defaults.exit_code, 0) << defaults.out;
  const CliResult each = PluginCheck("reaction_sign", {"--each"});
  EXPECT_EQ(each.exit_code, 1) << each.out << each.err;
  EXPECT_NE(each.out.find("reaction=0.5"), std::string::npos) << each.out;
  EXPECT_NE(each.out.find("FAILED"), std::string::npos) << each.out;
}

// ---- the host refuses a contract breach in every command ---------------------------------------

struct Breach {
  const char* defect;
  const char* method;
};

TEST(FlawedPluginHost, EveryCommandRefusesAContractBreachNamingPluginAndMethod) {
  const std::string scenario = std::string(PDEODE_SOURCE_DIR) + "/tests/verification/data/lumped_mass_rod.yaml";
  const pdeode::testing::ScratchDir scratch;
  for (const Breach breach : {Breach{"b_shape", "Discretize(200): B_h is"},
                              Breach{"nonfinite_g", "TransferFunction("},
                              Breach{"asymmetric_gram", "gram is not symmetric"},
                              Breach{"input_map_shape", "Discretize(200): profile 'z' has a 200 x 1 input map"}}) {
    const std::string plugin = std::string("lumped_mass_rod_") + breach.defect;
    const std::vector<std::vector<std::string>> commands = {
        {"design", scenario},
        {"run", scenario, "-o", (scratch / (plugin + ".h5")).string()},
        {"compare", scenario, "-o", (scratch / (plugin + "_compare")).string()},
        {"plugin-check", plugin, "-N", "200", "-N", "400"},
    };
    for (auto args : commands) {
      SCOPED_TRACE(plugin + ": pdeode " + args.front());
      if (args.front() != "plugin-check") {
        args.insert(args.begin() + 2, {"--set", "pde.plugin=" + plugin});
      }
      args.insert(args.begin(), {"--plugin-path", PDEODE_FLAWED_PLUGIN_DIR});
      const CliResult result = RunCli(args);
      EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
      EXPECT_NE(result.err.find("plugin '" + plugin + "' broke its contract"), std::string::npos) << result.err;
      if (breach.defect != std::string("nonfinite_g") || args[2] != "plugin-check") {
        EXPECT_NE(result.err.find(breach.method), std::string::npos) << result.err;
      }
      EXPECT_EQ(result.err.find("PDEODE_DEMAND"), std::string::npos) << result.err;
    }
  }
}

}  // namespace
