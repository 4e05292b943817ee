// What `pdeode run` leaves behind when things go wrong, and that it is reproducible:
//  - a run killed with SIGKILL leaves a readable prefix whose status is not `complete` (or, when
//    the kill lands inside an HDF5 flush, a file the reader refuses with an IoError);
//  - two runs of one scenario write bitwise identical trajectories (BDF+KLU and RK4);
//  - RK4 on a non-normal transport line stays bounded (the stability probe of its step);
//  - storage.compression none and deflate store the same numbers;
//  - bad scenario sections / outputs give exit code 2, one `pdeode: error:` line naming the
//    place, and no file that claims completeness (an existing file is left byte-identical).

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <thread>

#include "sim_test_util.h"

namespace pdeode::simulation::testing {
namespace {

using namespace std::chrono_literals;

/// One run of Example 5.2 killed with SIGKILL ~2.5 s into its integration: the file it left, and
/// whether it reads (docs/promises.md: a prefix of whole rows, unless the kill landed inside one of
/// HDF5's flushes, a few milliseconds of each half second, when HDF5 may refuse the metadata).
struct KilledFile {
  fs::path file;
  std::optional<RunFile> run;   ///< empty: refused, with the reader's message in `refused`
  std::string refused;
};

KilledFile KillARun(const ScratchDir& scratch, int attempt) {
  KilledFile killed{scratch / ("killed" + std::to_string(attempt) + ".h5"), std::nullopt, ""};
  // Example 5.2 on a horizon it cannot finish in the test (~2000 / 0.02 = 1e5 output rows).
  const pid_t pid = SpawnCli({"run", Ex52(), "-o", killed.file.string(), "--set", "simulation.t_end=2000"},
                             scratch / "stdout", scratch / "stderr");
  EXPECT_GT(pid, 0);
  // The file is created only after the design; then give the integration ~2.5 s (the run
  // flushes twice a second, so that is several flushes even on a loaded or sanitized build).
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!fs::exists(killed.file) && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the run ended early:\n" << ReadText(scratch / "stderr");
      return killed;
    }
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(fs::exists(killed.file)) << "no output file after 60 s";
  std::this_thread::sleep_for(2500ms);
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the run ended before it was killed";
  EXPECT_EQ(kill(pid, SIGKILL), 0);
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  try {
    killed.run = ReadRun(killed.file);
  } catch (const std::exception& error) {  // pdeode's IoError, or the test's own attribute reader
    killed.refused = error.what();
  }
  return killed;
}

TEST(KilledRun, LeavesAReadablePrefixNotMarkedComplete) {
  const ScratchDir scratch;
  // A kill inside a flush is rare (0 of 490 measured kills; it has been seen once in CI): each
  // attempt's file must read or be refused cleanly (an error naming it, never a crash or a `complete`),
  // and within three attempts one must read, so the test fails when killed files stop reading.
  std::optional<KilledFile> killed;
  for (int attempt = 0; attempt < 3 && !killed; ++attempt) {
    KilledFile next = KillARun(scratch, attempt);
    if (::testing::Test::HasFailure()) return;
    if (next.run) {
      killed = std::move(next);
    } else {
      std::printf("attempt %d: the kill landed inside a flush; HDF5 refuses the file: %s\n", attempt,
                  next.refused.c_str());
      EXPECT_NE(next.refused.find(next.file.string()), std::string::npos) << next.refused;
      try {
        EXPECT_NE(ReadStringAttribute(next.file, "/", "status"), "complete");
      } catch (const std::exception&) {
        // the status is part of what the interrupted flush left unreadable
      }
    }
  }
  ASSERT_TRUE(killed) << "three killed runs in a row left files that cannot be read back";
  const RunFile& run = *killed->run;
  const fs::path& file = killed->file;
  std::printf("killed run: status '%s', %ld rows, t from %g to %g, file %ju bytes\n", run.status.c_str(),
              static_cast<long>(run.t.size()), run.t.size() ? run.t(0) : -1.0,
              run.t.size() ? run.t(run.t.size() - 1) : -1.0, static_cast<std::uintmax_t>(fs::file_size(file)));
  EXPECT_NE(run.status, "complete");
  EXPECT_EQ(run.status, "running");
  ASSERT_GT(run.t.size(), 0) << "nothing of the trajectory survived the kill";
  EXPECT_EQ(run.t(0), 0.0);
  for (Eigen::Index i = 1; i < run.t.size(); ++i) {
    ASSERT_GT(run.t(i), run.t(i - 1)) << "row " << i;
    // The output grid is k · dt_output (0.02), written as k * dt.
    ASSERT_NEAR(run.t(i), 0.02 * static_cast<double>(i), 1e-9) << "row " << i;
  }
  // The rows that are there are whole rows: w has as many, and they are finite.
  EXPECT_GE(run.w.rows(), 1);
  EXPECT_TRUE(run.w.allFinite());
  EXPECT_LE(std::abs(run.w.rows() - run.t.size()), 64);  // at most one buffered chunk (64 rows) apart
  // The prefix is the run it claims to be: w(0) is the scenario's w0.
  EXPECT_EQ(run.w(0, 0), -1.0);
  EXPECT_EQ(run.w(0, 1), 2.0);
  // No metrics were written: they exist only for finished runs.
  const H5File h5(file, H5File::Mode::kReadOnly);
  EXPECT_FALSE(h5.Exists("/metrics/final_norm"));
}

void ExpectIdenticalRuns(const std::string& scenario, const std::vector<std::string>& sets) {
  const ScratchDir scratch;
  RunOk(scenario, scratch / "a.h5", sets);
  RunOk(scenario, scratch / "b.h5", sets);
  const RunFile a = ReadRun(scratch / "a.h5"), b = ReadRun(scratch / "b.h5");
  ASSERT_EQ(a.status, "complete");
  ASSERT_EQ(b.status, "complete");
  ASSERT_EQ(a.w.rows(), b.w.rows());
  ASSERT_EQ(a.w.cols(), b.w.cols());
  ASSERT_EQ(a.u.rows(), b.u.rows());
  ASSERT_EQ(a.u.cols(), b.u.cols());
  // Bitwise: same bytes, not merely close (NaN-safe through memcmp).
  EXPECT_EQ(std::memcmp(a.t.data(), b.t.data(), sizeof(double) * a.t.size()), 0);
  EXPECT_EQ(std::memcmp(a.w.data(), b.w.data(), sizeof(double) * a.w.size()), 0);
  EXPECT_EQ(std::memcmp(a.u.data(), b.u.data(), sizeof(double) * a.u.size()), 0);
  EXPECT_GT(a.w.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Reproducibility, TwoRunsOfExample51AreBitwiseEqual) {
  // Output feedback, BDF + KLU.
  ExpectIdenticalRuns(Ex51(), {"pde.resolution=50", "simulation.t_end=5"});
}

TEST(Reproducibility, TwoRunsOfExample52AreBitwiseEqual) {
  // Observer, RK4 at its stable step, with the input sin 5t.
  ExpectIdenticalRuns(Ex52(), {"pde.resolution=50", "simulation.t_end=2"});
}

/// Runs the CLI on a case that must fail with a clear error.
CliResult ExpectCleanFailure(const std::vector<std::string>& args, const std::vector<std::string>& names) {
  const CliResult result = RunCli(args);
  EXPECT_EQ(result.exit_code, 2) << "stderr:\n" << result.err;
  const auto errors = LinesStartingWith(result.err, "pdeode: error:");
  EXPECT_EQ(errors.size(), 1u) << "stderr:\n" << result.err;
  for (const auto& name : names) {
    EXPECT_NE(result.err.find(name), std::string::npos) << "the error does not name '" << name << "':\n" << result.err;
  }
  // Nothing else on stderr but the announcement `pdeode run X -> FILE` (printed before the run
  // starts): no stack traces, no HDF5 error stacks, no unexpected-failure lines.
  std::istringstream lines(result.err);
  for (std::string line; std::getline(lines, line);) {
    const bool error = line.rfind("pdeode: error:", 0) == 0;
    const bool banner = line.rfind("pdeode run ", 0) == 0;
    EXPECT_TRUE(error || banner) << "unexpected stderr line: '" << line << "'";
  }
  std::printf("  exit %d: %s\n", result.exit_code, errors.empty() ? "(no error line)" : errors[0].c_str());
  return result;
}

/// No file, or none that says it is complete.
void ExpectNothingComplete(const fs::path& file) {
  if (!fs::exists(file)) return;
  ADD_FAILURE() << file << " was created by a run that failed";
  try {
    EXPECT_NE(ReadStringAttribute(file, "/", "status"), "complete");
  } catch (const std::exception&) {
    // Unreadable is not a claim of completeness.
  }
}

TEST(BadScenario, InputExpressionThatDoesNotParse) {
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectCleanFailure({"run", Fixture("bad_input_expression.yaml"), "-o", file.string()}, {"simulation.input[0]"});
  ExpectNothingComplete(file);
  // The same through --set.
  ExpectCleanFailure({"run", Ex52(), "-o", file.string(), "--set", "simulation.input=[\"sin(5*\"]"},
                     {"simulation.input[0]"});
  ExpectNothingComplete(file);
}

TEST(BadScenario, InitialProfileThatDoesNotParse) {
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectCleanFailure({"run", Fixture("bad_initial_profile.yaml"), "-o", file.string()},
                     {"simulation.initial_profiles.z"});
  ExpectNothingComplete(file);
}

TEST(BadScenario, UnknownSimulationKey) {
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectCleanFailure({"run", Fixture("unknown_simulation_key.yaml"), "-o", file.string()},
                     {"unknown_simulation_key.yaml:", "t_ned"});
  ExpectNothingComplete(file);
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "simulation.horizon=5"}, {"horizon"});
  ExpectNothingComplete(file);
}

