// Fingerprints for cache keys: FNV-1a, 64 bit, so the same bytes give the same value on every
// machine, standard library and run (std::hash promises none of that).
#pragma once

#include <cstdint>
#include <string>

namespace vf::dem {

// FNV-1a of `bytes`, continuing from `h` (the offset basis starts a new fingerprint).
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 14695981039346656037ull);

// FNV-1a of a file's bytes; throws ConfigError naming the file when it cannot be read.
std::uint64_t file_fingerprint(const std::string& path);

// 16 hexadecimal digits.
std::string hex_text(std::uint64_t h);

}  // namespace vf::dem
