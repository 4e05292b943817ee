// `pdeode compare` end to end: the printed table, the files, the plots, and bad input.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>

#include "compare_test_util.h"

namespace pdeode::analysis::testing {
namespace {

struct Output {
  int status{-1};
  std::string text;  ///< stdout and stderr
};

Output RunCli(const std::string& arguments) {
  const std::string command = std::string(PDEODE_CLI) + " " + arguments + " 2>&1";
  Output out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out.text += buffer;
  const int status = pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

bool PythonCanPlot() { return std::system("/usr/bin/python3 -c 'import h5py, matplotlib' >/dev/null 2>&1") == 0; }

TEST(CompareCli, PrintsTheTableAndWritesFilesAndPlots) {
  ScratchDir dir;
  const Output out = RunCli("compare " + ScenarioFile("compare_heat_dirichlet.yaml") + " -o " + dir.path().string() +
                            " --set pde.resolution=30 --set simulation.t_end=4 --no-margin");
  ASSERT_EQ(out.status, 0) << out.text;
  EXPECT_NE(out.text.find("| decay rate, fit [window] |"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("| robustness margin (generator_scale) | not computed | not computed |"),
            std::string::npos)
      << out.text;
  for (const char* name : {"comparison.md", "comparison.csv", "compare_heat_dirichlet_sylvester.h5",
                           "compare_heat_dirichlet_backstepping.h5"}) {
    EXPECT_TRUE(fs::exists(dir.path() / name)) << name;
  }
  if (!PythonCanPlot()) GTEST_SKIP() << "python3-h5py / python3-matplotlib missing: plots not checked";
  for (const char* name : {"compare_heat_dirichlet_norm.png", "compare_heat_dirichlet_u.png"}) {
    ASSERT_TRUE(fs::exists(dir.path() / name)) << name << "\n" << out.text;
    EXPECT_GT(fs::file_size(dir.path() / name), 1000u) << name;
  }
}

TEST(CompareCli, BadInputFailsCleanly) {
  ScratchDir dir;
  const Output missing = RunCli("compare " + (dir.path() / "nope.yaml").string() + " -o " + dir.path().string());
  EXPECT_EQ(missing.status, 2) << missing.text;
  EXPECT_NE(missing.text.find("nope.yaml"), std::string::npos) << missing.text;
  const Output design = RunCli("compare " + ScenarioFile("compare_heat_dirichlet.yaml") + " --designs lqr -o " +
                               dir.path().string());
  EXPECT_NE(design.status, 0) << design.text;
  EXPECT_NE(design.text.find("lqr"), std::string::npos) << design.text;
  const Output key = RunCli("compare " + ScenarioFile("compare_heat_dirichlet.yaml") +
                            " --set compare.margin.maximum=3 -o " + dir.path().string());
  EXPECT_EQ(key.status, 2) << key.text;
  EXPECT_NE(key.text.find("maximum"), std::string::npos) << key.text;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace pdeode::analysis::testing