TEST(BadScenario, NegativeEndTime) {
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectCleanFailure({"run", Fixture("negative_t_end.yaml"), "-o", file.string()},
                     {"negative_t_end.yaml:", "simulation.t_end"});
  ExpectNothingComplete(file);
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "simulation.t_end=-5"}, {"simulation.t_end"});
  ExpectNothingComplete(file);
}

// The integration's least work is estimated before it starts (docs/promises.md): above a day it is
// refused, naming the key to change, and nothing is written. Here RK4 at N = 1000 to t = 10^4 (its
// stable step is about 6e-7: 7e10 products of a 2006-state loop, days at any plausible speed), and
// a max_step that asks for 1e13 steps.
TEST(BadScenario, AnIntegrationOfMoreThanADayIsRefusedBeforeItStarts) {
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "pde.resolution=1000", "--set",
                      "simulation.integrator=rk4", "--set", "simulation.t_end=10000", "--set",
                      "simulation.dt_output=0.5"},
                     {"simulation.integrator", "more than the day a run may take", "bdf"});
  EXPECT_FALSE(fs::exists(file));
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "pde.resolution=50", "--set",
                      "simulation.max_step=1e-12", "--set", "simulation.t_end=10"},
                     {"simulation.max_step", "more than the day a run may take", "raise simulation.max_step"});
  EXPECT_FALSE(fs::exists(file));
  // RK4 whose step max_step sets: the advice is max_step's, not "choose bdf".
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "pde.resolution=50", "--set",
                      "simulation.integrator=rk4", "--set", "simulation.max_step=1e-9"},
                     {"--set simulation.max_step:", "sets RK4's step", "raise it"});
  EXPECT_FALSE(fs::exists(file));
}

