// Errors raised when an input (YAML key, mesh file, timestep) is refused, and when a run
// becomes unstable. The message always names the file/key or body concerned.
#pragma once

#include <stdexcept>
#include <string>

namespace vf::dem {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vf::dem
