#include "virtual_finishing/sensor/event_detector.hpp"

#include <algorithm>
#include <cmath>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace vf::sensor {

namespace {

// The smallest count c with c * npc >= threshold; 65536 when no count reaches it. The product is
// monotonic in c, so every count from it on is in contact and every count below it is not.
std::uint32_t lowest_contact_count(double npc, double threshold) {
  std::uint32_t c = static_cast<std::uint32_t>(std::clamp(std::floor(threshold / npc), 0.0, 65536.0));
  while (c > 0 && (c - 1) * npc >= threshold) --c;
  while (c < 65536 && c * npc < threshold) ++c;
  return c;
}

// The first of counts[i, n) at or above `lowest` (n if none). Most of a measurement is out of
// contact: eight counts a comparison instead of a conversion and a product each.
std::size_t skip_below(const std::uint16_t* counts, std::size_t i, std::size_t n, std::uint32_t lowest) {
#ifdef __SSE2__
  // count >= lowest exactly where count - (lowest - 1), saturated at 0, is not 0.
  const __m128i below = _mm_set1_epi16(static_cast<short>(std::min<std::uint32_t>(lowest - 1, 65535)));
  for (; i + 8 <= n; i += 8) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(counts + i));
    if (_mm_movemask_epi8(_mm_cmpeq_epi16(_mm_subs_epu16(v, below), _mm_setzero_si128())) != 0xFFFF) break;
  }
#endif
  while (i < n && counts[i] < lowest) ++i;
  return i;
}

}  // namespace

EventDetector::EventDetector(const SensorConfig& c)
    : rate_((validate(c), c.sample_rate_hz)),
      newton_per_count_(newton_per_count(c)),
      threshold_(c.threshold_n),
      lowest_contact_count_(lowest_contact_count(newton_per_count_, threshold_)) {}

void EventDetector::close(OpenRun& run, std::vector<SensorEvent>& out) const {
  if (run.samples == 0) return;
  const double n = static_cast<double>(run.samples);
  out.push_back({time_of(run.first), n / rate_, run.peak, run.sum / rate_});
  run = OpenRun();
}

void EventDetector::process(double t_first_sample, const std::uint16_t* counts, std::size_t n,
                            std::vector<SensorEvent>& out) {
  if (!started_ || std::abs(t_first_sample - time_of(next_)) > 0.5 / rate_) {
    close(run_, out);
    started_ = true;
    t0_ = t_first_sample;
    next_ = 0;
  }
  // The open run in a local, stored back at the end: through `this` the loop stored and
  // reloaded it at every sample.
  OpenRun run = run_;
  for (std::size_t i = 0; i < n; ++i) {
    if (run.samples == 0 && (i = skip_below(counts, i, n, lowest_contact_count_)) == n) break;
    const double f = counts[i] * newton_per_count_;
    if (f >= threshold_) {
      if (run.samples == 0) run.first = next_ + i;
      ++run.samples;
      run.peak = std::max(run.peak, f);
      run.sum += f;  // summed in sample order, the same whatever the pieces
    } else if (run.samples > 0) {
      close(run, out);
    }
  }
  run_ = run;
  next_ += n;
}

void EventDetector::finish(std::vector<SensorEvent>& out) { close(run_, out); }

double EventDetector::settled_until() const { return in_contact() ? time_of(run_.first) : time_of(next_); }

}  // namespace vf::sensor
