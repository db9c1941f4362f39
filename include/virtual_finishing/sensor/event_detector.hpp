// Contact detection on ADC counts alone (SPEC 7), so it works the same on emulated and on real
// SD-card logs. A sample is in contact when counts * newton_per_count >= threshold_n; a run of
// consecutive such samples is one contact. Because the sensor has one load cell, media touching
// the contact body at the same time are one run and one contact (SPEC 7).
//
// Sample i of a process() call is at t_first_sample + i / sample_rate. The detector keeps its own
// clock from the first call: a call whose t_first_sample continues the stream (within half a
// sample period) is timed from that clock, so splitting a stream into pieces changes nothing, not
// even the rounding of the times. A call that does not continue it (a gap, or time running back)
// closes a contact still open and restarts the clock at its t_first_sample.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "virtual_finishing/sensor/sensor_config.hpp"
#include "virtual_finishing/sensor/sensor_event.hpp"

namespace vf::sensor {

class EventDetector {
 public:
  // Throws ConfigError for an invalid config (see validate()).
  explicit EventDetector(const SensorConfig& c);

  // Appends the contacts that end in these samples; a run still open at the last sample is
  // continued by the next call (or closed by finish()).
  void process(double t_first_sample, const std::uint16_t* counts, std::size_t n, std::vector<SensorEvent>& out);
  // Closes a contact still open at the end of the stream.
  void finish(std::vector<SensorEvent>& out);

  bool in_contact() const { return run_.samples > 0; }
  // Time up to which every contact that starts before it has been reported: the start of the
  // contact still open, else the time of the next sample expected. Pass it to
  // MeasurementSeries::advance() so a contact that spans a window end is counted in its window.
  double settled_until() const;

 private:
  // A run of samples at or above the threshold: one contact while it lasts.
  struct OpenRun {
    std::uint64_t first = 0, samples = 0;  // index of its first sample, samples so far
    double peak = 0.0, sum = 0.0;          // N, largest sample and sum of the samples
  };

  double time_of(std::uint64_t index) const { return t0_ + static_cast<double>(index) / rate_; }
  // Appends the contact of `run` if it has samples, and empties it.
  void close(OpenRun& run, std::vector<SensorEvent>& out) const;

  double rate_, newton_per_count_, threshold_;
  // The smallest count that reads at or above the threshold (counts * newton_per_count, as a
  // sample is judged): out of contact, the samples below it are skipped as integers.
  std::uint32_t lowest_contact_count_;
  bool started_ = false;
  double t0_ = 0.0;           // s, time of sample 0 of the clock
  std::uint64_t next_ = 0;    // index of the next sample expected
  OpenRun run_;               // the run still open at the last sample processed
};

}  // namespace vf::sensor
