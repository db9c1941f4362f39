// The study's measurement protocol (SPEC 7): one measurement is a window of
// measurement_duration_s (30 s), repeated `repetitions` (6) times per setting; each window gives
// its number of contacts, their mean peak force and the contact frequency, and the scatter over
// the windows done so far is reported with each one.
//
// Windows are [t0 + k D, t0 + (k+1) D) with t0 the time of the first sample (start()) and D the
// measurement duration. Times are sample times, so boundaries are taken half a sample period
// early: a contact starting on the sample at t0 + D belongs to window 2 even if rounding put its
// time a hair before it. A contact belongs to the window its start time is in.
#pragma once

#include <vector>

#include "virtual_finishing/sensor/sensor_config.hpp"
#include "virtual_finishing/sensor/sensor_event.hpp"

namespace vf::sensor {

struct MeasurementSummary {
  int measurement;              // -, 1-based index of the window just completed
  int repetitions;              // -, windows planned
  double measurement_duration;  // s
  long contacts;                // -, contacts starting in this window
  double mean_force;            // N, mean peak force of this window's contacts (0 if none)
  double contact_frequency;     // Hz, contacts / measurement_duration
  // Over the windows completed so far (a window without contacts counts with mean_force 0):
  // mean and sample standard deviation (n - 1; 0 for one window).
  double mean_force_mean, mean_force_std;                  // N
  double contact_frequency_mean, contact_frequency_std;    // Hz
  bool complete;                // all repetitions done
};

class MeasurementSeries {
 public:
  // Throws ConfigError for an invalid config (see validate()).
  explicit MeasurementSeries(const SensorConfig& c);
  MeasurementSeries(const SensorConfig& c, double t_first_sample) : MeasurementSeries(c) { start(t_first_sample); }

  // Starts a series (forgetting any earlier one) with its first window at the time of the first
  // sample of the stream. Must be called before add() and advance() (they throw
  // std::logic_error otherwise: the series cannot tell the stream's start from a contact).
  void start(double t_first_sample);
  bool started() const { return started_; }

  // Counts a contact in the window its start time is in. Contacts before the start, after the
  // last window, or in a window already summarised are not counted (see ignored()).
  void add(const SensorEvent& e);
  // Tells how far the signal has been analysed, t_analysed = the time of the next sample to come
  // (every contact starting before it must have been add()ed: use EventDetector::settled_until());
  // appends a summary for each window that is now complete, in order. Nothing after complete().
  void advance(double t_analysed, std::vector<MeasurementSummary>& out);

  bool complete() const { return done_ == repetitions_; }
  int measurements_done() const { return done_; }
  long ignored() const { return ignored_; }
  double window_start(int measurement) const { return t0_ + (measurement - 1) * duration_; }  // s, 1-based

 private:
  double duration_, half_sample_;
  int repetitions_;
  bool started_ = false;
  double t0_ = 0.0;
  int done_ = 0;
  long ignored_ = 0;
  std::vector<long> contacts_;       // per window
  std::vector<double> peak_sum_;     // N, per window
  std::vector<double> mean_force_, frequency_;  // of the completed windows
};

}  // namespace vf::sensor
