#pragma once
// Progress of `pdeode batch` on stderr: one line per finished run with the counts done / failed /
// left and an estimate of the time left, from the throughput so far (so it accounts for however
// many runs go on at once).

#include <chrono>
#include <cstddef>
#include <string>

namespace pdeode::cli {

class BatchProgress {
 public:
  /// `to_run`: the runs this invocation does (kept complete runs are not counted).
  explicit BatchProgress(std::size_t to_run);
  void Finished(const std::string& id, bool complete, double seconds, const std::string& message);
  std::size_t done() const { return done_; }
  std::size_t failed() const { return failed_; }
  double elapsed() const;

 private:
  std::size_t to_run_;
  std::size_t done_{0}, failed_{0};
  std::chrono::steady_clock::time_point start_;
};

/// "1h 02m", "3m 05s", "12s".
std::string FormatDuration(double seconds);

}  // namespace pdeode::cli
