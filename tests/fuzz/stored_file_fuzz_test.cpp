// Fuzzers of the files pdeode reads back: a stored design (`run --design`) and a batch folder
// (`batch` run again to resume it), each damaged by a few random bytes anywhere in the file.
//
// A damaged design must be refused with one line and exit 2 (HDF5's own checks, the shape and
// index checks of storage/sparse_dataset.h, the payload checksum), or, where the damage hit bytes
// nothing reads (free space, padding), drive the same run bit for bit as the intact file. A
// damaged batch folder must resume: every run it cannot read is run again and the batch ends
// complete. A signal, a timeout or any other exit fails the test and keeps the damaged file.
//
// The seeds are fixed, so a failure reproduces. CI runs PDEODE_FUZZ_FILES mutants of each
// (default 60); a longer run is
//   PDEODE_FUZZ_FILES=2000 PDEODE_FUZZ_SEED=7 build/release/tests/fuzz/stored_file_fuzz_test
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "pdeode/storage/h5_file.h"
#include "tests/fuzz/fuzz_util.h"

namespace pdeode::testing {
namespace {

using simulation::testing::ReadText;

/// 1 to 4 bytes of `bytes` replaced by random ones.
std::string Damaged(const std::string& bytes, std::mt19937& random) {
  std::string damaged = bytes;
  const int count = 1 + static_cast<int>(random() % 4);
  for (int k = 0; k < count; ++k) {
    damaged[random() % damaged.size()] = static_cast<char>(random() % 256);
  }
  return damaged;
}

void Write(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

fs::path Keep(const std::string& what, long i, const std::string& bytes) {
  const fs::path kept = fs::temp_directory_path() / ("pdeode-fuzz-" + what + "-" + std::to_string(i) + ".h5");
  Write(kept, bytes);
  return kept;
}

bool SameDataset(const fs::path& a, const fs::path& b, const std::string& name) {
  const H5File first(a, H5File::Mode::kReadOnly);
  const H5File second(b, H5File::Mode::kReadOnly);
  const Eigen::MatrixXd x = first.ReadMatrix(name);
  const Eigen::MatrixXd y = second.ReadMatrix(name);
  return x.rows() == y.rows() && x.cols() == y.cols() && (x.array() == y.array()).all();
}

std::set<std::string> Names(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename().string());
  return names;
}

const std::vector<std::string> kSmall = {"--set", "pde.resolution=20", "--set", "simulation.t_end=1"};

std::vector<std::string> With(std::vector<std::string> head, const std::vector<std::string>& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

TEST(StoredFileFuzz, ADamagedDesignIsRefusedOrDrivesTheSameRun) {
  const ScratchDir scratch;
  const std::string scenario = simulation::testing::Ex51();  // output feedback: every part of a realization
  const fs::path design = scratch / "design.h5";
  const fs::path reference = scratch / "reference.h5";
  ASSERT_EQ(RunCliWithin(With({"design", scenario, "-o", design.string()}, kSmall), scratch.path(), 120).exit_code, 0);
  ASSERT_EQ(RunCliWithin(With({"run", scenario, "-o", reference.string(), "--design", design.string()}, kSmall),
                         scratch.path(), 120)
                .exit_code,
            0);
  const std::string original = ReadText(design);
  const long mutants = EnvOr("PDEODE_FUZZ_FILES", 60);
  std::mt19937 random(static_cast<unsigned>(EnvOr("PDEODE_FUZZ_SEED", 20261224)));
  const fs::path mutant = scratch / "mutant.h5";
  const fs::path output = scratch / "output.h5";
  Write(mutant, original);
  const std::set<std::string> before = Names(scratch.path());
  int reused = 0, refused = 0, by_checksum = 0, in_child = 0;
  for (long i = 0; i < mutants; ++i) {
    const std::string bytes = Damaged(original, random);
    Write(mutant, bytes);
    fs::remove(output);
    const Outcome outcome = RunCliWithin(
        With({"run", scenario, "-o", output.string(), "--design", mutant.string()}, kSmall), scratch.path(), 120);
    if (outcome.exit_code == 0) {
      ++reused;
      const bool same = SameDataset(reference, output, "/trajectory/w") && SameDataset(reference, output, "/trajectory/u");
      EXPECT_TRUE(same) << "mutant " << i << " (kept as " << Keep("design", i, bytes)
                        << ") was accepted and drove another run";
    } else if (outcome.CleanRefusal()) {
      ++refused;
      if (outcome.err.find("checksum") != std::string::npos) ++by_checksum;
      if (outcome.err.find("crashed libhdf5") != std::string::npos) ++in_child;
      EXPECT_FALSE(fs::exists(output)) << "mutant " << i << ": a refused design left an output";
    } else {
      ADD_FAILURE() << "mutant " << i << " (kept as " << Keep("design", i, bytes) << "): " << outcome.Describe()
                    << "\nstderr:\n"
                    << outcome.err;
    }
    fs::remove(output);
    EXPECT_EQ(Names(scratch.path()), before) << "mutant " << i << " wrote outside its output";
  }
  std::printf("[fuzz] %ld damaged designs: %d drove the same run, %d refused cleanly (%d by the payload checksum, "
              "%d crashed libhdf5 in the reading process)\n",
              mutants, reused, refused, by_checksum, in_child);
}

TEST(StoredFileFuzz, ADamagedBatchFolderResumesToComplete) {
  const ScratchDir scratch;
  const fs::path scenario = scratch / "sweep.yaml";
  std::string text = ReadText(simulation::testing::Ex51());
  text += "\nsweep:\n  values:\n    pde.parameters.a: [1, 1.2]\n";
  Write(scenario, text);
  const fs::path folder = scratch / "batch";
  const auto batch = [&] {
    return RunCliWithin(With({"batch", scenario.string(), "-o", folder.string()}, kSmall), scratch.path(), 300);
  };
  ASSERT_EQ(batch().exit_code, 0) << ReadText(scratch.path() / "err");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() == ".h5") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 3u);  // two runs and index.h5
  std::vector<std::string> originals;
  for (const auto& file : files) originals.push_back(ReadText(file));
  const long mutants = std::max(1L, EnvOr("PDEODE_FUZZ_FILES", 60) / 3);
  std::mt19937 random(static_cast<unsigned>(EnvOr("PDEODE_FUZZ_SEED", 20261224) + 1));
  int rerun = 0;
  for (long i = 0; i < mutants; ++i) {
    const std::size_t which = random() % files.size();
    const std::string bytes = Damaged(originals[which], random);
    for (std::size_t f = 0; f < files.size(); ++f) Write(files[f], f == which ? bytes : originals[f]);
    const Outcome outcome = batch();
    if (outcome.exit_code != 0) {
      ADD_FAILURE() << "mutant " << i << " of " << files[which].filename() << " (kept as "
                    << Keep("batch", i, bytes) << "): " << outcome.Describe() << "\nstderr:\n"
                    << outcome.err;
      continue;
    }
    for (const auto& file : files) {
      if (file.filename() == "index.h5") continue;
      const H5File run(file, H5File::Mode::kReadOnly);
      EXPECT_EQ(run.GetStringAttribute("/", "status"), "complete") << "mutant " << i << ": " << file.filename();
    }
    if (ReadText(scratch.path() / "out").find("this time  0 run") == std::string::npos) ++rerun;
    const std::string summary = ReadText(folder / "summary.csv");
    EXPECT_EQ(summary.find("failed"), std::string::npos) << "mutant " << i << ":\n" << summary;
  }
  std::printf("[fuzz] %ld damaged batch folders: all resumed to complete, %d by running a run again\n", mutants, rerun);
}

}  // namespace
}  // namespace pdeode::testing
