// The robustness-margin search (analysis/robustness.h) on abscissa functions with known roots.

#include <gtest/gtest.h>

#include <algorithm>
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

// Bisection from the doubling bracket [0.2, 0.4] to 1e-6 takes 18 spectra; the ITP step's
// interpolation on a smooth abscissa takes 6.
TEST(MarginSearch, NarrowsASmoothCrossingInFewSpectra) {
  MarginOptions options;
  options.tolerance = 1e-6;
  const double root = std::sqrt(0.07 - options.threshold);
  const auto result = SearchMargin([](double delta) { return -0.07 + delta * delta; }, options);
  for (const double side : {result.plus, result.minus}) {
    EXPECT_LE(side, root);
    EXPECT_GT(side, root - options.tolerance);
  }
  // 1 nominal + on each side 3 doubling (0.1, 0.2 stable, 0.4 not) and at most 6 narrowing
  EXPECT_LE(result.evaluations, 19);
}

// A kink (the rightmost eigenvalue changes branch) and no spectrum at all (NaN) beyond the
// crossing: the bracket still closes on a stable point within the tolerance.
TEST(MarginSearch, KinksAndMissingSpectraFallBackToBisection) {
  MarginOptions options;
  options.tolerance = 1e-5;
  const auto kinked = [](double delta) { return std::max(-0.5 + std::abs(delta), 8.0 * (std::abs(delta) - 0.3)); };
  const auto with_kink = SearchMargin(kinked, options);
  const double kink_root = 0.3 - options.threshold / 8.0;
  EXPECT_LE(with_kink.minus, kink_root);
  EXPECT_GT(with_kink.minus, kink_root - options.tolerance);
  EXPECT_EQ(with_kink.plus, with_kink.minus);
  const auto gap = [](double delta) { return std::abs(delta) > 0.23 ? std::nan("") : -1.0; };
  const auto with_gap = SearchMargin(gap, options);
  EXPECT_LE(with_gap.plus, 0.23);
  EXPECT_GT(with_gap.plus, 0.23 - options.tolerance);
}

// A jump (an eigenvalue that appears, as in a partial spectrum) defeats interpolation: ITP then
// costs at most one spectrum more than bisection. A tolerance below the spacing of doubles ends
// when the bracket cannot be split any more.
TEST(MarginSearch, AJumpCostsAtMostBisectionPlusOneAndTinyTolerancesEnd) {
  MarginOptions options;
  options.tolerance = 1e-6;
  const auto jump = [](double delta) { return std::abs(delta) < 0.3 ? -1.0 : 1e-3; };
  const auto result = SearchMargin(jump, options);
  EXPECT_LE(result.plus, 0.3);
  EXPECT_GT(result.plus, 0.3 - options.tolerance * (1 + 1e-9));  // the bracket's width, to rounding
  const int bisection = static_cast<int>(std::ceil(std::log2(0.2 / options.tolerance)));  // from [0.2, 0.4]
  EXPECT_LE(result.evaluations, 1 + 2 * (3 + bisection + 1));
  options.tolerance = 1e-17;
  const auto tiny = SearchMargin([](double delta) { return std::abs(delta) - 0.3; }, options);
  EXPECT_LE(tiny.plus, 0.3);
  EXPECT_NEAR(tiny.plus, 0.3 - options.threshold, 1e-15);
}

TEST(MarginSearch, ConcurrentSidesGiveTheSequentialResult) {
  MarginOptions options;
  options.tolerance = 1e-4;
  const auto abscissa = [](double delta) { return -0.3 + 0.2 * delta * delta + 0.05 * delta; };
  const auto together = SearchMargin(abscissa, options);
  options.concurrent = false;
  const auto alone = SearchMargin(abscissa, options);
  EXPECT_EQ(together.plus, alone.plus);
  EXPECT_EQ(together.minus, alone.minus);
  EXPECT_EQ(together.evaluations, alone.evaluations);
}

// A nominal abscissa known already (the verification's) stands for the evaluation at δ = 0:
// the same search, one spectrum fewer, and the function is never called at 0.
TEST(MarginSearch, AKnownNominalAbscissaSavesOneSpectrum) {
  MarginOptions options;
  options.tolerance = 1e-4;
  bool called_at_zero = false;
  const auto abscissa = [&](double delta) {
    called_at_zero = called_at_zero || delta == 0.0;
    return -0.3 + 0.2 * delta * delta + 0.05 * delta;
  };
  const auto computed = SearchMargin(abscissa, options);
  EXPECT_TRUE(called_at_zero);
  called_at_zero = false;
  options.nominal_abscissa = -0.3;
  const auto known = SearchMargin(abscissa, options);
  EXPECT_FALSE(called_at_zero);
  EXPECT_EQ(known.plus, computed.plus);
  EXPECT_EQ(known.minus, computed.minus);
  EXPECT_EQ(known.evaluations, computed.evaluations - 1);
  options.nominal_abscissa = 0.1;  // known unstable: nothing to search
  EXPECT_FALSE(SearchMargin(abscissa, options).nominal_stable);
  EXPECT_EQ(SearchMargin(abscissa, options).evaluations, 0);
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
