// Pieces of the SD-card log format (docs/sensor_log_format.md) shared by the writer and the reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "virtual_finishing/sensor/sd_log.hpp"

namespace vf::sensor::sd_log_format {

constexpr const char* kMagic = "VFSENSORLOG";   // first line: magic, a blank, the version
constexpr const char* kVersion = "1";
constexpr std::size_t kMaxHeaderBytes = 65536;  // the "data:" line must end within these
constexpr int kCountFieldWidth = 20;            // `samples:` value, right-aligned, rewritten on close
constexpr const char* kOpenCount = "open";      // `samples:` value of a file that was never closed

// A finite decimal number, nothing else on the text (C locale).
bool parse_number(const std::string& text, double& v);
// Decimal digits only, at most 19.
bool parse_whole(const std::string& text, std::uint64_t& v);
// Without leading and trailing blanks and tabs.
std::string trim(const std::string& s);
// Throws ConfigError "path: ..." for a header value out of range or text that is not one line
// without leading or trailing blanks.
void check_header(const std::string& path, const SdLogHeader& h);

}  // namespace vf::sensor::sd_log_format
