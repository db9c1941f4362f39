#include "virtual_finishing/sensor/measurement_series.hpp"

#include <cmath>
#include <stdexcept>

namespace vf::sensor {

namespace {

void mean_and_std(const std::vector<double>& v, double& mean, double& std_dev) {
  double s = 0.0;
  for (double x : v) s += x;
  mean = s / static_cast<double>(v.size());
  double q = 0.0;
  for (double x : v) q += (x - mean) * (x - mean);
  std_dev = v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0;
}

void require_started(bool started) {
  if (!started)
    throw std::logic_error("MeasurementSeries: call start(time of the first sample) before add() and advance()");
}

}  // namespace

MeasurementSeries::MeasurementSeries(const SensorConfig& c)
    : duration_((validate(c), c.measurement_duration_s)),
      half_sample_(0.5 / c.sample_rate_hz),
      repetitions_(c.repetitions) {}

void MeasurementSeries::start(double t_first_sample) {
  started_ = true;
  t0_ = t_first_sample;
  done_ = 0;
  ignored_ = 0;
  contacts_.assign(repetitions_, 0);
  peak_sum_.assign(repetitions_, 0.0);
  mean_force_.clear();
  frequency_.clear();
}

void MeasurementSeries::add(const SensorEvent& e) {
  require_started(started_);
  const double k = std::floor((e.start_time - t0_ + half_sample_) / duration_);
  if (!(k >= done_ && k < repetitions_)) {  // before the start, already summarised, or after the last
    ++ignored_;
    return;
  }
  const int w = static_cast<int>(k);
  ++contacts_[w];
  peak_sum_[w] += e.peak_force;
}

void MeasurementSeries::advance(double t_analysed, std::vector<MeasurementSummary>& out) {
  require_started(started_);
  while (done_ < repetitions_ && t_analysed >= t0_ + (done_ + 1) * duration_ - half_sample_) {
    const int w = done_++;
    MeasurementSummary s{};
    s.measurement = w + 1;
    s.repetitions = repetitions_;
    s.measurement_duration = duration_;
    s.contacts = contacts_[w];
    s.mean_force = contacts_[w] > 0 ? peak_sum_[w] / static_cast<double>(contacts_[w]) : 0.0;
    s.contact_frequency = static_cast<double>(contacts_[w]) / duration_;
    mean_force_.push_back(s.mean_force);
    frequency_.push_back(s.contact_frequency);
    mean_and_std(mean_force_, s.mean_force_mean, s.mean_force_std);
    mean_and_std(frequency_, s.contact_frequency_mean, s.contact_frequency_std);
    s.complete = done_ == repetitions_;
    out.push_back(s);
  }
}

}  // namespace vf::sensor
