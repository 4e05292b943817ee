#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pdeode/core/error.h"
#include "pdeode/core/spelling.h"
#include "pdeode/pde/parameters.h"

using ::testing::HasSubstr;

namespace pdeode {
namespace {

ParameterSchema MakeSchema() {
  ParameterSchema schema;
  schema.AddReal("length", 1.0, "m", "rod length", Range::Above(0.0))
      .AddInteger("modes", 3, "modes kept", Range::Between(1, 50))
      .AddBoolean("lumped", false, "lumped mass")
      .AddChoice("left_bc", "neumann", {"dirichlet", "neumann", "robin"}, "BC at x = 0")
      .AddExpression("a", "1", "m^2/s", "diffusivity");
  return schema;
}

std::string ErrorOf(const std::map<std::string, RawParameter>& raw) {
  try {
    ValidateParameters(MakeSchema(), raw, "diffusion", "pde.parameters");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Parameters, DefaultsAndConversions) {
  const auto set = ValidateParameters(
      MakeSchema(), {{"length", {"2.5", ""}}, {"modes", {"7", ""}}, {"lumped", {"true", ""}},
                     {"left_bc", {"robin", ""}}, {"a", {"1 + x", ""}}},
      "diffusion", "pde.parameters");
  EXPECT_DOUBLE_EQ(set.GetReal("length"), 2.5);
  EXPECT_EQ(set.GetInteger("modes"), 7);
  EXPECT_TRUE(set.GetBoolean("lumped"));
  EXPECT_EQ(set.GetString("left_bc"), "robin");
  EXPECT_EQ(set.GetString("a"), "1 + x");
  const auto defaults = ValidateParameters(MakeSchema(), {}, "diffusion", "pde.parameters");
  EXPECT_DOUBLE_EQ(defaults.GetReal("length"), 1.0);
  EXPECT_FALSE(defaults.IsSet("length"));
}

TEST(Parameters, EachKindOfBadValueHasItsMessage) {
  EXPECT_THAT(ErrorOf({{"length", {"-1", "f.yaml:2:11"}}}),
              HasSubstr("f.yaml:2:11: pde.parameters.length (plugin 'diffusion'): value -1 is out "
                        "of range; expected (0, inf) [m]"));
  EXPECT_THAT(ErrorOf({{"modes", {"2.5", ""}}}), HasSubstr("expected an integer, got '2.5'"));
  EXPECT_THAT(ErrorOf({{"modes", {"60", ""}}}), HasSubstr("out of range; expected [1, 50]"));
  EXPECT_THAT(ErrorOf({{"lumped", {"1", ""}}}), HasSubstr("expected true or false"));
  EXPECT_THAT(ErrorOf({{"left_bc", {"periodic", ""}}}),
              HasSubstr("unknown value 'periodic'; expected one of dirichlet|neumann|robin"));
  EXPECT_THAT(ErrorOf({{"a", {"1 +", ""}}}), HasSubstr("does not parse"));
  // Beyond 1e-30 .. 1e30 a real is a unit mistake the plugins' numerics cannot follow (1e-300
  // passed the range (0, inf) and ended in NaN inside the plugin); 0 and the window's ends pass.
  for (const char* huge : {"1e-300", "1e308", "-1e31", "4e-320"}) {  // 4e-320: subnormal
    EXPECT_THAT(ErrorOf({{"length", {huge, ""}}}), HasSubstr("is outside the magnitudes pdeode computes with")) << huge;
  }
  EXPECT_EQ(ErrorOf({{"length", {"1e-30", ""}}}), "no error");
  EXPECT_EQ(ErrorOf({{"length", {"1e30", ""}}}), "no error");
  EXPECT_THAT(ErrorOf({{"kappa", {"1", ""}}}),
              HasSubstr("pde.parameters.kappa (plugin 'diffusion'): unknown parameter; accepted: "
                        "length, modes, lumped, left_bc, a"));
}

// A quoted scalar is text in YAML, and a tag says what the scalar is: a number written "2.5" or
// !!str 2.5 is refused where a number is wanted; YAML's own tag of the kind, and any tag on text
// (a choice, an expression), pass.
TEST(Parameters, QuotedOrTaggedNumbersAreText) {
  EXPECT_THAT(ErrorOf({{"length", {"2.5", "f.yaml:2:11", "!"}}}),
              HasSubstr("f.yaml:2:11: pde.parameters.length (plugin 'diffusion'): expected a real number, got the "
                        "quoted string \"2.5\" (a quoted scalar is text: write it without quotes)"));
  EXPECT_THAT(ErrorOf({{"modes", {"7", "", "tag:yaml.org,2002:str"}}}),
              HasSubstr("expected an integer, got '7' tagged !!str (leave the tag out)"));
  EXPECT_THAT(ErrorOf({{"lumped", {"true", "", "!flag"}}}), HasSubstr("got 'true' tagged !flag"));
  EXPECT_THAT(ErrorOf({{"modes", {"7", "", "tag:yaml.org,2002:float"}}}), HasSubstr("tagged !!float"));
  EXPECT_EQ(ErrorOf({{"length", {"2.5", "", "tag:yaml.org,2002:float"}}}), "no error");
  EXPECT_EQ(ErrorOf({{"length", {"2", "", "tag:yaml.org,2002:int"}}}), "no error");
  EXPECT_EQ(ErrorOf({{"lumped", {"true", "", "tag:yaml.org,2002:bool"}}}), "no error");
  EXPECT_EQ(ErrorOf({{"length", {"2.5", "", "?"}}}), "no error");
  EXPECT_EQ(ErrorOf({{"left_bc", {"robin", "", "!"}}, {"a", {"1 + x", "", "!"}}}), "no error");
}

}  // namespace
}  // namespace pdeode

TEST(DidYouMean, NamesTheOneNearKnownNameAndStaysQuietOtherwise) {
  const std::vector<std::string> keys{"t_end", "dt_output", "rtol", "atol", "max_step", "integrator"};
  EXPECT_EQ(pdeode::DidYouMean("intgerator", keys), " (did you mean 'integrator'?)");  // a swap
  EXPECT_EQ(pdeode::DidYouMean("t_ned", keys), " (did you mean 't_end'?)");
  EXPECT_EQ(pdeode::DidYouMean("dt_outptu", keys), " (did you mean 'dt_output'?)");
  EXPECT_EQ(pdeode::DidYouMean("xtol", keys), "");       // rtol and atol are both one edit away
  EXPECT_EQ(pdeode::DidYouMean("duration", keys), "");   // no slip of any
  EXPECT_EQ(pdeode::DidYouMean("t_end", keys), "");      // known: nothing to suggest
  EXPECT_EQ(pdeode::EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(pdeode::EditDistance("ab", "ba"), 1u);
  EXPECT_EQ(pdeode::EditDistance("", "abc"), 3u);
}
