// `pdeode run --design FILE.h5` (storage/stored_design.h): a design stored in a run or design file
// drives a new run bit for bit as the original; it is refused, naming the key, for a scenario it
// was not made for; a broken or hostile file is refused with one line and exit 2, never a crash.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>
#include <vector>

#include "pdeode/storage/h5_file.h"
#include "sim_test_util.h"

namespace pdeode::simulation::testing {
namespace {

const std::vector<std::string> kSmall51 = {"--set", "pde.resolution=50", "--set", "simulation.t_end=4"};

std::vector<std::string> Args(std::vector<std::string> head, const std::vector<std::string>& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

void ExpectSameDatasets(const fs::path& a, const fs::path& b, const std::vector<std::string>& names) {
  const H5File first(a, H5File::Mode::kReadOnly);
  const H5File second(b, H5File::Mode::kReadOnly);
  for (const auto& name : names) {
    const Eigen::MatrixXd x = first.ReadMatrix(name);
    const Eigen::MatrixXd y = second.ReadMatrix(name);
    ASSERT_EQ(x.rows(), y.rows()) << name;
    ASSERT_EQ(x.cols(), y.cols()) << name;
    EXPECT_TRUE((x.array() == y.array()).all()) << name << ": not bit for bit";  // exact equality
  }
}

TEST(StoredDesign, OutputFeedbackRunIsReproducedBitForBit) {
  const ScratchDir scratch;
  const auto original = scratch / "original.h5";
  const auto again = scratch / "again.h5";
  ASSERT_EQ(RunCli(Args({"run", Ex51(), "-o", original.string()}, kSmall51)).exit_code, 0);
  const CliResult reused = RunCli(Args({"run", Ex51(), "-o", again.string(), "--design", original.string()}, kSmall51));
  ASSERT_EQ(reused.exit_code, 0) << reused.err;
  ExpectSameDatasets(original, again,
                     {"/trajectory/w", "/trajectory/u", "/trajectory/y", "/trajectory/controller", "/trajectory/z/z",
                      "/design/K", "/design/Pi_h", "/verification/eigenvalues"});
  const H5File file(again, H5File::Mode::kReadOnly);
  EXPECT_EQ(file.GetStringAttribute("/", "status"), "complete");
}

TEST(StoredDesign, ObserverFromADesignFileIsReproducedBitForBit) {
  const ScratchDir scratch;
  const auto design = scratch / "design.h5";
  const auto original = scratch / "original.h5";
  const auto again = scratch / "again.h5";
  const std::vector<std::string> sets = {"--set", "pde.resolution=60", "--set", "simulation.t_end=2"};
  ASSERT_EQ(RunCli(Args({"design", Ex52(), "-o", design.string()}, sets)).exit_code, 0);
  ASSERT_EQ(RunCli(Args({"run", Ex52(), "-o", original.string()}, sets)).exit_code, 0);
  const CliResult reused = RunCli(Args({"run", Ex52(), "-o", again.string(), "--design", design.string()}, sets));
  ASSERT_EQ(reused.exit_code, 0) << reused.err;
  ExpectSameDatasets(original, again, {"/trajectory/w", "/trajectory/w_hat", "/trajectory/error", "/trajectory/y"});
}

TEST(StoredDesign, SimulationPerturbationAndInitialStateMayDiffer) {
  const ScratchDir scratch;
  const auto original = scratch / "original.h5";
  ASSERT_EQ(RunCli(Args({"run", Ex51(), "-o", original.string()}, kSmall51)).exit_code, 0);
  const CliResult other = RunCli({"run", Ex51(), "-o", (scratch / "other.h5").string(), "--design", original.string(),
                                  "--set", "pde.resolution=50", "--set", "simulation.t_end=2", "--set",
                                  "plant.w0=[2, -1]", "--set", "perturb.generator_scale=0.05"});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const H5File file(scratch / "other.h5", H5File::Mode::kReadOnly);
  EXPECT_EQ(file.GetStringAttribute("/", "status"), "complete");
  EXPECT_EQ(file.ReadMatrix("/trajectory/w").row(0), Eigen::RowVector2d(2.0, -1.0));
}

TEST(StoredDesign, AScenarioItWasNotMadeForIsRefusedNamingTheKey) {
  const ScratchDir scratch;
  const auto original = scratch / "original.h5";
  ASSERT_EQ(RunCli(Args({"run", Ex51(), "-o", original.string()}, kSmall51)).exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> changes = {
      {"pde.resolution=60", "pde.resolution: the design was made for 50; the scenario has 60"},
      {"pde.parameters.a=2", "pde.parameters.a: the design was made for 1; the scenario has 2"},
      {"plant.E=[[0, 1], [-1, 0.1]]", "plant.E: the design was made for [0, 1; -1, 0]; the scenario has [0, 1; -1, 0.1]"},
      {"design.controller.poles=[-1, -2, -3]", "design.controller: the design was made for poles [-0.5, -1, -1.5]"},
      {"design.input_filter=off", "design.input_filter: the design was made for auto; the scenario has off"},
      {"design.method=backstepping", "design.method: the design was made for sylvester; the scenario has backstepping"},
  };
  for (const auto& [assignment, expected] : changes) {
    const auto output = scratch / "refused.h5";
    const CliResult refused = RunCli(Args(Args({"run", Ex51(), "-o", output.string(), "--design", original.string()},
                                               kSmall51),
                                          {"--set", assignment}));
    EXPECT_EQ(refused.exit_code, 2) << assignment;
    EXPECT_NE(refused.err.find("--design " + original.string() + ": " + expected), std::string::npos)
        << assignment << "\n" << refused.err;
    EXPECT_FALSE(fs::exists(output)) << "a refused run must write nothing";
  }
}

TEST(StoredDesign, ADesignOfAMuchFinerGridIsRefusedForItsResolution) {
  // Its realization (a copy of the 401-node cascade) is larger than anything a design of the
  // scenario's 51 nodes can hold: the resolution is named, not the size of a matrix.
  const ScratchDir scratch;
  const auto fine = scratch / "fine.h5";
  ASSERT_EQ(RunCli({"design", Ex51(), "--set", "pde.resolution=400", "-o", fine.string()}).exit_code, 0);
  const CliResult refused =
      RunCli(Args({"run", Ex51(), "-o", (scratch / "refused.h5").string(), "--design", fine.string()}, kSmall51));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("pde.resolution: the design was made for 400; the scenario has 50"), std::string::npos)
      << refused.err;
}

/// Replaces one attribute (int64) of a stored design: a file edited or damaged elsewhere. (Deleted
/// and created again: HDF5 1.10 cannot rewrite an attribute kept in dense storage in place.)
void SetIntegerAttribute(const fs::path& file, const char* object, const char* name, long long value) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  const hid_t target = H5Oopen(h5, object, H5P_DEFAULT);
  const hid_t space = H5Screate(H5S_SCALAR);
  EXPECT_GE(H5Adelete(target, name), 0);
  const hid_t attribute = H5Acreate2(target, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(H5Awrite(attribute, H5T_NATIVE_LLONG, &value), 0);
  H5Aclose(attribute);
  H5Sclose(space);
  H5Oclose(target);
  H5Fclose(h5);
}

void OverwriteIndices(const fs::path& file, const char* dataset, long long value) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  const hid_t set = H5Dopen2(h5, dataset, H5P_DEFAULT);
  ASSERT_GE(set, 0);
  const hid_t space = H5Dget_space(set);
  std::vector<long long> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)), value);
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(h5);
}

