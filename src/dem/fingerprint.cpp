#include "virtual_finishing/dem/fingerprint.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::uint64_t file_fingerprint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || !std::filesystem::is_regular_file(path)) throw ConfigError(path + ": cannot be read (no such file)");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw ConfigError(path + ": reading it failed");
  return fnv1a(bytes);
}

std::string hex_text(std::uint64_t h) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace vf::dem
