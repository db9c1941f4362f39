// The node parameters of config/session.yaml that shape a session's messages, read for the
// offline tools (the live nodes get the same keys from the parameter server).
#pragma once

#include <string>

#include "../nodes/sim_recorder.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::runner {

inline nodes::RecorderPeriods read_recorder_periods(const std::string& session_file, const sensor::SensorConfig& sensor) {
  const dem::YamlReader sim = dem::YamlReader::open(session_file).child("dem_simulator");
  nodes::RecorderPeriods p;
  p.clock = sim.in_range("clock_period", 1e-6, 1.0, p.clock);
  p.media = sim.in_range("media_period", 1e-6, 10.0, p.media);
  p.contact_slice = sim.in_range("contact_slice", 1e-6, 10.0, p.contact_slice);
  p.load_sample = 1.0 / sensor.sample_rate_hz;
  p.load_region = sensor.contact_region;
  return p;
}

inline double read_publish_period(const std::string& session_file) {
  return dem::YamlReader::open(session_file).child("roughness_predictor").in_range("publish_period", 1e-6, 1000.0, 0.1);
}

}  // namespace vf::runner