// An index pointer that starts at 0 and ends at the number of values but runs past them in between
// (each column checked only once its end is known used to read past the row indices).
void OverwriteIndptrPastTheValues(const fs::path& file, const char* group) {
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  const hid_t data = H5Dopen2(h5, (std::string(group) + "/data").c_str(), H5P_DEFAULT);
  const hid_t data_space = H5Dget_space(data);
  const long long values = H5Sget_simple_extent_npoints(data_space);
  H5Sclose(data_space);
  H5Dclose(data);
  const hid_t set = H5Dopen2(h5, (std::string(group) + "/indptr").c_str(), H5P_DEFAULT);
  ASSERT_GE(set, 0);
  const hid_t space = H5Dget_space(set);
  std::vector<long long> pointer(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)), values + 100000);
  ASSERT_GE(pointer.size(), 3u);
  pointer.front() = 0;
  pointer.back() = values;
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, pointer.data()), 0);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(h5);
}

TEST(StoredDesign, BrokenOrHostileFilesAreRefusedWithOneLine) {
  const ScratchDir scratch;
  const auto original = scratch / "original.h5";
  ASSERT_EQ(RunCli(Args({"design", Ex51(), "-o", original.string()}, kSmall51)).exit_code, 0);
  const auto open_loop = scratch / "open.h5";
  ASSERT_EQ(RunCli(Args({"run", Ex51(), "-o", open_loop.string(), "--set", "simulation.loop=open"}, kSmall51)).exit_code,
            0);
  const auto text = scratch / "text.h5";
  { std::ofstream(text) << "not hdf5\n"; }
  const auto copy = [&](const std::string& name) {
    const auto path = scratch / name;
    fs::copy_file(original, path, fs::copy_options::overwrite_existing);
    return path;
  };
  const auto huge = copy("huge.h5");
  SetIntegerAttribute(huge, "/design/realization/A", "rows", 1000000000000LL);
  const auto out_of_range = copy("out_of_range.h5");
  OverwriteIndices(out_of_range, "/design/realization/A/indices", 1LL << 40);
  const auto bad_indptr = copy("bad_indptr.h5");
  OverwriteIndices(bad_indptr, "/design/realization/C/indptr", 7);
  const auto past_values = copy("past_values.h5");
  OverwriteIndptrPastTheValues(past_values, "/design/realization/A");
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {past_values, "/design/realization/A: not a stored sparse matrix: indptr runs past the"},
      {scratch / "missing.h5", "no such file"},
      {text, "cannot open the HDF5 file"},
      {open_loop, "no /design group"},
      {huge, "/design/realization/A: not a stored sparse matrix: shape"},
      {out_of_range, "/design/realization/A: not a stored sparse matrix: row index"},
      {bad_indptr, "/design/realization/C: not a stored sparse matrix: indptr"},
  };
  for (const auto& [file, expected] : cases) {
    const CliResult refused =
        RunCli(Args({"run", Ex51(), "-o", (scratch / "never.h5").string(), "--design", file.string()}, kSmall51));
    EXPECT_EQ(refused.exit_code, 2) << file << "\n" << refused.err;
    EXPECT_NE(refused.err.find(expected), std::string::npos) << file << "\n" << refused.err;
    EXPECT_FALSE(fs::exists(scratch / "never.h5"));
  }
}

}  // namespace
}  // namespace pdeode::simulation::testing
