#include "virtual_finishing/sensor/sd_log_format.hpp"

#include <cmath>
#include <locale>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/number_text.hpp"

namespace vf::sensor::sd_log_format {

using vf::dem::ConfigError;
using vf::dem::number_text;

bool parse_number(const std::string& text, double& v) {
  std::istringstream s(text);
  s.imbue(std::locale::classic());
  s >> v;
  if (s.fail()) return false;
  s >> std::ws;
  return s.eof() && std::isfinite(v);
}

bool parse_whole(const std::string& text, std::uint64_t& v) {
  if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  v = std::stoull(text);
  return true;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

namespace {

void check_text(const std::string& path, const char* key, const std::string& v) {
  if (v.find_first_of("\r\n") != std::string::npos) throw ConfigError(path + ": " + key + " must be on one line");
  if (trim(v) != v) throw ConfigError(path + ": " + key + " must not start or end with blanks");
}

}  // namespace

void check_header(const std::string& path, const SdLogHeader& h) {
  if (!(h.sample_rate_hz > 0 && std::isfinite(h.sample_rate_hz)))
    throw ConfigError(path + ": sample_rate_hz = " + number_text(h.sample_rate_hz) + ": must be > 0");
  if (!(h.range_n > 0 && std::isfinite(h.range_n)))
    throw ConfigError(path + ": range_n = " + number_text(h.range_n) + ": must be > 0");
  if (h.adc_bits < 1 || h.adc_bits > 16)
    throw ConfigError(path + ": adc_bits = " + std::to_string(h.adc_bits) + ": must be in [1, 16]");
  if (!std::isfinite(h.start_time)) throw ConfigError(path + ": start_time_s must be finite");
  check_text(path, "device", h.device);
  check_text(path, "note", h.note);
}

}  // namespace vf::sensor::sd_log_format