// A named pipe as the scenario is read when a writer comes; until then the wait is said (it used
// to hang in open() without a word).
TEST(BadScenario, APipeWithoutAWriterSaysItWaits) {
  const ScratchDir scratch;
  const auto pipe = scratch / "scenario.yaml";
  ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
  const pid_t pid = SpawnCli({"design", pipe.string(), "--set", "pde.resolution=20"}, scratch / "stdout",
                             scratch / "stderr");
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (ReadText(scratch / "stderr").find("waiting for a writer") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_NE(ReadText(scratch / "stderr").find(pipe.string() + ": a pipe with no data yet: waiting for a writer"),
            std::string::npos)
      << ReadText(scratch / "stderr");
  { std::ofstream(pipe) << ReadText(Ex51()); }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << ReadText(scratch / "stderr");
}

TEST(TransportRk4, AnOpenDelayLineWithAProfileStaysBoundedAndMatchesBdf) {
  // Second-order upwind transport is non-normal: at N = 50 the step from its spectral radius
  // (Courant number 1.57, capped to 1.0 by dt_output) blew the profile up to 9e7; the stability
  // probe cuts it to 0.5. z(x, 0) = x (1 − x) (peak 1/4) leaves the line at speed 1.
  const ScratchDir scratch;
  const std::string scenario = std::string(PDEODE_SOURCE_DIR) + "/scenarios/compare_transport_delay.yaml";
  const std::vector<std::string> sets = {"pde.resolution=50", "simulation.loop=open", "simulation.t_end=5",
                                         "simulation.initial_profiles.z=x*(1-x)"};
  auto with = [&](const std::string& integrator) {
    auto all = sets;
    all.push_back("simulation.integrator=" + integrator);
    return all;
  };
  RunOk(scenario, scratch / "rk4.h5", with("rk4"));
  RunOk(scenario, scratch / "bdf.h5", with("bdf"));
  const H5File a(scratch / "rk4.h5", H5File::Mode::kReadOnly), b(scratch / "bdf.h5", H5File::Mode::kReadOnly);
  EXPECT_LE(a.GetRealAttribute("/", "integrator_step") * 50, 0.70);  // ν within RK4's bound
  // The discrete maximum principle of the exact shift, up to the scheme's small overshoot.
  EXPECT_LE(a.ReadMatrix("/trajectory/z/z").cwiseAbs().maxCoeff(), 0.2501);
  // Measured: 8e-6 (both integrate the same semi-discrete system).
  EXPECT_LT((a.ReadMatrix("/trajectory/w") - b.ReadMatrix("/trajectory/w")).cwiseAbs().maxCoeff(), 1e-4);
}

/// The number of HDF5 filters on a dataset (shuffle and deflate: 2).
int FilterCount(const fs::path& file, const std::string& dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  const hid_t properties = H5Dget_create_plist(d);
  const int count = H5Pget_nfilters(properties);
  H5Pclose(properties);
  H5Dclose(d);
  H5Fclose(f);
  return count;
}

TEST(Storage, UncompressedRunStoresTheSameNumbers) {
  const ScratchDir scratch;
  const auto packed = scratch / "packed.h5", plain = scratch / "plain.h5";
  RunOk(Ex51(), packed, {"pde.resolution=50", "simulation.t_end=5", "storage.compression=deflate"});
  RunOk(Ex51(), plain, {"pde.resolution=50", "simulation.t_end=5"});  // none is the default
  EXPECT_EQ(FilterCount(packed, "/trajectory/z/z"), 2);
  EXPECT_EQ(FilterCount(plain, "/trajectory/z/z"), 0);
  const H5File a(packed, H5File::Mode::kReadOnly), b(plain, H5File::Mode::kReadOnly);
  for (const char* path : {"/trajectory/w", "/trajectory/u", "/trajectory/z/z"}) {
    const Eigen::MatrixXd x = a.ReadMatrix(path), y = b.ReadMatrix(path);
    ASSERT_EQ(x.rows(), y.rows()) << path;
    EXPECT_EQ(std::memcmp(x.data(), y.data(), sizeof(double) * x.size()), 0) << path;  // lossless
  }
  ExpectCleanFailure({"run", Ex51(), "-o", (scratch / "bad.h5").string(), "--set", "storage.compression=zip"},
                     {"storage.compression", "deflate", "none"});
  ExpectNothingComplete(scratch / "bad.h5");
}

/// Rows 0, k, 2k, ... and columns `columns` of a full trajectory.
Eigen::MatrixXd EveryKthRow(const Eigen::MatrixXd& full, int k, const std::vector<int>& columns) {
  Eigen::MatrixXd picked((full.rows() + k - 1) / k, static_cast<Eigen::Index>(columns.size()));
  for (Eigen::Index i = 0; i < picked.rows(); ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) picked(i, static_cast<Eigen::Index>(j)) = full(i * k, columns[j]);
  }
  return picked;
}

