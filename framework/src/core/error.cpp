#include "pdeode/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace pdeode {

void InputLocation::Fail(const std::string& message) const {
  if (where.empty()) throw InputError(message);
  throw InputError(where + ": " + message);
}

}  // namespace pdeode

namespace pdeode::detail {

void AbortOnBrokenInvariant(const char* condition, const char* file, int line,
                            const std::string& detail) {
  std::fprintf(stderr, "pdeode: internal invariant violated: %s%s%s\n  at %s:%d\n", condition,
               detail.empty() ? "" : " -- ", detail.c_str(), file, line);
  std::fflush(stderr);
  std::abort();
}

}  // namespace pdeode::detail
