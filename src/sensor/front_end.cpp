#include "virtual_finishing/sensor/front_end.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vf::sensor {

namespace {

// The electrical noise gets its own stream, seeded apart from the oscillation's (splitmix64 of
// the seed), so switching one source off leaves the other's samples unchanged.
std::uint64_t other_stream(std::uint64_t seed) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

const SensorConfig& checked(const SensorConfig& c) {
  validate(c);
  return c;
}

}  // namespace

FrontEnd::FrontEnd(const SensorConfig& c) : FrontEnd(c, nullptr) {}

FrontEnd::FrontEnd(const SensorConfig& c, const NoiseTape& tape) : FrontEnd(c, &tape) {}

FrontEnd::FrontEnd(const SensorConfig& c, const NoiseTape* tape)
    : newton_per_count_(vf::sensor::newton_per_count(checked(c))),
      full_scale_(static_cast<std::uint16_t>(vf::sensor::full_scale_count(c))),
      oscillation_scale_(0.0),
      noise_rms_(c.noise_rms_n),
      resonator_(c.oscillation_frequency_hz, c.oscillation_damping_ratio, c.sample_rate_hz),
      oscillation_random_(c.seed),
      noise_random_(other_stream(c.seed)),
      tape_(tape) {
  if (c.oscillation_rms_n <= 0) return;
  if (tape_) {
    start_stationary(c.oscillation_rms_n, tape_->start[0], tape_->start[1]);
  } else {
    const double z0 = oscillation_random_.normal(), z1 = oscillation_random_.normal();
    start_stationary(c.oscillation_rms_n, z0, z1);
  }
}

// Starts in the stationary state: x0 = s L z, L the Cholesky factor of the covariance P.
void FrontEnd::start_stationary(double rms, double z0, double z1) {
  oscillation_scale_ = rms / std::sqrt(resonator_.stationary(0, 0));
  const double l00 = std::sqrt(resonator_.stationary(0, 0));
  const double l10 = resonator_.stationary(1, 0) / l00;
  const double l11 = std::sqrt(std::max(0.0, resonator_.stationary(1, 1) - l10 * l10));
  resonator_.set_state(oscillation_scale_ * l00 * z0, oscillation_scale_ * (l10 * z0 + l11 * z1));
}

NoiseTape draw_noise(const SensorConfig& c, std::size_t samples) {
  validate(c);
  vf::dem::Random oscillation(c.seed), electrical(other_stream(c.seed));
  NoiseTape t;
  if (c.oscillation_rms_n > 0) {
    t.start[0] = oscillation.normal();
    t.start[1] = oscillation.normal();
  }
  t.oscillation.resize(c.oscillation_rms_n > 0 ? samples : 0);
  t.electrical.resize(c.noise_rms_n > 0 ? samples : 0);
  for (double& z : t.oscillation) z = oscillation.normal();
  for (double& z : t.electrical) z = electrical.normal();
  return t;
}

void FrontEnd::convert(const double* force_n, std::size_t n, std::vector<std::uint16_t>& counts) {
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(force_n[k]))
      throw std::invalid_argument("FrontEnd::convert: force sample " + std::to_string(k) + " is not finite");
  counts.reserve(counts.size() + n);
  if (tape_) {
    if ((oscillation_scale_ > 0 && tape_next_ + n > tape_->oscillation.size()) ||
        (noise_rms_ > 0 && tape_next_ + n > tape_->electrical.size()))
      throw std::out_of_range("FrontEnd::convert: past the end of the noise tape");
    for (std::size_t k = 0; k < n; ++k, ++tape_next_) {
      double u = force_n[k];
      if (oscillation_scale_ > 0) u += oscillation_scale_ * tape_->oscillation[tape_next_];
      double f = resonator_.step(u);
      if (noise_rms_ > 0) f += noise_rms_ * tape_->electrical[tape_next_];
      counts.push_back(quantise(f));
    }
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    double u = force_n[k];
    if (oscillation_scale_ > 0) u += oscillation_scale_ * oscillation_random_.normal();
    double f = resonator_.step(u);
    if (noise_rms_ > 0) f += noise_rms_ * noise_random_.normal();
    counts.push_back(quantise(f));
  }
}

}  // namespace vf::sensor
