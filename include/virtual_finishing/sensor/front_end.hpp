// The sensor's front end (SPEC 7): contact body + load cell + amplifier + ADC, from the force on
// the contact body to ADC counts, one sample at a time.
//
// Model, per sample k at the sample rate f_s (h = 1/f_s):
//  1. Input: the summed normal force of all media on the contact body (one load cell, so
//     simultaneous contacts are already one force; SPEC 7), held over the sample interval that
//     ends at sample k: an instantaneous sample, or better the mean over the interval when
//     the source is sampled finer.
//  2. The contact body's own oscillation: white noise w_k ~ N(0, 1) scaled by s is added to the
//     load before the resonance, so it rings at the same natural frequency as after an impact;
//     s = oscillation_rms_n / sqrt(P00) with P00 the stationary variance of the resonance for
//     unit white input (Resonator::stationary), so the oscillation reads oscillation_rms_n rms.
//     The oscillator starts in that stationary state (drawn from its covariance), so there is no
//     warm-up transient.
//  3. Contact body dynamics: u_k = F_k + s w_k through the damped second-order Resonator
//     (natural frequency, damping ratio from the config; exact discretisation; static gain 1).
//  4. Amplifier: white electrical noise of noise_rms_n is added to the resonator output.
//  5. ADC: counts = round(F / newton_per_count) clamped to [0, 2^bits - 1]: the load cell reads
//     compression, so a negative reading clips at 0 and an overload at full scale.
// The two noise sources have their own generators (seeded from `seed`), so each is the same
// whatever the other's rms, and the whole chain is deterministic for a seed. All state carries over
// between convert() calls: one call or many pieces give the same counts.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "virtual_finishing/dem/random.hpp"
#include "virtual_finishing/sensor/resonator.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::sensor {

// The random numbers a FrontEnd draws for `samples` samples with a seed, drawn once: a caller that
// converts many loads with the same seed (a fit with common random numbers) passes the tape
// instead of drawing them again. Converting with a tape gives the same counts as without.
struct NoiseTape {
  double start[2] = {0, 0};          // the oscillator's stationary start
  std::vector<double> oscillation;   // unit normals, one per sample
  std::vector<double> electrical;    // unit normals, one per sample
  // The tape as a front end of config `unloaded_config` reads it with no load: N before the ADC,
  // one per sample, and their counts; empty unless read_unloaded() made them. A front end of that
  // config converts a load as this reading plus the resonance's response to the load alone (the
  // resonance is linear), the counts the same but for round-off. Between contacts that response
  // has died away and the counts are copied: a diagnosis's loads are nil most of the time, and
  // the resonance, one sample after the other, was half of its cost.
  std::vector<double> unloaded_reading;  // N
  std::vector<std::uint16_t> unloaded_counts;
  SensorConfig unloaded_config;
};
NoiseTape draw_noise(const SensorConfig& c, std::size_t samples);
// Makes t's unloaded reading, `samples` long, for front ends of config c (t drawn with c).
void read_unloaded(const SensorConfig& c, std::size_t samples, NoiseTape& t);

// max(0, min(c, full_scale)), and 0 for NaN, without branches: at no load the noise puts the
// reading on either side of 0 at random, and the compiler's branches there were mispredicted
// every other sample (a conversion took 9.8 ns a sample with them, 4.5 without, measured). GCC
// turns std::min and std::max of doubles into branches too, so on x86-64 the SSE2 instructions
// are asked for by name.
inline double clamp_count(double c, double full_scale) {
#ifdef __SSE2__
  return _mm_cvtsd_f64(_mm_min_sd(_mm_max_sd(_mm_set_sd(c), _mm_setzero_pd()), _mm_set_sd(full_scale)));
#else
  return c > 0.0 ? std::min(c, full_scale) : 0.0;
#endif
}

class FrontEnd {
 public:
  // Throws ConfigError for an invalid config (see validate()).
  explicit FrontEnd(const SensorConfig& c);
  // Takes its random numbers from `tape` (drawn with c.seed; kept alive by the caller) while it
  // lasts, and its unloaded reading if that was made for a config that reads as c does;
  // convert() throws std::out_of_range beyond the tape's end.
  FrontEnd(const SensorConfig& c, const NoiseTape& tape);

  // Appends the counts of n consecutive samples of the summed normal force (N) on the contact
  // body. Throws std::invalid_argument (state untouched) if a force is not finite.
  void convert(const double* force_n, std::size_t n, std::vector<std::uint16_t>& counts);

  double newton_per_count() const { return newton_per_count_; }  // range / (2^bits - 1)
  std::uint16_t full_scale_count() const { return full_scale_; }  // 2^bits - 1
  // The ADC alone: round(force / newton_per_count) clamped to [0, full scale].
  std::uint16_t quantise(double force_n) const {
    // floor(x + 0.5) rounds as std::round does for every x that does not clip to 0, and is faster.
    const double c = std::floor(force_n / newton_per_count_ + 0.5);
    return static_cast<std::uint16_t>(clamp_count(c, full_scale_));
  }
  // The ADC over n samples: the same counts, faster.
  void quantise(const double* force_n, std::size_t n, std::uint16_t* out) const;

 private:
  double newton_per_count_;
  std::uint16_t full_scale_;
  double oscillation_scale_;  // N per unit white input of the resonance
  double noise_rms_;
  Resonator resonator_;
  vf::dem::Random oscillation_random_, noise_random_;
  const NoiseTape* tape_ = nullptr;
  std::size_t tape_next_ = 0;
  // With the tape's unloaded reading: the resonance driven by the load alone, from rest.
  bool superposed_ = false;
  Resonator load_resonance_;
  FrontEnd(const SensorConfig& c, const NoiseTape* tape);  // both public constructors
  void start_stationary(double rms, double z0, double z1);
  // n samples: unit normals of the oscillation and the electrical noise (null: that source is off).
  // Whether every force was finite; if not, the state is left as it was (the counts are not).
  // `readings` (if not null) receives the readings before the ADC.
  bool run(const double* force_n, const double* oscillation, const double* electrical, std::size_t n,
           std::uint16_t* out, double* readings = nullptr);
  // The same from the tape's unloaded reading at the tape's place, plus the load's response.
  bool run_superposed(const double* force_n, std::size_t n, std::uint16_t* out);
  friend void read_unloaded(const SensorConfig& c, std::size_t samples, NoiseTape& t);
};

}  // namespace vf::sensor