TEST(Storage, DecimatedProfilesAreTheFullRunsRowsAtTheChosenNodes) {
  // The damped wave (two profiles) at N = 50: 51 nodes. nodes = 8 asks for stride ⌈50/7⌉ = 8:
  // nodes 0, 8, ..., 48 and the last one, 50. every = 3 keeps output rows 0, 3, 6, ...
  const ScratchDir scratch;
  const auto full = scratch / "full.h5", thin = scratch / "thin.h5", none = scratch / "none.h5";
  const std::vector<std::string> sets{"pde.resolution=50", "simulation.t_end=2"};
  RunOk(Ex52(), full, sets);
  auto thin_sets = sets;
  thin_sets.insert(thin_sets.end(), {"storage.profiles.every=3", "storage.profiles.nodes=8"});
  RunOk(Ex52(), thin, thin_sets);
  const std::vector<int> expected_nodes{0, 8, 16, 24, 32, 40, 48, 50};
  const H5File a(full, H5File::Mode::kReadOnly), b(thin, H5File::Mode::kReadOnly);
  const Eigen::MatrixXd index = b.ReadMatrix("/grid/node_index");
  ASSERT_EQ(index.size(), 8);
  for (int j = 0; j < 8; ++j) EXPECT_EQ(index(j), expected_nodes[static_cast<std::size_t>(j)]);
  EXPECT_EQ(b.GetRealAttribute("/grid", "plugin_nodes"), 51.0);
  const Eigen::MatrixXd x_full = a.ReadMatrix("/grid/x"), x_thin = b.ReadMatrix("/grid/x");
  ASSERT_EQ(x_full.size(), 51);
  for (int j = 0; j < 8; ++j) EXPECT_EQ(x_thin(j), x_full(expected_nodes[static_cast<std::size_t>(j)]));
  for (const char* profile : {"/trajectory/z/displacement", "/trajectory/z/velocity"}) {
    const Eigen::MatrixXd stored = b.ReadMatrix(profile);
    const Eigen::MatrixXd expected = EveryKthRow(a.ReadMatrix(profile), 3, expected_nodes);
    ASSERT_EQ(stored.rows(), expected.rows()) << profile;
    ASSERT_EQ(stored.cols(), 8) << profile;
    EXPECT_EQ((stored - expected).cwiseAbs().maxCoeff(), 0.0) << profile;  // same run, fewer values
    EXPECT_EQ(b.GetRealAttribute(profile, "every"), 3.0);
  }
  for (const char* signal : {"/trajectory/t", "/trajectory/w", "/trajectory/y"}) {
    EXPECT_EQ((a.ReadMatrix(signal) - b.ReadMatrix(signal)).cwiseAbs().maxCoeff(), 0.0) << signal;
  }
  auto none_sets = sets;
  none_sets.push_back("storage.profiles.nodes=none");
  RunOk(Ex52(), none, none_sets);
  const H5File c(none, H5File::Mode::kReadOnly);
  EXPECT_FALSE(c.Exists("/trajectory/z/displacement"));
  EXPECT_FALSE(c.Exists("/grid/node_index"));
  EXPECT_EQ(c.ReadMatrix("/grid/x").size(), 51);
  EXPECT_EQ((a.ReadMatrix("/trajectory/w") - c.ReadMatrix("/trajectory/w")).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Storage, ControllerStateLeftOutChangesNothingElse) {
  // Example 5.1's output feedback: /trajectory/controller holds the controller's copy of the
  // cascade (N + 3 values a row). Left out, every other dataset is the full run's, bit for bit.
  const ScratchDir scratch;
  const auto full = scratch / "full.h5", lean = scratch / "lean.h5";
  const std::vector<std::string> sets{"pde.resolution=40", "simulation.t_end=3"};
  RunOk(Ex51(), full, sets);
  auto lean_sets = sets;
  lean_sets.push_back("storage.controller=none");
  RunOk(Ex51(), lean, lean_sets);
  const H5File a(full, H5File::Mode::kReadOnly), b(lean, H5File::Mode::kReadOnly);
  EXPECT_EQ(a.ReadMatrix("/trajectory/controller").cols(), 43);
  EXPECT_FALSE(b.Exists("/trajectory/controller"));
  EXPECT_FALSE(b.Exists("/trajectory/controller_state"));
  for (const char* dataset : {"/trajectory/t", "/trajectory/w", "/trajectory/u", "/trajectory/y", "/trajectory/z/z",
                              "/metrics/control_energy", "/metrics/decay_rate_fit"}) {
    EXPECT_EQ((a.ReadMatrix(dataset) - b.ReadMatrix(dataset)).cwiseAbs().maxCoeff(), 0.0) << dataset;
  }
  ExpectCleanFailure({"run", Ex51(), "-o", (scratch / "bad.h5").string(), "--set", "storage.controller=some"},
                     {"storage.controller", "all", "none"});
}

TEST(Storage, BadProfileChoicesNameTheirKey) {
  const ScratchDir scratch;
  const auto file = scratch / "bad.h5";
  for (const char* set : {"storage.profiles.every=0", "storage.profiles.every=1.5"}) {
    ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", set}, {"storage.profiles.every"});
    ExpectNothingComplete(file);
  }
  for (const char* set : {"storage.profiles.nodes=1", "storage.profiles.nodes=some", "storage.profiles.nodes=-4"}) {
    ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", set},
                       {"storage.profiles.nodes", "all, none, or a node count"});
    ExpectNothingComplete(file);
  }
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "storage.profiles.stride=2"},
                     {"storage.profiles", "stride"});
}

