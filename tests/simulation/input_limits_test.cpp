// Valid-looking inputs that used to abort, run without end, or claim a result they did not
// compute: each is refused with exit 2 and one line naming the key, or now runs to a complete,
// readable file.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "pdeode/core/memory.h"
#include "pdeode/storage/h5_file.h"
#include "pdeode/storage/run_file.h"
#include "sim_test_util.h"

namespace pdeode::simulation::testing {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Writes `text` to scratch/name and returns the path.
std::string WriteIn(const ScratchDir& scratch, const std::string& name, const std::string& text) {
  const auto path = scratch / name;
  std::ofstream(path) << text;
  return path.string();
}

/// Exit 2, exactly one `pdeode: error:` line, containing every fragment.
void ExpectRefusal(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
  const CliResult result = RunCli(args);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  const auto errors = LinesStartingWith(result.err, "pdeode: error:");
  ASSERT_EQ(errors.size(), 1u) << result.err;
  for (const auto& fragment : fragments) {
    EXPECT_NE(errors[0].find(fragment), std::string::npos) << "missing '" << fragment << "' in: " << errors[0];
  }
}

TEST(DesignLimits, PolesTooFastToPlaceAreRefusedAtTheirKey) {
  // Used to abort (exit 134) on a complex gain: K ~ 6e18 loses every digit.
  ExpectRefusal({"design", Ex51(), "--set", "design.controller.poles=[-1e6, -2e6, -3e6]"},
                {"design.controller.poles", "cannot be placed reliably"});
}

TEST(DesignLimits, AnIndefiniteLqrWeightIsNamed) {
  ExpectRefusal({"design", Ex51(), "--set", "design.controller={lqr: {Q: [[1, 0, 0], [0, -1, 0], [0, 0, 1]], R: [[1]]}}"},
                {"design.controller", "Q must be positive semidefinite"});
}

TEST(DesignLimits, ARequestBeyondTheMachinesMemoryIsRefusedWithItsEstimate) {
  // Used to end in std::bad_alloc (exit 3) or the out-of-memory killer.
  if (AvailableMemoryBytes() > 150e9) GTEST_SKIP() << "this machine could hold the request";
  ExpectRefusal({"design", Ex51(), "--set", "pde.resolution=10000000"},
                {"pde.resolution = 10000000", "needs about 90 GB", "available"});
  ExpectRefusal({"plugin-check", "diffusion", "-N", "100000000"}, {"needs about 200 GB"});
}

TEST(DesignLimits, AnUnresolvedGridIsNamedAsTheLikelyCause) {
  // A slow string (speed 0.025: a travel time of 40, the plugin's limit): on 200 nodes the
  // discrete C_h Pi_h is 7 % off the exact C1Pi, and the observer misses its poles by 19 %.
  // (It used to pass without a word; the test used speed 1e-8, which the plugin now refuses.)
  const CliResult warned = RunCli({"design", Ex52(), "--set", "pde.parameters.speed=0.025"});
  EXPECT_EQ(warned.exit_code, 0) << warned.err;
  EXPECT_NE(warned.err.find("likely cause: C1Pi (exact, from G) and C_h Pi_h (discrete) disagree"), std::string::npos)
      << warned.err;
  ExpectRefusal({"design", Ex52(), "--set", "pde.parameters.speed=0.025", "--strict"}, {"raise pde.resolution"});
  const CliResult good = RunCli({"design", Ex52()});
  EXPECT_EQ(good.err.find("likely cause"), std::string::npos) << good.err;
}

TEST(DesignLimits, StiffOrShortRodsAndAHurwitzPlantEndCleanly) {
  // Used to abort: "lu.info() == Eigen::Success" (1 mm rod, a = 2.5e5) and "schur.info()" after
  // "E is Hurwitz ... K = 0".
  EXPECT_EQ(RunCli({"design", Ex51(), "--set", "pde.parameters.a=2.5e5"}).exit_code, 0);
  // A micrometre rod: G is evaluated with 1e-5 noise after the cancellation of its mode at 0 (the
  // quadrature stalls there, and says so at once).
  ExpectRefusal({"design", Ex51(), "--set", "pde.parameters.length=1e-6"},
                {"contour quadrature stalls at a relative error of", "rescale pde.parameters"});
  const CliResult hurwitz = RunCli({"design", std::string(PDEODE_SOURCE_DIR) + "/scenarios/compare_transport_delay.yaml",
                                    "--set", "plant.E=[[-1, 0], [0, -2]]"});
  EXPECT_EQ(hurwitz.exit_code, 0) << hurwitz.err;
  EXPECT_NE(hurwitz.err.find("E is Hurwitz"), std::string::npos) << hurwitz.err;
  // 1e308 overflowed the rod's mode normalisation (a plugin-contract error): a unit mistake,
  // refused at the key.
  ExpectRefusal({"design", Ex51(), "--set", "pde.parameters.length=1e308"},
                {"pde.parameters.length", "outside the magnitudes pdeode computes with"});
}

TEST(DesignLimits, StringsBeyondWhatCanBeEvaluatedAreRefusedAtOnce) {
  // Each of these used to hang in the damped_wave model's constructor (a mode loop of 4.5e11
  // turns) or to end in a NaN transfer function blamed on the plugin.
  ExpectRefusal({"plugin-check", "damped_wave", "--set", "kelvin_voigt=1e-12", "--set", "damping=-0.6", "--set",
                 "left_boundary=fixed", "--set", "input=neumann", "--set", "output=slope"},
                {"makes about 2.47e+05 modes unstable", "at most 256"});
  ExpectRefusal({"plugin-check", "damped_wave", "--set", "kelvin_voigt=1e-9", "--set", "left_boundary=fixed", "--set",
                 "input=neumann", "--set", "output=slope"},
                {"kelvin_voigt = 1e-09 is too small", "modes (at most 1e+06)"});
  ExpectRefusal({"design", Ex52(), "--set", "pde.parameters.length=1e6"},
                {"length / speed = 1e+06", "at most 40"});
}

TEST(OutputLimits, OutputTimesAreBoundedBeforeAnythingRuns) {
  // t_end = 1e18 used to overflow the step count: zero steps, one row, NaN decay, `complete`.
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectRefusal({"run", Ex51(), "-o", file.string(), "--set", "simulation.t_end=1e18"},
                {"simulation.dt_output", "output times"});
  ExpectRefusal({"run", Ex51(), "-o", file.string(), "--set", "simulation.dt_output=1e-300"},
                {"simulation.dt_output", "output times"});
  EXPECT_FALSE(fs::exists(file));
}

TEST(OutputLimits, ATrajectoryBeyondTheLimitIsRefusedWithItsSize) {
  // Example 5.1 stores 401 rows of about 800 values (2.6 MB); a 1 MB limit refuses it, saying so.
  const ScratchDir scratch;
  const auto file = scratch / "out.h5";
  ExpectRefusal({"run", Ex51(), "-o", file.string(), "--max-output-gb", "0.001"},
                {"simulation.dt_output", "401 output rows", "GB before compression"});
  EXPECT_FALSE(fs::exists(file));
}

TEST(ReaderLimits, ALongScenarioIsStoredWhole) {
  // A scenario text above 64 KiB used to fail as an HDF5 attribute ("cannot write attribute").
  const ScratchDir scratch;
  const auto scenario = scratch / "long.yaml";
  std::ofstream(scenario) << ReadFile(Ex51()) << "# " << std::string(100000, 'x') << "\n";
  const auto file = scratch / "long.h5";
  const CliResult result = RunCli({"run", scenario.string(), "-o", file.string(), "--set", "simulation.t_end=1"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(ReadStringAttribute(file, "/", "status"), "complete");
  EXPECT_EQ(ReadStringAttribute(file, "/", "scenario_yaml").size(), ReadFile(scenario.string()).size());
}

TEST(ReaderLimits, WhatTheReaderCannotTakeWholeIsRefused) {
  const ScratchDir scratch;
  const auto write = [&](const std::string& name, const std::string& text) { return WriteIn(scratch, name, text); };
  ExpectRefusal({"design", write("two.yaml", ReadFile(Ex51()) + "---\nname: second\n")},
                {"two.yaml:", "2 YAML documents"});
  ExpectRefusal({"design", scratch.path().string()}, {"is a folder"});
  // Nine levels of nine aliases: 9^9 leaves once expanded; refused at once, not walked.
  std::string bomb = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 10; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 9; ++k) bomb += (k ? ", *a" : "*a") + std::to_string(i - 1);
    bomb += "]\n";
  }
  const auto start = std::chrono::steady_clock::now();
  ExpectRefusal({"design", write("bomb.yaml", bomb)}, {"bomb.yaml", "more than 100000 values"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
  ExpectRefusal({"design", write("huge.yaml", ReadFile(Ex51()) + "# " + std::string(2 << 20, 'x') + "\n")},
                {"huge.yaml", "a scenario is at most 1048576 bytes"});
  ExpectRefusal({"design", Ex51(), "--set", "simulation.rtol=10"}, {"simulation.rtol", "below 1"});
  ExpectRefusal({"design", Ex51(), "--set", "simulation.input=[\"sin(t)\"]"},
                {"simulation.input", "use simulation.disturbance"});
}

/// A 3 MB tmpfs at `folder` for the test's lifetime (root only; else the test is skipped).
class TinyDisk {
 public:
  explicit TinyDisk(const fs::path& folder) : folder_(folder) {
    fs::create_directories(folder_);
    const std::string command = "mount -t tmpfs -o size=3m tmpfs '" + folder_.string() + "' 2>/dev/null";
    mounted_ = std::system(command.c_str()) == 0;
  }
  ~TinyDisk() {
    if (mounted_) (void)std::system(("umount '" + folder_.string() + "'").c_str());
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path folder_;
  bool mounted_{false};
};

TEST(DiskFull, ARunOntoAFullDiskFailsCleanlyAndNothingClaimsCompleteness) {
  // Used to end in SIGSEGV at exit, with `status = complete` over data that does not read back.
  const ScratchDir scratch;
  const TinyDisk disk(scratch / "tiny");
  if (!disk.mounted()) GTEST_SKIP() << "needs root to mount a tmpfs";
  // Example 5.1 writes about 1.9 MB at N = 400 (shuffle + deflate); at N = 700 (3.2 MB) the disk
  // fills while the file is closed, at N = 900 (4.0 MB) while the trajectory is written.
  for (const char* resolution : {"700", "900"}) {
    const auto file = scratch / "tiny" / "run.h5";
    fs::remove(file);
    const CliResult result = RunCli({"run", Ex51(), "-o", file.string(), "--set", std::string("pde.resolution=") + resolution,
                                     "--set", "storage.compression=deflate"});
    EXPECT_EQ(result.exit_code, 2) << resolution << ": " << result.err;
    const auto errors = LinesStartingWith(result.err, "pdeode: error:");
    ASSERT_EQ(errors.size(), 1u) << result.err;
    EXPECT_NE(errors[0].find("No space left on device"), std::string::npos) << errors[0];
    try {
      EXPECT_NE(ReadStringAttribute(file, "/", "status"), "complete") << resolution;
    } catch (const std::exception&) {
      // Unreadable is not a claim of completeness.
    }
  }
}

TEST(Concurrency, AFileBeingWrittenIsNotOverwrittenAndAFolderHoldsOneBatch) {
  // `run --force` used to truncate a file another run was writing (which then exited 0 with an
  // unreadable file); two batches into one folder ran interleaved.
  const ScratchDir scratch;
  const auto file = scratch / "busy.h5";
  {
    H5File writer(file, H5File::Mode::kCreateNew);  // holds HDF5's lock, as a running run does
    writer.SetAttribute("/", "status", std::string("running"));
    writer.Flush();
    ExpectRefusal({"run", Ex51(), "-o", file.string(), "--force"}, {"another process is writing this file"});
  }
  EXPECT_EQ(ReadStringAttribute(file, "/", "status"), "running");  // untouched

  const auto folder = scratch / "batch";
  fs::create_directories(folder);
  const int fd = ::open((folder / "batch.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  ExpectRefusal({"batch", std::string(PDEODE_SOURCE_DIR) + "/scenarios/sweep_heat_dirichlet_robustness.yaml", "-o",
                 folder.string()},
                {"another pdeode batch is running in this folder"});
  ::close(fd);
  // A batch that ends removes its lock: nothing stale is left in the folder.
  const CliResult done = RunCli({"batch", std::string(PDEODE_SOURCE_DIR) + "/scenarios/sweep_heat_dirichlet_robustness.yaml",
                                 "-o", folder.string(), "--set", "simulation.t_end=0.2"});
  EXPECT_EQ(done.exit_code, 0) << done.err;
  EXPECT_FALSE(fs::exists(folder / "batch.lock"));
}

TEST(ReaderMessages, TheyPointWhereTheMistakeIs) {
  const ScratchDir scratch;
  const auto write = [&](const std::string& name, const std::string& text) { return WriteIn(scratch, name, text); };
  // Reported one line late, at the next key, before.
  ExpectRefusal({"design", write("unclosed.yaml", "name: x\nplant:\n  E: [[0, 1], [-1, 0]\n  F: [0, 1]\n")},
                {"unclosed.yaml:3:6:", "never closed"});
  ExpectRefusal({"design", write("tab.yaml", "name: x\nplant:\n\tE: 1\n")}, {"tab.yaml:3:", "tab"});
  // A key created by --set was blamed on the file.
  ExpectRefusal({"design", Ex51(), "--set", "foo.bar=1"}, {"--set foo: unknown key"});
  // An entry near the floating-point range ended in "G(s) is not finite at s = inf-nani".
  ExpectRefusal({"design", Ex51(), "--set", "plant.E=[[1e308, 0], [0, 1]]"}, {"--set plant.E", "below 1e150"});
  ExpectRefusal({"design", write("deep.yaml", "name: " + std::string(2000, '[') + std::string(2000, ']') + "\n")},
                {"deep.yaml:1:", "nested too deeply"});
  // A symlink loop in --plugin-path used to be an "unexpected failure" (exit 3).
  fs::create_symlink(scratch / "loop", scratch / "loop");
  ExpectRefusal({"--plugin-path", (scratch / "loop").string(), "plugins"}, {"Too many levels of symbolic links"});
}

TEST(DiskFull, ABatchOntoAFullDiskRecordsFailuresAndNoFileClaimsWhatItLacks) {
  // The sweep of compare_heat_dirichlet writes more than 8.5 MB in 14 runs (8.5 MB deflated); the
  // disk holds 3 MB.
  const ScratchDir scratch;
  const TinyDisk disk(scratch / "tiny");
  if (!disk.mounted()) GTEST_SKIP() << "needs root to mount a tmpfs";
  const auto folder = scratch / "tiny" / "batch";
  const CliResult result = RunCli(
      {"batch", std::string(PDEODE_SOURCE_DIR) + "/scenarios/sweep_heat_dirichlet_robustness.yaml", "-o", folder.string()});
  EXPECT_TRUE(result.exit_code == 1 || result.exit_code == 2) << result.exit_code << "\n" << result.err;
  int claimed = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".h5" || entry.path().filename() == "index.h5") continue;
    std::string status;
    try {
      status = ReadStringAttribute(entry.path(), "/", "status");
    } catch (const std::exception&) {
      continue;  // unreadable: claims nothing
    }
    if (status != "complete") continue;
    ++claimed;
    EXPECT_EQ(ReadRunRecord(entry.path()).state, RunRecord::State::kComplete) << entry.path() << " says complete";
  }
  std::printf("  %d run(s) complete before the disk filled\n", claimed);
}

// `run -o out/x.h5` and `design -o` write into folders that do not exist yet, as the default
// output (out/<name>.h5) always did.
TEST(CommandLine, OutputFoldersAreCreated) {
  const ScratchDir scratch;
  const fs::path run = scratch / "new" / "deeper" / "run.h5";
  RunOk(Ex51(), run, {"simulation.t_end=1"});
  EXPECT_EQ(ReadRunRecord(run).state, RunRecord::State::kComplete);
  const fs::path design = scratch / "designs" / "ex51.h5";
  const CliResult result = RunCli({"design", Ex51(), "-o", design.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(fs::is_regular_file(design));
}

TEST(CommandLine, ErrorsAreOneLineAndExitTwo) {
  // CLI11's own exit codes (105-109) and a Python traceback with exit 0 used to leak out.
  ExpectRefusal({"run"}, {"scenario is required"});
  ExpectRefusal({"design", Ex51(), "--no-such-option"}, {"--no-such-option"});
  ExpectRefusal({"batch", Ex51(), "-j", "0"}, {"--jobs"});
  ExpectRefusal({"run", Ex51(), "-o", ""}, {"-o: the output name is empty"});
  ExpectRefusal({"run", Ex51(), "-o", std::string(300, 'a') + ".h5"}, {"File name too long"});
  const ScratchDir scratch;
  // A missing folder is created (as mkdir -p); one that cannot be, because a file is in the way, is named.
  std::ofstream(scratch / "a-file") << "not a folder\n";
  ExpectRefusal({"run", Ex51(), "-o", (scratch / "a-file" / "deeper" / "run.h5").string()},
                {"cannot create the folder", "a-file/deeper", "Not a directory"});
  EXPECT_FALSE(fs::exists(scratch / "a-file" / "deeper"));
  std::ofstream(scratch / "summary.csv") << "run_id,k,status,message,verification,m\nx,1,complete,,ok,0.5\n";
  ExpectRefusal({"report", scratch.path().string(), "--x", "k"}, {"--x requires --y"});
  ExpectRefusal({"report", scratch.path().string(), "--x", "k", "--y", "m", "-o", (scratch / "a-file" / "p.png").string()},
                {"cannot create the folder", "Not a directory"});
  // A misspelt key is one line, not the table and then the error.
  const CliResult typo = RunCli({"report", scratch.path().string(), "--x", "kk", "--y", "m"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(typo.out, "");
  EXPECT_NE(typo.err.find("--x kk: not a swept key"), std::string::npos) << typo.err;
  // No command, or an unknown one: named, with the commands there are (it was "A subcommand is
  // required" for both). The value of a global option is not taken for a command.
  ExpectRefusal({"frobnicate"}, {"unknown command 'frobnicate'; the commands are plugins, plugin-check, design"});
  ExpectRefusal({"--log-level", "info"}, {"no command given; the commands are"});
  // --max-output-gb 0 printed DBL_MAX's 309 digits; --design '' silently designed again; a
  // folder as -o was "cannot create the HDF5 file".
  ExpectRefusal({"run", Ex51(), "--max-output-gb", "0"}, {"--max-output-gb: got '0', expected a number of GB above 0"});
  ExpectRefusal({"run", Ex51(), "--max-output-gb", "-1"}, {"expected a number of GB above 0"});
  ExpectRefusal({"run", Ex51(), "--design", ""}, {"--design: the file name is empty"});
  ExpectRefusal({"run", Ex51(), "-o", scratch.path().string(), "--force"}, {"is a folder; name a file in it"});
  ExpectRefusal({"design", Ex51(), "-o", scratch.path().string()}, {"is a folder; name a file in it"});
  // design and run check a sweep section as batch would (an unknown key passed them).
  const std::string swept = WriteIn(scratch, "swept.yaml", ReadFile(Ex51()) + "\nsweep:\n  bogus: 1\n  values:\n    pde.parameters.a: [1, 2]\n");
  ExpectRefusal({"design", swept}, {"swept.yaml:", "sweep.bogus: unknown key; expected one of: mode, values"});
  // Global options are accepted after the subcommand too.
  EXPECT_EQ(RunCli({"design", Ex51(), "--log-level", "warn"}).exit_code, 0);
}

}  // namespace
}  // namespace pdeode::simulation::testing
