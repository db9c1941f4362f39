// Reproducible random numbers: mt19937_64 is fully specified by the C++ standard, the
// conversions to deviates below are ours (the std:: distributions differ between standard
// libraries), so a seed gives the same numbers everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

class Random {
 public:
  explicit Random(std::uint64_t seed) : g_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Standard normal by Box-Muller (both deviates of a pair are used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = 0.0;
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double rho = std::sqrt(-2.0 * std::log(u1));
    const double phi = 2.0 * kPi * u2;
    spare_ = rho * std::sin(phi);
    has_spare_ = true;
    return rho * std::cos(phi);
  }
  // A uniformly distributed rotation (Shoemake's method).
  Quat orientation() {
    const double u1 = uniform(), u2 = 2.0 * kPi * uniform(), u3 = 2.0 * kPi * uniform();
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized();
  }

 private:
  std::mt19937_64 g_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace vf::dem
