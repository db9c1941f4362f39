// The instrument noise of the forward model's windows, drawn once per instrument seed and kept:
// a fit evaluates the same windows hundreds of times with the same seeds (common random
// numbers), and drawing the noise (two normals a sample) was most of the instrument's cost.
// Each tape keeps the noise as the configured instrument reads it with no load (read_unloaded),
// so a window's load is converted only where it acts (the ringing fit's other dampings aside).
// The flow candidates' models and the fits that leave a DEM run out convert windows of the same
// instrument seeds, so they share the baseline's tapes (ForwardModel::share_noise). Bounded in
// bytes: past the bound the noise is drawn as it goes, with the same counts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include "virtual_finishing/sensor/front_end.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::diagnose {

class NoiseTapes {
 public:
  // The bound: 1 GiB holds every window of two settings x 8 replicates x 6 windows of 10 s at
  // 20 kHz (26 bytes a sample with the unloaded reading: 499 MB) twice over.
  static constexpr std::size_t kMaxBytes = std::size_t(1) << 30;

  explicit NoiseTapes(const sensor::SensorConfig& sensor) : sensor_(sensor) {}

  // The tape of `seed` with at least `samples` samples; made if `keep` and there is room,
  // otherwise nullptr (the caller draws the noise).
  std::shared_ptr<const sensor::NoiseTape> get(std::uint64_t seed, std::size_t samples, bool keep);

  // Whether a front end with config `c` draws the same noise as these tapes (seed aside).
  bool fits(const sensor::SensorConfig& c) const;

 private:
  const sensor::SensorConfig sensor_;
  std::map<std::uint64_t, std::shared_ptr<const sensor::NoiseTape>> tapes_;
  std::size_t bytes_ = 0;
  std::mutex mutex_;
};

}  // namespace vf::diagnose
