#include "virtual_finishing/sensor/sensor_config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::sensor {

namespace {

// Counts are stored as uint16, so at most 16 bits.
constexpr int kMaxAdcBits = 16;
constexpr int kMaxRepetitions = 1000000;

struct Problem {
  std::string key, why;
};

std::string show(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// The one list of allowed ranges, used for YAML input and for configs built in code.
std::optional<Problem> first_problem(const SensorConfig& c) {
  auto bad = [](const char* key, double v, const std::string& rule) { return Problem{key, "= " + show(v) + ": must be " + rule}; };
  if (!(c.sample_rate_hz > 0 && std::isfinite(c.sample_rate_hz))) return bad("sample_rate_hz", c.sample_rate_hz, "> 0");
  if (!(c.range_n > 0 && std::isfinite(c.range_n))) return bad("range_n", c.range_n, "> 0");
  if (c.adc_bits < 1 || c.adc_bits > kMaxAdcBits) return bad("adc_bits", c.adc_bits, "in [1, 16]");
  if (!(c.threshold_n > 0 && c.threshold_n <= c.range_n))
    return bad("threshold_n", c.threshold_n, "in (0, range_n = " + show(c.range_n) + "]");
  if (!(c.oscillation_rms_n >= 0 && c.oscillation_rms_n <= c.range_n))
    return bad("oscillation_rms_n", c.oscillation_rms_n, "in [0, range_n = " + show(c.range_n) + "]");
  // The oscillation must be resolved by the samples (below the Nyquist frequency).
  if (!(c.oscillation_frequency_hz > 0 && c.oscillation_frequency_hz < 0.5 * c.sample_rate_hz))
    return bad("oscillation_frequency_hz", c.oscillation_frequency_hz,
               "in (0, sample_rate_hz / 2 = " + show(0.5 * c.sample_rate_hz) + ")");
  // Underdamped: the contact body rings (the discretisation in resonator.cpp assumes it).
  if (!(c.oscillation_damping_ratio > 0 && c.oscillation_damping_ratio < 1))
    return bad("oscillation_damping_ratio", c.oscillation_damping_ratio, "in (0, 1)");
  if (!(c.noise_rms_n >= 0 && c.noise_rms_n <= c.range_n))
    return bad("noise_rms_n", c.noise_rms_n, "in [0, range_n = " + show(c.range_n) + "]");
  if (!(c.measurement_duration_s * c.sample_rate_hz >= 1 && std::isfinite(c.measurement_duration_s)))
    return bad("measurement_duration_s", c.measurement_duration_s, ">= one sample period (1 / sample_rate_hz)");
  if (c.repetitions < 1 || c.repetitions > kMaxRepetitions) return bad("repetitions", c.repetitions, "in [1, 1000000]");
  if (c.contact_region.empty()) return Problem{"contact_region", "must not be empty"};
  return std::nullopt;
}

unsigned long seed_value(const vf::dem::YamlReader& r, const std::string& key) {
  const std::string s = r.text(key);
  const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) r.fail(key, "= " + s + ": must be a whole number in [0, 2^64 - 1]");
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno == ERANGE || v > static_cast<unsigned long long>(static_cast<unsigned long>(-1)))
    r.fail(key, "= " + s + ": must be a whole number in [0, 2^64 - 1]");
  return static_cast<unsigned long>(v);
}

}  // namespace

SensorConfig parse_sensor_config(const vf::dem::YamlReader& r) {
  r.only_keys({"sample_rate_hz", "range_n", "adc_bits", "threshold_n", "oscillation_rms_n", "oscillation_frequency_hz",
               "oscillation_damping_ratio", "noise_rms_n", "measurement_duration_s", "repetitions",
               "contact_region", "seed"});
  SensorConfig c;
  c.sample_rate_hz = r.number("sample_rate_hz");
  c.range_n = r.number("range_n");
  c.adc_bits = r.whole("adc_bits", 1, kMaxAdcBits);
  c.threshold_n = r.number("threshold_n");
  c.oscillation_rms_n = r.number("oscillation_rms_n");
  c.oscillation_frequency_hz = r.number("oscillation_frequency_hz");
  c.oscillation_damping_ratio = r.number("oscillation_damping_ratio");
  c.noise_rms_n = r.number("noise_rms_n");
  c.measurement_duration_s = r.number("measurement_duration_s");
  c.repetitions = r.whole("repetitions", 1, kMaxRepetitions);
  c.contact_region = r.text("contact_region");
  c.seed = seed_value(r, "seed");
  if (const auto p = first_problem(c)) r.fail(p->key, p->why);
  return c;
}

SensorConfig load_sensor_config(const std::string& yaml_path) {
  return parse_sensor_config(vf::dem::YamlReader::open(yaml_path).child("sensor"));
}

void validate(const SensorConfig& c) {
  if (const auto p = first_problem(c)) throw vf::dem::ConfigError("sensor config: " + p->key + " " + p->why);
}

double newton_per_count(const SensorConfig& c) { return c.range_n / static_cast<double>(full_scale_count(c)); }

unsigned full_scale_count(const SensorConfig& c) {
  if (c.adc_bits < 1 || c.adc_bits > kMaxAdcBits) validate(c);  // throws, naming adc_bits
  return (1u << c.adc_bits) - 1u;
}

}  // namespace vf::sensor
