#pragma once
/// @file
/// The error policy of pdeode, in three levels:
///  - `pdeode::Error` and its subclasses: user-facing errors, one class per kind: user input
///    (InputError), plugin contract (PluginError), design (DesignError), numerical failure on
///    valid input (NumericalError), files (IoError). Thrown, caught by the command line host, printed as one line, exit code non-zero.
///  - `PDEODE_THROW_UNLESS(cond, fmt, args...)`: always on; throws `pdeode::InputError` with a
///    message written for the user (what, where, what was expected).
///  - `PDEODE_DEMAND(cond)`: always on; an internal invariant. Prints the expression, file and
///    line and aborts: a violated invariant is a bug in pdeode, never the user's fault.

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace pdeode {

/// Base of every user-facing error. The message is complete and printable on one line.
class __attribute__((visibility("default"))) Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Bad input: a scenario file, a command line value, a parameter of a plugin.
class __attribute__((visibility("default"))) InputError : public Error {
 public:
  using Error::Error;
};

/// A plugin that cannot be loaded or used (wrong ABI, missing symbol, failing factory).
class __attribute__((visibility("default"))) PluginError : public Error {
 public:
  using Error::Error;
};

/// A design that cannot be carried out (unsolvable Sylvester problem, uncontrollable mode).
class __attribute__((visibility("default"))) DesignError : public Error {
 public:
  using Error::Error;
};

/// A numerical step that failed on valid input (a singular factorization, an iteration that did
/// not converge). The message names the step, the size it worked at and what to try.
class __attribute__((visibility("default"))) NumericalError : public Error {
 public:
  using Error::Error;
};

/// Reading or writing files (HDF5, output paths).
class __attribute__((visibility("default"))) IoError : public Error {
 public:
  using Error::Error;
};

/// A place in the input an error found later can name: "file:line:col: key.path" (or
/// "--set key" for an override), captured when the input is read. A plain value: the steps after
/// the bind step carry these instead of parse nodes.
struct InputLocation {
  std::string where;  ///< empty: the message stands alone
  /// @throws InputError "where: message".
  [[noreturn]] void Fail(const std::string& message) const;
};

namespace detail {
[[noreturn]] void AbortOnBrokenInvariant(const char* condition, const char* file, int line,
                                         const std::string& detail);
}  // namespace detail

}  // namespace pdeode

/// Always-on internal invariant: aborts with the expression, file and line when it fails.
#define PDEODE_DEMAND(condition)                                                    \
  do {                                                                              \
    if (!(condition)) {                                                             \
      ::pdeode::detail::AbortOnBrokenInvariant(#condition, __FILE__, __LINE__, ""); \
    }                                                                               \
  } while (false)

/// Always-on internal invariant with an explanation (fmt-style).
#define PDEODE_DEMAND_MSG(condition, ...)                                     \
  do {                                                                        \
    if (!(condition)) {                                                       \
      ::pdeode::detail::AbortOnBrokenInvariant(#condition, __FILE__, __LINE__, \
                                               ::fmt::format(__VA_ARGS__));   \
    }                                                                         \
  } while (false)

/// User-input check: throws pdeode::InputError with the formatted message when it fails.
#define PDEODE_THROW_UNLESS(condition, ...)                           \
  do {                                                                \
    if (!(condition)) {                                               \
      throw ::pdeode::InputError(::fmt::format(__VA_ARGS__));         \
    }                                                                 \
  } while (false)
