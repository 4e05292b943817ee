#include "pdeode/simulation/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdeode::simulation {

namespace {

/// The least-squares fit log v ≈ a − σ t, accumulated sample by sample.
class LogLinearFit {
 public:
  void Add(double t, double value) {
    const double y = std::log(value);
    n_ += 1;
    st_ += t;
    sy_ += y;
    stt_ += t * t;
    sty_ += t * y;
  }
  /// σ, or NaN with fewer than `least` samples or all at one time.
  double Rate(double least) const {
    const double denominator = n_ * stt_ - st_ * st_;
    return n_ >= least && denominator > 0 ? -(n_ * sty_ - st_ * sy_) / denominator
                                          : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  double n_{0}, st_{0}, sy_{0}, stt_{0}, sty_{0};
};

}  // namespace

void MetricsAccumulator::Add(double t, double signal_norm, const Eigen::VectorXd& control) {
  const double u2 = control.squaredNorm();
  if (first_) {
    metrics_.initial_norm = signal_norm;
    first_ = false;
  } else {
    metrics_.control_energy += 0.5 * (t - last_t_) * (u2 + last_u2_);
  }
  last_t_ = t;
  last_u2_ = u2;
  metrics_.peak_control = std::max(metrics_.peak_control, control.size() ? control.cwiseAbs().maxCoeff() : 0.0);
  // A non-finite norm (a blown-up run) is "not reached", never "reached".
  above_1pct_at_end_ = !std::isfinite(signal_norm) || (signal_norm >= 0.01 * metrics_.initial_norm && signal_norm > 0);
  if (above_1pct_at_end_) last_time_above_1pct_ = t;
  metrics_.final_norm = signal_norm;
  const double floor = std::max(100.0 * absolute_tolerance_, 1e-12 * metrics_.initial_norm);
  if (!fell_below_floor_ && std::isfinite(signal_norm) && signal_norm > floor) {
    above_floor_.emplace_back(t, signal_norm);
  } else {
    fell_below_floor_ = true;
  }
}

RunMetrics MetricsAccumulator::Result() const {
  RunMetrics result = metrics_;
  // ‖s(0)‖ = 0 (or not finite): 1 % of it means nothing, the time stays NaN.
  const bool defined = !first_ && metrics_.initial_norm > 0 && std::isfinite(metrics_.initial_norm);
  if (defined) result.time_to_1pct = above_1pct_at_end_ ? RunMetrics::kNaN : last_time_above_1pct_;
  if (above_floor_.size() < 2) return result;
  // The second half of the interval above the floor: the first half holds the transient.
  const double start = 0.5 * (above_floor_.front().first + above_floor_.back().first);
  LogLinearFit fit;
  for (const auto& [t, norm] : above_floor_) {
    if (t >= start) fit.Add(t, norm);
  }
  const double rate = fit.Rate(2);
  if (!std::isnan(rate)) {
    result.decay_rate_fit = rate;
    result.fit_start = std::find_if(above_floor_.begin(), above_floor_.end(),
                                    [start](const auto& sample) { return sample.first >= start; })->first;
    result.fit_end = above_floor_.back().first;
  }
  return result;
}

RegulationMetricsAccumulator::RegulationMetricsAccumulator(const std::vector<double>& frequencies, double floor)
    : floor_(floor) {
  double slowest = 0.0;
  for (const double omega : frequencies) {
    if (omega > 0.0 && (slowest == 0.0 || omega < slowest)) slowest = omega;
  }
  window_period_ = slowest > 0.0 ? 2.0 * M_PI / slowest : 0.0;
}

void RegulationMetricsAccumulator::FitEnvelope(RegulationMetrics* result) const {
  std::size_t peak = 0, last = 0;
  for (std::size_t i = 0; i < history_.size(); ++i) {
    if (!std::isfinite(history_[i].second)) return;
    if (history_[i].second > history_[peak].second) peak = i;
    if (history_[i].second > floor_) last = i;
  }
  if (last <= peak) return;
  constexpr int kWindows = 20;
  const double t0 = history_[peak].first, length = (history_[last].first - t0) / kWindows;
  if (!(length > 0.0)) return;
  std::vector<std::pair<double, double>> maxima(kWindows, {0.0, -1.0});  // (t_j, m_j)
  for (std::size_t i = peak; i <= last; ++i) {
    const auto [t, e] = history_[i];
    auto& window = maxima[std::min(kWindows - 1, static_cast<int>((t - t0) / length))];
    if (e > window.second) window = {t, e};
  }
  LogLinearFit fit;
  for (int j = kWindows / 2; j < kWindows; ++j) {
    const auto [t, m] = maxima[static_cast<std::size_t>(j)];
    if (!(m > floor_)) continue;
    fit.Add(t, m);
    if (std::isnan(result->fit_start)) result->fit_start = t;
    result->fit_end = t;
  }
  result->envelope_decay_rate = fit.Rate(4);
  if (std::isnan(result->envelope_decay_rate)) {
    result->fit_start = result->fit_end = RunMetrics::kNaN;
  }
}

void RegulationMetricsAccumulator::Add(double t, double error_norm) { history_.emplace_back(t, error_norm); }

RegulationMetrics RegulationMetricsAccumulator::Result() const {
  RegulationMetrics result;
  if (history_.empty()) return result;
  const double t0 = history_.front().first, t_end = history_.back().first;
  const double span = t_end - t0;
  const double window = std::min(window_period_ > 0.0 ? window_period_ : 0.1 * span, 0.5 * span);
  double steady = 0.0;
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const auto [t, e] = history_[i];
    result.peak_error = std::isfinite(e) ? std::max(result.peak_error, e) : e;
    if (t >= t_end - window) steady = std::isfinite(e) ? std::max(steady, e) : e;
    if (i > 0) {
      const auto [t_prev, e_prev] = history_[i - 1];
      result.error_energy += 0.5 * (t - t_prev) * (e * e + e_prev * e_prev);
    }
  }
  result.steady_state_error = steady;
  result.steady_from = t_end - window;
  FitEnvelope(&result);
  const double threshold = 0.01 * result.peak_error;
  if (std::isfinite(result.peak_error) && result.peak_error > 0.0 && history_.back().second < threshold) {
    for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
      if (it->second >= threshold) {
        result.time_to_1pct_peak = it->first;
        break;
      }
    }
  }
  return result;
}

}  // namespace pdeode::simulation
