// Reading and checking an SD-card log (format: docs/sensor_log_format.md).
#include <cstring>
#include <map>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/sensor/sd_log.hpp"
#include "virtual_finishing/sensor/sd_log_format.hpp"

namespace vf::sensor {

using namespace sd_log_format;
using vf::dem::ConfigError;

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& why) { throw ConfigError(path + ": " + why); }

}  // namespace

SdLog read_sd_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the sensor log");

  // Header: the lines up to "data:", within the first kMaxHeaderBytes bytes.
  std::string head(kMaxHeaderBytes, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  in.clear();
  if (head.empty()) refuse(path, "empty file, not a sensor log");
  if (head.compare(0, std::strlen(kMagic) + 1, std::string(kMagic) + " ") != 0)
    refuse(path, "bad magic: not a sensor log (the first line must be 'VFSENSORLOG 1')");
  std::size_t pos = 0;
  int line_no = 0;
  bool data_line = false;
  std::map<std::string, std::string> values;
  while (!data_line) {
    const std::size_t end = head.find('\n', pos);
    if (end == std::string::npos) {
      if (head.size() == kMaxHeaderBytes)
        refuse(path, "no 'data:' line in the first " + std::to_string(kMaxHeaderBytes) + " bytes");
      refuse(path, "truncated header: no 'data:' line");
    }
    std::string line = head.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      const std::string magic = std::string(kMagic) + " ";
      if (line != magic + kVersion)
        refuse(path, "unsupported version '" + line.substr(magic.size()) + "' (this reader knows " + kVersion + ")");
      continue;
    }
    if (line == "data:") {
      data_line = true;
      continue;
    }
    if (trim(line).empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos || colon == 0)
      refuse(path, "header line " + std::to_string(line_no) + ": expected 'key: value', got '" + line + "'");
    const std::string key = trim(line.substr(0, colon));
    if (!values.emplace(key, trim(line.substr(colon + 1))).second)
      refuse(path, "header key '" + key + "' appears twice");
  }
  const std::streamoff data_start = static_cast<std::streamoff>(pos);

  auto value = [&](const char* key) -> const std::string& {
    const auto it = values.find(key);
    if (it == values.end()) refuse(path, std::string("header key '") + key + "' is missing");
    return it->second;
  };
  auto number = [&](const char* key) {
    double v = 0.0;
    if (!parse_number(value(key), v))
      refuse(path, std::string(key) + " = '" + value(key) + "': must be a finite number");
    return v;
  };
  SdLog log;
  SdLogHeader& h = log.header;
  h.sample_rate_hz = number("sample_rate_hz");
  h.range_n = number("range_n");
  std::uint64_t bits = 0;
  if (!parse_whole(value("adc_bits"), bits) || bits < 1 || bits > 16)
    refuse(path, "adc_bits = '" + value("adc_bits") + "': must be a whole number in [1, 16]");
  h.adc_bits = static_cast<int>(bits);
  h.start_time = number("start_time_s");
  h.device = value("device");
  h.note = value("note");
  check_header(path, h);

  // Data: the rest of the file.
  in.seekg(0, std::ios::end);
  const std::streamoff data_bytes = in.tellg() - data_start;
  in.seekg(data_start);
  std::uint64_t n = 0;
  const std::string& count = value("samples");
  if (count == kOpenCount) {  // never closed: the file size tells
    if (data_bytes % 2 != 0)
      refuse(path, "odd number of data bytes (" + std::to_string(data_bytes) + "): the last sample is cut");
    n = static_cast<std::uint64_t>(data_bytes / 2);
  } else {
    if (!parse_whole(count, n)) refuse(path, "samples = '" + count + "': must be a whole number or 'open'");
    const auto bytes_held = static_cast<std::uint64_t>(data_bytes);
    if (bytes_held / 2 < n)
      refuse(path, "truncated: the header says " + std::to_string(n) + " samples (" + std::to_string(2 * n) +
                       " bytes) but the file holds " + std::to_string(bytes_held) + " data bytes");
    if (bytes_held > 2 * n)
      refuse(path, std::to_string(bytes_held - 2 * n) + " bytes after the " + std::to_string(n) +
                       " samples the header announces");
  }
  std::vector<unsigned char> bytes(2 * n);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uint64_t>(in.gcount()) != bytes.size()) refuse(path, "reading the samples failed");
  const unsigned full_scale = (1u << h.adc_bits) - 1u;
  log.counts.resize(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const unsigned c = bytes[2 * i] | (static_cast<unsigned>(bytes[2 * i + 1]) << 8);
    if (c > full_scale)
      refuse(path, "sample " + std::to_string(i) + " = " + std::to_string(c) + " counts: above the full scale 2^" +
                       std::to_string(h.adc_bits) + " - 1 = " + std::to_string(full_scale));
    log.counts[i] = static_cast<std::uint16_t>(c);
  }
  return log;
}

}  // namespace vf::sensor
