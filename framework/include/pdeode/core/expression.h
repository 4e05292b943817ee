#pragma once
/// @file
/// A scalar expression of one variable (x or t) or two (x, y on a plate), as written in scenario files and plugin
/// parameters ("1 + 0.5*sin(pi*x)"). Backed by muparser; parsed once at construction so a
/// malformed expression is reported when the scenario is read, not mid-simulation.

#include <memory>
#include <string>

namespace pdeode {

class Expression {
 public:
  /// @param text      the expression
  /// @param variable  the name of the free variable ("x" or "t")
  /// @param where     key path and location for messages ("pde.parameters.a (file.yaml:7)")
  /// @throws InputError when the text does not parse or uses an unknown variable.
  Expression(const std::string& text, const std::string& variable, const std::string& where);
  /// Two free variables, e.g. "x" and "y": evaluated by the two-argument operator().
  Expression(const std::string& text, const std::string& variable, const std::string& second_variable,
             const std::string& where);
  ~Expression();
  Expression(const Expression& other);
  Expression& operator=(const Expression& other);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;

  /// Value at `value` of the variable. @throws InputError if the result is not finite.
  double operator()(double value) const;
  /// Value at (`value`, `second`) of the two variables. @throws InputError if not finite.
  double operator()(double value, double second) const;
  /// True if the expression does not depend on its variable.
  bool IsConstant() const { return constant_; }
  const std::string& text() const { return text_; }

 private:
  struct Impl;
  std::string text_;
  std::string variable_;
  std::string second_variable_;  ///< empty for an expression of one variable
  std::string where_;
  bool constant_{false};
  std::unique_ptr<Impl> impl_;
};

}  // namespace pdeode
