// The robustness-margin search (analysis/robustness.h) on abscissa functions with known roots.

#include <gtest/gtest.h>

#include <cmath>

#include "pdeode/analysis/robustness.h"

namespace pdeode::analysis {
namespace {

TEST(MarginSearch, FindsAOneSidedRoot) {
  MarginOptions options;
  options.tolerance = 1e-4;
  // Stable for δ < 0.37 - threshold, for every δ < 0.
  const auto result = SearchMargin([](double delta) { return delta - 0.37; }, options);
  ASSERT_TRUE(result.nominal_stable);
  EXPECT_NEAR(result.plus, 0.37, options.tolerance + options.threshold);
  EXPECT_LE(result.plus, 0.37);  // the reported side is a stable point
  EXPECT_FALSE(result.plus_capped);
  EXPECT_TRUE(result.minus_capped);
  EXPECT_NEAR(result.minus, 0.999, 1e-12);
  EXPECT_DOUBLE_EQ(result.margin(), result.plus);
}

TEST(MarginSearch, SymmetricQuadratic) {
  MarginOptions options;
  options.tolerance = 1e-5;
  const auto result = SearchMargin([](double delta) { return -0.2 + delta * delta; }, options);
  const double root = std::sqrt(0.2 - options.threshold);
  EXPECT_NEAR(result.plus, root, options.tolerance);
  EXPECT_NEAR(result.minus, root, options.tolerance);
  EXPECT_NEAR(result.margin(), root, options.tolerance);
}

TEST(MarginSearch, CapsAtTheBound) {
  MarginOptions options;
  options.max = 3.0;
  const auto result = SearchMargin([](double) { return -1.0; }, options);
  EXPECT_TRUE(result.plus_capped);
  EXPECT_DOUBLE_EQ(result.plus, 3.0);
  EXPECT_TRUE(result.minus_capped);
}

TEST(MarginSearch, UnstableNominalLoopHasNoMargin) {
  const auto result = SearchMargin([](double) { return 0.1; }, MarginOptions{});
  EXPECT_FALSE(result.nominal_stable);
  EXPECT_EQ(result.margin(), 0.0);
  EXPECT_EQ(result.evaluations, 1);
}

TEST(MarginSearch, MarginallyStableCountsAsUnstable) {
  // Re λ = 0 exactly (e.g. an undamped mode) is not exponential stability.
  const auto result = SearchMargin([](double) { return 0.0; }, MarginOptions{});
  EXPECT_FALSE(result.nominal_stable);
}

}  // namespace
}  // namespace pdeode::analysis
