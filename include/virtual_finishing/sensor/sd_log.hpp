// The sensor's SD-card log: the raw ADC counts with the time of the first sample, so emulated and
// real logs go through the same tools (EventDetector works on counts alone). The file format is
// documented in docs/sensor_log_format.md: an ASCII header ("VFSENSORLOG 1", `key: value` lines,
// "data:") followed by the samples as little-endian uint16; sample i is at
// start_time + i / sample_rate_hz.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace vf::sensor {

struct SdLogHeader {
  double sample_rate_hz;  // Hz, > 0
  double range_n;         // N, full scale, > 0 (N per count = range_n / (2^adc_bits - 1))
  int adc_bits;           // -, [1, 16]
  double start_time;      // s, time of sample 0 (finite)
  std::string device;     // free text on one line, no leading or trailing blanks
  std::string note;       // free text on one line, no leading or trailing blanks
};

class SdLogWriter {
 public:
  // Creates (truncates) the file and writes the header; throws ConfigError naming the file for a
  // file that cannot be created or a header value out of range.
  SdLogWriter(const std::string& path, const SdLogHeader& h);
  SdLogWriter(const SdLogWriter&) = delete;
  SdLogWriter& operator=(const SdLogWriter&) = delete;
  // Appends n samples. Throws ConfigError (writing nothing) if a count is above 2^adc_bits - 1 or
  // the write fails, std::logic_error after close().
  void append(const std::uint16_t* counts, std::size_t n);
  // Writes the number of samples into the header and closes the file; does nothing the second time.
  void close();
  // Closes the file if close() was not called (errors are swallowed here: call close() to see them).
  ~SdLogWriter();

  std::uint64_t samples() const { return samples_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::streamoff count_field_ = 0;  // byte offset of the sample count in the header
  std::uint64_t samples_ = 0;
  unsigned full_scale_ = 0;
  bool open_ = false;
};

struct SdLog {
  SdLogHeader header;
  std::vector<std::uint16_t> counts;
};

// Reads a log; throws ConfigError "path: what is wrong" for a file that cannot be opened, bad
// magic or version, a missing, repeated or bad header value, a truncated header or data section,
// trailing bytes, or a count above 2^adc_bits - 1.
SdLog read_sd_log(const std::string& path);

}  // namespace vf::sensor