TEST(BadScenario, PluginMessagesNameTheKeyTheyWereGiven) {
  // The plugin's own checks (beyond the schema) name perturb.parameters for the simulated PDE.
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "perturb.parameters.a=-1"},
                     {"perturb.parameters.a = '-1'", "diffusivity must be > 0"});
  ExpectNothingComplete(file);
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "pde.parameters.a=-1"},
                     {"pde.parameters.a = '-1'"});
  ExpectNothingComplete(file);
}

// A folder that cannot be made (in /proc, whoever runs the test: root too) is a clean failure
// naming the path; a missing folder that can be made is created (input_limits_test).
TEST(BadOutput, PathThatCannotBeWritten) {
  const fs::path file = "/proc/pdeode-cannot-write/x.h5";
  ASSERT_FALSE(fs::exists(file.parent_path()));
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "pde.resolution=20", "--set",
                      "simulation.t_end=0.1"},
                     {"/proc/pdeode-cannot-write/x.h5", "cannot create the folder"});
  EXPECT_FALSE(fs::exists(file.parent_path()));
}

TEST(BadOutput, ExistingFileWithoutForceIsLeftUntouched) {
  const ScratchDir scratch;
  const auto file = scratch / "existing.h5";
  // A finished run (cheap: open loop, coarse, short) ...
  RunOk(Ex51(), file, {"simulation.loop=open", "pde.resolution=20", "simulation.t_end=0.1"});
  const std::string before = ReadText(file);
  const auto time_before = fs::last_write_time(file);
  ASSERT_FALSE(before.empty());
  // ... is not overwritten by a second run without --force.
  ExpectCleanFailure({"run", Ex51(), "-o", file.string(), "--set", "pde.resolution=20", "--set",
                      "simulation.t_end=0.1"},
                     {file.string(), "--force"});
  EXPECT_EQ(ReadText(file), before) << "the existing file changed";
  EXPECT_EQ(fs::last_write_time(file), time_before);
  EXPECT_EQ(ReadRun(file).status, "complete");
}

}  // namespace
}  // namespace pdeode::simulation::testing

namespace pdeode::simulation::testing {
namespace {

TEST(RunFileApi, StatusReadsBackThroughH5File) {
  // The documented way to read a run's status in C++ (storage/h5_file.h). Fails while
  // H5File::GetStringAttribute reads the UTF-8 attribute into an ASCII memory type (HDF5 does
  // not convert between character sets); the other tests read it with ReadStringAttribute.
  const ScratchDir scratch;
  const auto file = scratch / "open.h5";
  RunOk(Ex51(), file, {"simulation.loop=open", "pde.resolution=20", "simulation.t_end=0.1"});
  ASSERT_EQ(ReadStringAttribute(file, "/", "status"), "complete");
  const H5File h5(file, H5File::Mode::kReadOnly);
  std::string status;
  EXPECT_NO_THROW(status = h5.GetStringAttribute("/", "status"));
  EXPECT_EQ(status, "complete");
}

}  // namespace
}  // namespace pdeode::simulation::testing
