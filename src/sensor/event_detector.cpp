#include "virtual_finishing/sensor/event_detector.hpp"

#include <algorithm>
#include <cmath>

namespace vf::sensor {

EventDetector::EventDetector(const SensorConfig& c)
    : rate_((validate(c), c.sample_rate_hz)), newton_per_count_(newton_per_count(c)), threshold_(c.threshold_n) {}

void EventDetector::close(std::vector<SensorEvent>& out) {
  if (run_samples_ == 0) return;
  const double n = static_cast<double>(run_samples_);
  out.push_back({time_of(run_first_), n / rate_, run_peak_, run_sum_ / rate_});
  run_samples_ = 0;
  run_peak_ = run_sum_ = 0.0;
}

void EventDetector::process(double t_first_sample, const std::uint16_t* counts, std::size_t n,
                            std::vector<SensorEvent>& out) {
  if (!started_ || std::abs(t_first_sample - time_of(next_)) > 0.5 / rate_) {
    close(out);
    started_ = true;
    t0_ = t_first_sample;
    next_ = 0;
  }
  // The open run in locals, written back where a run closes and at the end: through `this` the
  // loop stored and reloaded it at every sample, and called close() at every quiet one.
  std::uint64_t first = run_first_, samples = run_samples_;
  double peak = run_peak_, sum = run_sum_;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = counts[i] * newton_per_count_;
    if (f >= threshold_) {
      if (samples == 0) first = next_ + i;
      ++samples;
      peak = std::max(peak, f);
      sum += f;  // summed in sample order, the same whatever the pieces
    } else if (samples > 0) {
      run_first_ = first, run_samples_ = samples, run_peak_ = peak, run_sum_ = sum;
      close(out);
      samples = 0;
      peak = sum = 0.0;
    }
  }
  run_first_ = first, run_samples_ = samples, run_peak_ = peak, run_sum_ = sum;
  next_ += n;
}

void EventDetector::finish(std::vector<SensorEvent>& out) { close(out); }

double EventDetector::settled_until() const { return in_contact() ? time_of(run_first_) : time_of(next_); }

}  // namespace vf::sensor
