#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pdeode/core/error.h"
#include "pdeode/core/expression.h"

using ::testing::AllOf;
using ::testing::HasSubstr;

namespace pdeode {
namespace {

TEST(Expression, EvaluatesAndCopiesIndependently) {
  Expression a("1 + 0.5*sin(pi*x)", "x", "pde.parameters.a");
  EXPECT_FALSE(a.IsConstant());
  EXPECT_DOUBLE_EQ(a(0.5), 1.5);
  Expression copy = a;  // owns its own parser and variable slot
  EXPECT_DOUBLE_EQ(copy(1.0 / 6.0), 1.25);
  EXPECT_DOUBLE_EQ(a(0.0), 1.0);
  EXPECT_TRUE(Expression("2*3", "x", "").IsConstant());
  EXPECT_DOUBLE_EQ(Expression("sin(5*t)", "t", "")(M_PI / 10), 1.0);
}

TEST(Expression, MalformedTextIsAnInputErrorWithItsPlace) {
  try {
    Expression bad("1 + * x", "x", "s.yaml:3:8: pde.parameters.a");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(std::string(error.what()),
                AllOf(HasSubstr("s.yaml:3:8: pde.parameters.a"), HasSubstr("'1 + * x' does not parse")));
  }
  EXPECT_THROW(Expression("y + 1", "x", "where"), InputError);  // unknown variable
}

TEST(Expression, NonFiniteValueIsAnError) {
  Expression e("1/x", "x", "pde.parameters.r");
  EXPECT_THROW(e(0.0), InputError);
}

}  // namespace
}  // namespace pdeode
