#include "virtual_finishing/diagnose/noise_tapes.hpp"

namespace vf::diagnose {

namespace {

// Two normals a sample, the unloaded reading and its count.
std::size_t bytes_of(std::size_t samples) { return (3 * sizeof(double) + sizeof(std::uint16_t)) * samples; }

}  // namespace

std::shared_ptr<const sensor::NoiseTape> NoiseTapes::get(std::uint64_t seed, std::size_t samples, bool keep) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = tapes_.find(seed);
    // The unloaded reading is as long as the tape, also when no noise source is on.
    const bool long_enough = it != tapes_.end() && it->second->unloaded_reading.size() >= samples;
    if (long_enough) return it->second;
    if (!keep) return nullptr;
    if (bytes_ + bytes_of(samples) > kMaxBytes) return nullptr;
  }
  sensor::SensorConfig c = sensor_;
  c.seed = seed;
  auto drawn = std::make_shared<sensor::NoiseTape>(sensor::draw_noise(c, samples));
  sensor::read_unloaded(c, samples, *drawn);
  std::shared_ptr<const sensor::NoiseTape> t = std::move(drawn);
  std::lock_guard<std::mutex> lock(mutex_);
  bytes_ += bytes_of(samples);
  tapes_[seed] = t;
  return t;
}

bool NoiseTapes::fits(const sensor::SensorConfig& c) const {
  return c.noise_rms_n == sensor_.noise_rms_n && c.oscillation_rms_n == sensor_.oscillation_rms_n;
}

}  // namespace vf::diagnose
