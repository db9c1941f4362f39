// Writing the SD-card log (format: docs/sensor_log_format.md).
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/number_text.hpp"
#include "virtual_finishing/sensor/sd_log.hpp"
#include "virtual_finishing/sensor/sd_log_format.hpp"

namespace vf::sensor {

using namespace sd_log_format;
using vf::dem::ConfigError;
using vf::dem::number_text;

SdLogWriter::SdLogWriter(const std::string& path, const SdLogHeader& h) : path_(path) {
  check_header(path, h);
  full_scale_ = (1u << h.adc_bits) - 1u;
  out_.open(path, std::ios::out | std::ios::binary | std::ios::trunc);
  if (!out_) throw ConfigError(path + ": cannot create the log file");
  std::ostringstream s;
  s << kMagic << ' ' << kVersion << '\n'
    << "sample_rate_hz: " << number_text(h.sample_rate_hz) << '\n'
    << "range_n: " << number_text(h.range_n) << '\n'
    << "adc_bits: " << h.adc_bits << '\n'
    << "start_time_s: " << number_text(h.start_time) << '\n'
    << "device: " << h.device << '\n'
    << "note: " << h.note << '\n'
    << "samples: ";
  count_field_ = static_cast<std::streamoff>(s.str().size());
  s << std::setw(kCountFieldWidth) << kOpenCount << '\n' << "data:\n";
  const std::string text = s.str();
  out_.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out_) throw ConfigError(path + ": cannot write the log header");
  open_ = true;
}

void SdLogWriter::append(const std::uint16_t* counts, std::size_t n) {
  if (!open_) throw std::logic_error(path_ + ": append() after close()");
  std::vector<char> bytes(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (counts[i] > full_scale_)
      throw ConfigError(path_ + ": sample " + std::to_string(samples_ + i) + " = " + std::to_string(counts[i]) +
                        " is above the full scale of " + std::to_string(full_scale_) + " counts");
    bytes[2 * i] = static_cast<char>(counts[i] & 0xFFu);  // little-endian whatever the host
    bytes[2 * i + 1] = static_cast<char>(counts[i] >> 8);
  }
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw ConfigError(path_ + ": writing samples failed");
  samples_ += n;
}

void SdLogWriter::close() {
  if (!open_) return;
  open_ = false;
  out_.seekp(count_field_);
  out_ << std::setw(kCountFieldWidth) << samples_;
  out_.close();
  if (out_.fail()) throw ConfigError(path_ + ": closing the log failed");
}

SdLogWriter::~SdLogWriter() {
  try {
    close();
  } catch (...) {
  }
}

}  // namespace vf::sensor
