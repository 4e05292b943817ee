#include "pdeode/core/expression.h"

#include <muParser.h>

#include <cmath>

#include "pdeode/core/error.h"

namespace pdeode {

// muparser binds variables by address, so each Expression owns its parser and variable slot;
// copies re-parse instead of sharing a parser that points into another object.
struct Expression::Impl {
  mu::Parser parser;
  double variable{0.0};
};

Expression::Expression(const std::string& text, const std::string& variable,
                       const std::string& where)
    : text_(text), variable_(variable), where_(where), impl_(std::make_unique<Impl>()) {
  try {
    impl_->parser.DefineConst("pi", M_PI);
    impl_->parser.DefineVar(variable_, &impl_->variable);
    impl_->parser.SetExpr(text_);
    // Eval once: muparser reports syntax errors and unknown variables here.
    impl_->variable = 0.0;
    impl_->parser.Eval();
    const auto& used = impl_->parser.GetUsedVar();
    constant_ = used.find(variable_) == used.end();
  } catch (const mu::Parser::exception_type& error) {
    throw InputError(fmt::format("{}: expression '{}' does not parse: {} (the variable is '{}')",
                                 where_, text_, error.GetMsg(), variable_));
  }
}

Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

Expression::Expression(const Expression& other)
    : Expression(other.text_, other.variable_, other.where_) {}

Expression& Expression::operator=(const Expression& other) {
  if (this != &other) *this = Expression(other);
  return *this;
}

double Expression::operator()(double value) const {
  impl_->variable = value;
  double result = 0.0;
  try {
    result = impl_->parser.Eval();
  } catch (const mu::Parser::exception_type& error) {
    throw InputError(fmt::format("{}: expression '{}' failed at {} = {}: {}", where_, text_,
                                 variable_, value, error.GetMsg()));
  }
  if (!std::isfinite(result)) {
    throw InputError(fmt::format("{}: expression '{}' is not finite at {} = {}", where_, text_,
                                 variable_, value));
  }
  return result;
}

}  // namespace pdeode
