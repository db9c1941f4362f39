#include "virtual_finishing/sensor/front_end.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

// Whether front ends of configs a and b read the same noise alike (the seed aside).
bool reads_alike(const SensorConfig& a, const SensorConfig& b) {
  return a.sample_rate_hz == b.sample_rate_hz && a.range_n == b.range_n && a.adc_bits == b.adc_bits &&
         a.oscillation_rms_n == b.oscillation_rms_n && a.oscillation_frequency_hz == b.oscillation_frequency_hz &&
         a.oscillation_damping_ratio == b.oscillation_damping_ratio && a.noise_rms_n == b.noise_rms_n;
}

// How near the load's response must have come to its input, in counts, to be taken as at rest:
// the exact response then stays within a few times this of the input (Resonator::settle), so a
// count it changes is a reading within some 1e-12 counts of a rounding edge.
constexpr double kRestCounts = 1e-12;

// Samples per pass of the resonance before the ADC converts them (see run()).
constexpr std::size_t kBlock = 512;

bool finite_force(double f) { return std::abs(f) <= std::numeric_limits<double>::max(); }  // NaN: false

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
      tape_(tape),
      superposed_(tape && !tape->unloaded_reading.empty() && reads_alike(c, tape->unloaded_config)),
      load_resonance_(c.oscillation_frequency_hz, c.oscillation_damping_ratio, c.sample_rate_hz) {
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

void read_unloaded(const SensorConfig& c, std::size_t samples, NoiseTape& t) {
  t.unloaded_reading.clear();
  t.unloaded_counts.clear();
  FrontEnd front(c, t);  // without an unloaded reading: sample by sample
  if ((c.oscillation_rms_n > 0 && t.oscillation.size() < samples) || (c.noise_rms_n > 0 && t.electrical.size() < samples))
    throw std::out_of_range("read_unloaded: the noise tape is shorter than " + std::to_string(samples) + " samples");
  const std::vector<double> no_load(samples, 0.0);
  std::vector<double> reading(samples);
  std::vector<std::uint16_t> counts(samples);
  front.run(no_load.data(), c.oscillation_rms_n > 0 ? t.oscillation.data() : nullptr,
            c.noise_rms_n > 0 ? t.electrical.data() : nullptr, samples, counts.data(), reading.data());
  t.unloaded_reading.swap(reading);
  t.unloaded_counts.swap(counts);
  t.unloaded_config = c;
}

void FrontEnd::convert(const double* force_n, std::size_t n, std::vector<std::uint16_t>& counts) {
  const auto not_finite = [&] {
    const std::size_t k = std::find_if(force_n, force_n + n, [](double f) { return !std::isfinite(f); }) - force_n;
    return std::invalid_argument("FrontEnd::convert: force sample " + std::to_string(k) + " is not finite");
  };
  const bool oscillating = oscillation_scale_ > 0, noisy = noise_rms_ > 0;
  if (tape_ && ((oscillating && tape_next_ + n > tape_->oscillation.size()) ||
                (noisy && tape_next_ + n > tape_->electrical.size()) ||
                (superposed_ && tape_next_ + n > tape_->unloaded_reading.size())))
    throw std::out_of_range("FrontEnd::convert: past the end of the noise tape");
  const std::size_t at = counts.size();
  counts.resize(at + n);
  std::uint16_t* out = counts.data() + at;
  if (tape_) {
    // Checked as it is converted: a diagnosis converts loads from memory, and a pass of its own
    // read each once more. Nothing is kept of a load that is refused.
    const bool finite = superposed_ ? run_superposed(force_n, n, out)
                                    : run(force_n, oscillating ? tape_->oscillation.data() + tape_next_ : nullptr,
                                          noisy ? tape_->electrical.data() + tape_next_ : nullptr, n, out);
    if (!finite) {
      counts.resize(at);
      throw not_finite();
    }
    tape_next_ += n;
    return;
  }
  // Drawn piece by piece, the random numbers change the state as they go: the load is checked first,
  // in one pass without an early exit (it vectorises).
  bool finite = true;
  for (std::size_t k = 0; k < n; ++k) finite &= finite_force(force_n[k]);
  if (!finite) {
    counts.resize(at);
    throw not_finite();
  }
  constexpr std::size_t kPiece = 1024;
  double oscillation[kPiece], electrical[kPiece];
  for (std::size_t k = 0; k < n; k += kPiece) {
    const std::size_t m = std::min(kPiece, n - k);
    for (std::size_t j = 0; j < m; ++j) {
      if (oscillating) oscillation[j] = oscillation_random_.normal();
      if (noisy) electrical[j] = noise_random_.normal();
    }
    run(force_n + k, oscillating ? oscillation : nullptr, noisy ? electrical : nullptr, m, out + k);
  }
}

bool FrontEnd::run(const double* force_n, const double* oscillation, const double* electrical, std::size_t n,
                   std::uint16_t* out, double* readings) {
  // The state in a local: read through `this` it was reloaded at every sample (a count's store
  // might alias it): 12.3 ns a sample against 10.2 (measured, before the clamp lost its branches).
  Resonator r = resonator_;
  const double scale = oscillation_scale_, rms = noise_rms_;
  bool finite = true;
  // Two passes over blocks: the resonance, a chain of dependent operations from sample to sample,
  // then the ADC, independent per sample. In one loop the ADC's division and conversions held up
  // the chain: 8.6 ns a sample against 3.7, one thread, the noise tapes read from memory (measured,
  // the same counts).
  alignas(16) double block[kBlock];
  for (std::size_t k0 = 0; k0 < n; k0 += kBlock) {
    const std::size_t m = std::min(kBlock, n - k0);
    double* reading = readings ? readings + k0 : block;
    for (std::size_t j = 0; j < m; ++j) {
      double u = force_n[k0 + j];
      finite &= finite_force(u);
      if (oscillation) u += scale * oscillation[k0 + j];
      double f = r.step(u);
      if (electrical) f += rms * electrical[k0 + j];
      reading[j] = f;
    }
    quantise(reading, m, out + k0);
  }
  if (finite) resonator_ = r;
  return finite;
}

bool FrontEnd::run_superposed(const double* force_n, std::size_t n, std::uint16_t* out) {
  Resonator r = load_resonance_;
  const double* unloaded = tape_->unloaded_reading.data() + tape_next_;
  const std::uint16_t* unloaded_counts = tape_->unloaded_counts.data() + tape_next_;
  const double tolerance = kRestCounts * newton_per_count_;
  bool finite = true;
  alignas(16) double reading[kBlock];
  for (std::size_t k = 0; k < n;) {
    if (r.still()) {
      // Held at its input u until the load changes (a force not finite changes it too): the noise's
      // reading plus u.
      const double u = r.output();
      const std::size_t end = std::find_if(force_n + k, force_n + n, [u](double f) { return f != u; }) - force_n;
      if (u == 0.0) {
        std::copy(unloaded_counts + k, unloaded_counts + end, out + k);
      } else {
        for (std::size_t k0 = k; k0 < end; k0 += kBlock) {
          const std::size_t m = std::min(kBlock, end - k0);
          for (std::size_t j = 0; j < m; ++j) reading[j] = unloaded[k0 + j] + u;
          quantise(reading, m, out + k0);
        }
      }
      k = end;
      if (k == n) break;
    }
    // Moving (from sample k, whose load differs from the rest's): sample by sample until it has
    // died away, at most a block at a time.
    const std::size_t last = std::min(n, k + kBlock);
    std::size_t j = k;
    while (j < last) {
      const double u = force_n[j];
      finite &= finite_force(u);
      reading[j - k] = unloaded[j] + r.step(u);
      ++j;
      if (r.settle(u, tolerance)) break;
    }
    quantise(reading, j - k, out + k);
    k = j;
  }
  if (finite) load_resonance_ = r;
  return finite;
}

void FrontEnd::quantise(const double* force_n, std::size_t n, std::uint16_t* out) const {
  std::size_t k = 0;
#ifdef __SSE2__
  // Two samples per instruction. Clamping before truncating equals clamp(floor(x + 0.5)): below 0
  // both give 0, above full scale both give full scale, and between, truncation is floor.
  const __m128d per_count = _mm_set1_pd(newton_per_count_), half = _mm_set1_pd(0.5), zero = _mm_setzero_pd(),
                top = _mm_set1_pd(full_scale_);
  for (; k + 2 <= n; k += 2) {
    const __m128d c = _mm_add_pd(_mm_div_pd(_mm_loadu_pd(force_n + k), per_count), half);
    const __m128i counts = _mm_cvttpd_epi32(_mm_min_pd(_mm_max_pd(c, zero), top));
    out[k] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(counts));
    out[k + 1] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_srli_si128(counts, 4)));
  }
#endif
  for (; k < n; ++k) out[k] = quantise(force_n[k]);
}

}  // namespace vf::sensor
