#include "batch_progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pdeode::cli {

BatchProgress::BatchProgress(std::size_t to_run)
    : to_run_(to_run), start_(std::chrono::steady_clock::now()) {}

double BatchProgress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string FormatDuration(double seconds) {
  const long total = std::lround(std::max(seconds, 0.0));
  if (total >= 3600) return fmt::format("{}h {:02d}m", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{}m {:02d}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

void BatchProgress::Finished(const std::string& id, bool complete, double seconds,
                             const std::string& message) {
  ++done_;
  if (!complete) ++failed_;
  const std::size_t left = to_run_ - done_;
  const double rate = done_ / std::max(elapsed(), 1e-9);  // runs per second, all workers together
  const std::string eta = left == 0 ? "0s" : FormatDuration(left / rate);
  const int width = static_cast<int>(fmt::format("{}", to_run_).size());
  std::fprintf(stderr, "[%*zu/%zu] %-8s %s (%.2f s)  done %zu, failed %zu, left %zu, ETA %s\n", width, done_,
               to_run_, complete ? "complete" : "FAILED", id.c_str(), seconds, done_ - failed_, failed_, left,
               eta.c_str());
  if (!complete) std::fprintf(stderr, "%*s  %s\n", 2 * width + 3, "", message.c_str());
}

}  // namespace pdeode::cli
