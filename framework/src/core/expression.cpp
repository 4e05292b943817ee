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
  double second{0.0};
};

Expression::Expression(const std::string& text, const std::string& variable,
                       const std::string& where)
    : Expression(text, variable, std::string(), where) {}

Expression::Expression(const std::string& text, const std::string& variable,
                       const std::string& second_variable, const std::string& where)
    : text_(text), variable_(variable), second_variable_(second_variable), where_(where),
      impl_(std::make_unique<Impl>()) {
  const std::string named = second_variable_.empty() ? "the variable is '" + variable_ + "'"
                                                     : "the variables are '" + variable_ + "' and '" + second_variable_ + "'";
  try {
    impl_->parser.DefineConst("pi", M_PI);
    impl_->parser.DefineVar(variable_, &impl_->variable);
    if (!second_variable_.empty()) impl_->parser.DefineVar(second_variable_, &impl_->second);
    impl_->parser.SetExpr(text_);
    // Eval once: muparser reports syntax errors and unknown variables here.
    impl_->parser.Eval();
    const auto& used = impl_->parser.GetUsedVar();
    constant_ = used.find(variable_) == used.end() &&
                (second_variable_.empty() || used.find(second_variable_) == used.end());
  } catch (const mu::Parser::exception_type& error) {
    throw InputError(fmt::format("{}: expression '{}' does not parse: {} ({})", where_, text_,
                                 error.GetMsg(), named));
  }
}

Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

Expression::Expression(const Expression& other)
    : Expression(other.text_, other.variable_, other.second_variable_, other.where_) {}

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

double Expression::operator()(double value, double second) const {
  impl_->second = second;
  const std::string at = fmt::format("{} = {}, {} = {}", variable_, value, second_variable_, second);
  impl_->variable = value;
  double result = 0.0;
  try {
    result = impl_->parser.Eval();
  } catch (const mu::Parser::exception_type& error) {
    throw InputError(fmt::format("{}: expression '{}' failed at {}: {}", where_, text_, at, error.GetMsg()));
  }
  if (!std::isfinite(result)) {
    throw InputError(fmt::format("{}: expression '{}' is not finite at {}", where_, text_, at));
  }
  return result;
}

}  // namespace pdeode
