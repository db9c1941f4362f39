// The force sensor's processing chain on the load of its contact body (SPEC 7): front end and
// ADC, SD-card log, contact detection, measurement summaries. The force_sensor node feeds it from
// /dem/surface_load, the offline runner directly with the same messages, so both agree.
#pragma once

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "conversions.hpp"
#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/sensor/front_end.hpp"
#include "virtual_finishing/sensor/sd_log.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::nodes {

class SensorPipeline {
 public:
  // Writes the SD-card log and the summaries (sensor_summary.csv) into `output_dir` (none if empty).
  SensorPipeline(const sensor::SensorConfig& c, std::string output_dir, std::string sensor_frame = "sensor")
      : config_(c), front_end_(c), detector_(c), series_(c), dir_(std::move(output_dir)),
        frame_(std::move(sensor_frame)) {}

  template <class Out>
  void on_load(const virtual_finishing::SurfaceLoad& m, Out& out) {
    if (m.header.frame_id != frame_ || m.region != config_.contact_region) return;
    const double period = 1.0 / config_.sample_rate_hz;
    if (std::abs(m.sample_period - period) > 1e-6 * period)
      throw dem::ConfigError("force sensor: the load arrives every " + std::to_string(m.sample_period) +
                             " s but sample_rate_hz asks for " + std::to_string(period) +
                             " s; run the simulator with the same sensor config");
    std::vector<std::uint16_t> counts;
    front_end_.convert(m.normal_force.data(), m.normal_force.size(), counts);
    on_counts(sim_seconds(m.header.stamp), counts, out);
  }

  // The analysis of raw samples, first at time t0 (s): what a real device's log goes through too.
  template <class Out>
  void on_counts(double t0, const std::vector<std::uint16_t>& counts, Out& out) {
    if (!started_) start(t0);
    if (log_) log_->append(counts.data(), counts.size());
    out.put("/sensor/samples", to_msg(t0, config_.sample_rate_hz, front_end_.newton_per_count(), counts),
            sim_stamp(t0), false);
    events_.clear();
    detector_.process(t0, counts.data(), counts.size(), events_);
    analysed_ = t0 + counts.size() / config_.sample_rate_hz;
    report(out);
  }

  // Closes a contact still open and the SD log; measurements not completed are not summarised.
  template <class Out>
  void finish(Out& out) {
    if (!started_) return;
    events_.clear();
    detector_.finish(events_);
    finished_ = true;
    report(out);
    if (log_) log_->close();
  }

  const std::vector<sensor::MeasurementSummary>& summaries() const { return summaries_; }
  std::string summary_file() const { return dir_.empty() ? "" : dir_ + "/sensor_summary.csv"; }
  std::string log_file() const { return dir_.empty() ? "" : dir_ + "/sensor.log"; }

 private:
  void start(double t0) {
    started_ = true;
    first_sample_ = t0;
    series_.start(t0);
    if (dir_.empty()) return;
    sensor::SdLogHeader h{config_.sample_rate_hz, config_.range_n, config_.adc_bits, t0, "emulated", "virtual_finishing"};
    log_ = std::make_unique<sensor::SdLogWriter>(log_file(), h);
    std::ofstream(summary_file())
        << "measurement,start_s,end_s,contacts,mean_force_N,contact_frequency_Hz,mean_force_mean_N,"
           "mean_force_std_N,contact_frequency_mean_Hz,contact_frequency_std_Hz,complete\n";
  }

  template <class Out>
  void report(Out& out) {
    for (const sensor::SensorEvent& e : events_) series_.add(e);
    out.put("/sensor/contacts", to_msg(events_, analysed_), sim_stamp(analysed_), false);
    std::vector<sensor::MeasurementSummary> done;
    series_.advance(finished_ ? analysed_ : std::min(analysed_, detector_.settled_until()), done);
    for (const sensor::MeasurementSummary& s : done) {
      const double t_end = first_sample_ + s.measurement * s.measurement_duration;
      out.put("/sensor/summary", to_msg(s, t_end), sim_stamp(t_end), false);
      summaries_.push_back(s);
      if (!dir_.empty())
        std::ofstream(summary_file(), std::ios::app)
            << s.measurement << ',' << t_end - s.measurement_duration << ',' << t_end << ',' << s.contacts << ','
            << s.mean_force << ',' << s.contact_frequency << ',' << s.mean_force_mean << ',' << s.mean_force_std
            << ',' << s.contact_frequency_mean << ',' << s.contact_frequency_std << ',' << (s.complete ? 1 : 0)
            << '\n';
    }
  }

  sensor::SensorConfig config_;
  sensor::FrontEnd front_end_;
  sensor::EventDetector detector_;
  sensor::MeasurementSeries series_;
  std::string dir_, frame_;
  std::unique_ptr<sensor::SdLogWriter> log_;
  std::vector<sensor::SensorEvent> events_;
  std::vector<sensor::MeasurementSummary> summaries_;
  bool started_ = false, finished_ = false;
  double first_sample_ = 0.0, analysed_ = 0.0;
};

}  // namespace vf::nodes
