// Settings of the emulated wireless force sensor (SPEC 7), read from config/sensor.yaml,
// section `sensor:`. Every key is required: the values, their units, ranges and sources are
// documented in that file, and nothing here has a built-in value.
#pragma once

#include <string>

namespace vf::dem {
class YamlReader;
}

namespace vf::sensor {

struct SensorConfig {
  double sample_rate_hz = 0;             // Hz, ADC sample rate (SPEC 7: 20 kHz)
  double range_n = 0;                    // N, full scale of the load cell (SPEC 7: 25 N)
  int adc_bits = 0;                      // -, ADC resolution (SPEC 7: 10)
  double threshold_n = 0;                // N, a sample at or above it is in contact (SPEC 7: 0.3 N)
  double oscillation_rms_n = 0;          // N, rms of the contact body's own random oscillation (ours)
  double oscillation_frequency_hz = 0;   // Hz, natural frequency of the contact body on the load cell (ours)
  double oscillation_damping_ratio = 0;  // -, its damping ratio, (0, 1) (ours)
  double noise_rms_n = 0;                // N, rms of the amplifier's white electrical noise (ours)
  double measurement_duration_s = 0;     // s, one measurement window (SPEC 7: 30 s)
  int repetitions = 0;                   // -, measurements per setting (SPEC 7: 6)
  std::string contact_region;            // mesh region of the sensor whose load the load cell reads
  unsigned long seed = 0;                // seed of the noise generators
};

// Reads a `sensor:` map. Missing, unknown and out-of-range keys are refused with a ConfigError
// naming the file and the key.
SensorConfig parse_sensor_config(const vf::dem::YamlReader& section);
// Opens `yaml_path` and reads its section `sensor:`.
SensorConfig load_sensor_config(const std::string& yaml_path);

// Checks a config built in code against the same ranges as the YAML reader; throws ConfigError
// "sensor config: key = value: must be ..." for the first bad value. The classes below call it.
void validate(const SensorConfig& c);

// N per ADC count: range_n / (2^adc_bits - 1).
double newton_per_count(const SensorConfig& c);
// Largest ADC count, 2^adc_bits - 1.
unsigned full_scale_count(const SensorConfig& c);

}  // namespace vf::sensor
