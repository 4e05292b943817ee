#pragma once
// Reading an untrusted file in a child process: libhdf5 itself can crash (SIGSEGV in its global
// heap reader) or loop on a file whose bytes are damaged, and no check before the read can rule
// that out. The child does the read and sends back bytes; the parent turns a crash or a timeout
// into an error it can report.
#include <chrono>
#include <functional>
#include <string>

namespace pdeode::storage_detail {

struct IsolatedResult {
  bool ok{false};
  std::string payload;  ///< what `work` returned (ok)
  std::string failure;  ///< why not (the signal, the timeout, a failed fork)
};

/// Runs `work` in a forked child and returns its result. Where fork fails, `work` runs here.
IsolatedResult RunIsolated(const std::function<std::string()>& work, std::chrono::seconds timeout);

/// Length-prefixed fields for the payload.
void PutString(std::string* out, const std::string& value);
void PutNumber(std::string* out, double value);
/// @return false when `in` ends early (a payload cut short).
bool GetString(const std::string& in, std::size_t* at, std::string* value);
bool GetNumber(const std::string& in, std::size_t* at, double* value);

}  // namespace pdeode::storage_detail
