#include "virtual_finishing/sensor/event_detector.hpp"

#include <algorithm>
#include <cmath>

namespace vf::sensor {

EventDetector::EventDetector(const SensorConfig& c)
    : rate_((validate(c), c.sample_rate_hz)), newton_per_count_(newton_per_count(c)), threshold_(c.threshold_n) {}

void EventDetector::close(OpenRun& run, std::vector<SensorEvent>& out) const {
  if (run.samples == 0) return;
  const double n = static_cast<double>(run.samples);
  out.push_back({time_of(run.first), n / rate_, run.peak, run.sum / rate_});
  run = OpenRun();
}

void EventDetector::process(double t_first_sample, const std::uint16_t* counts, std::size_t n,
                            std::vector<SensorEvent>& out) {
  if (!started_ || std::abs(t_first_sample - time_of(next_)) > 0.5 / rate_) {
    close(run_, out);
    started_ = true;
    t0_ = t_first_sample;
    next_ = 0;
  }
  // The open run in a local, stored back at the end: through `this` the loop stored and
  // reloaded it at every sample.
  OpenRun run = run_;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = counts[i] * newton_per_count_;
    if (f >= threshold_) {
      if (run.samples == 0) run.first = next_ + i;
      ++run.samples;
      run.peak = std::max(run.peak, f);
      run.sum += f;  // summed in sample order, the same whatever the pieces
    } else if (run.samples > 0) {
      close(run, out);
    }
  }
  run_ = run;
  next_ += n;
}

void EventDetector::finish(std::vector<SensorEvent>& out) { close(run_, out); }

double EventDetector::settled_until() const { return in_contact() ? time_of(run_.first) : time_of(next_); }

}  // namespace vf::sensor
