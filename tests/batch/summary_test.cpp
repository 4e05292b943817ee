// The batch summary CSV (written, read back, refused when malformed) and run fingerprints (what
// makes a complete file count as this run's).
#include "pdeode/batch/summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "pdeode/batch/batch_plan.h"
#include "pdeode/core/error.h"

using ::testing::HasSubstr;

namespace pdeode::batch {
namespace {

namespace fs = std::filesystem;

fs::path TemporaryFile(const std::string& name) {
  return fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
}

TEST(SummaryCsv, RoundTripsQuotedValuesAndExactNumbers) {
  SummaryTable table;
  table.key_paths = {"design.controller.poles", "pde.parameters.a"};
  table.metric_names = {"decay_rate", "final_norm"};
  table.rows.push_back(
      {"poles=-1,-2_a=1__0123456789ab", {"[-1, -2]", "1"}, "complete", "", "ok", {0.1 + 0.2, 1e-300}});
  table.rows.push_back({"poles=-1_a=2__ba9876543210",
                        {"[-1]", "2"},
                        "failed",
                        "design: \"poles\" has 1 entry, expected 3,\nsee the file",
                        "",
                        {std::nullopt, std::nullopt}});
  const fs::path file = TemporaryFile("summary.csv");
  WriteSummaryCsv(table, file);
  const SummaryTable back = ReadSummaryCsv(file);
  fs::remove(file);
  EXPECT_EQ(back.key_paths, table.key_paths);
  EXPECT_EQ(back.metric_names, table.metric_names);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.rows[0].values, table.rows[0].values);
  EXPECT_EQ(back.rows[0].metrics[0], 0.1 + 0.2);  // exactly: shortest round-trip formatting
  EXPECT_EQ(back.rows[0].metrics[1], 1e-300);
  EXPECT_EQ(back.rows[1].message, table.rows[1].message);
  EXPECT_EQ(back.rows[0].verification, "ok");
  EXPECT_EQ(back.rows[1].verification, "");
  EXPECT_FALSE(back.rows[1].metrics[0].has_value());
  EXPECT_EQ(back.CountWithStatus("failed"), 1u);
}

TEST(SummaryCsv, RefusesWhatIsNotASummaryWithFileAndLine) {
  const fs::path file = TemporaryFile("not-summary.csv");
  const auto error_of = [&](const std::string& text) -> std::string {
    std::ofstream(file) << text;
    try {
      ReadSummaryCsv(file);
    } catch (const InputError& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_THAT(error_of("a,b,c\n1,2,3\n"), HasSubstr(file.string() + ":1: expected the header"));
  EXPECT_THAT(error_of("run_id,k,status,message,m\nx,1,complete,,0.5\ny,1,complete\n"),
              HasSubstr(file.string() + ":3: 3 fields, expected 5"));
  EXPECT_THAT(error_of("run_id,k,status,message,m\nx,1,complete,,fast\n"),
              HasSubstr(file.string() + ":2: m: expected a number, got 'fast'"));
  fs::remove(file);
  EXPECT_THAT(error_of(""), HasSubstr(":1: empty file"));
  fs::remove(file);
  // A summary with the verification column (and, above, one from before it existed) reads.
  std::ofstream(file) << "run_id,k,status,message,verification,m\nx,1,complete,,missed,0.5\n";
  const SummaryTable verified = ReadSummaryCsv(file);
  ASSERT_EQ(verified.rows.size(), 1u);
  EXPECT_EQ(verified.metric_names, std::vector<std::string>{"m"});
  EXPECT_EQ(verified.rows[0].verification, "missed");
  EXPECT_EQ(verified.rows[0].metrics[0], 0.5);
  fs::remove(file);
}

// `pdeode report` reads a summary whole: one larger than any batch writes is refused by its size
// before a byte is read (a sparse file: no disk is used).
TEST(SummaryCsv, RefusesAFileLargerThanAnyBatchWrites) {
  const fs::path file = TemporaryFile("huge-summary.csv");
  { std::ofstream(file) << "run_id,k,status,message,m\n"; }
  fs::resize_file(file, kMaxSummaryBytes + 1);
  try {
    ReadSummaryCsv(file);
    ADD_FAILURE() << "read";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(file.string() + ": 1.07 GB, more than the 1.07 GB a batch summary may have"));
  }
  fs::remove(file);
}

// The type of a swept key's column in index.h5 and --json: numbers only when every value is one.
TEST(SweptColumnType, NumbersOnlyWhenEveryValueIsOne) {
  EXPECT_EQ(SweptColumnType({"20", "-30", "+40"}), ColumnType::kInteger);
  EXPECT_EQ(SweptColumnType({"1", "1.5"}), ColumnType::kReal);  // mixed: every value a real
  EXPECT_EQ(SweptColumnType({"1.0e-8", ".5", "3.", "-.inf", ".nan"}), ColumnType::kReal);
  EXPECT_EQ(SweptColumnType({"99999999999999999999"}), ColumnType::kReal);  // beyond int64
  EXPECT_EQ(SweptColumnType({"1", "[-1, -2]"}), ColumnType::kText);       // one list: text
  EXPECT_EQ(SweptColumnType({"sylvester", "backstepping"}), ColumnType::kText);
  EXPECT_EQ(SweptColumnType({"\"1\"", "2"}), ColumnType::kText);  // a quoted string is a string
  EXPECT_EQ(SweptColumnType({"0x10", "1"}), ColumnType::kText);
  EXPECT_EQ(SweptColumnType({"1e", "1"}), ColumnType::kText);
  EXPECT_EQ(SweptColumnType({}), ColumnType::kText);

  EXPECT_EQ(SweptInteger("-30"), -30);
  EXPECT_EQ(SweptReal("1.0e-8"), 1.0e-8);
  EXPECT_EQ(SweptReal("0.3"), 0.3);
  EXPECT_EQ(SweptReal("-.inf"), -HUGE_VAL);
  EXPECT_EQ(SweptReal(".Inf"), HUGE_VAL);
  EXPECT_TRUE(std::isnan(SweptReal(".NaN")));
}

TEST(RunFingerprint, IgnoresTheSweepSectionAndLayoutButNotValues) {
  const std::string base = "name: x\nsimulation: {t_end: 2}\nsweep:\n  values: {pde.parameters.a: [1, 2]}\n";
  const std::string grown =
      "name: x\n# more runs now\nsimulation:\n  t_end: 2\nsweep:\n  values: {pde.parameters.a: [1, 2, 3]}\n";
  const std::vector<std::string> run = {"pde.parameters.a=2"};
  EXPECT_EQ(RunFingerprint(base, "one.yaml", run), RunFingerprint(grown, "two.yaml", run));
  EXPECT_NE(RunFingerprint(base, "one.yaml", run), RunFingerprint(base, "one.yaml", {"pde.parameters.a=3"}));
  EXPECT_NE(RunFingerprint(base, "one.yaml", run),
            RunFingerprint("name: x\nsimulation: {t_end: 3}\n", "one.yaml", run));
}

}  // namespace
}  // namespace pdeode::batch
