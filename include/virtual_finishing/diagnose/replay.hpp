// Replays a contact population through candidate physics: media impacts become force pulses on
// the contact body under a given normal contact law (linear or power law, with or without a
// lubricating film, with worn media), the pulses sum into the load the load cell feels (one load
// cell: simultaneous contacts merge, SPEC 7) and go through the instrument model (FrontEnd, then
// EventDetector on the counts, as for a real SD-card log). Face contacts become the I_c profile
// across the measured face and, through the roughness law, the dRa profile.
//
// Why replay and not a new DEM run per candidate: the contact law changes the few hundred
// microseconds of each impact, not the flow of the bed that sets how fast and how often media
// arrive; a second or so of DEM gives the arrivals, and each candidate is evaluated in
// milliseconds, so hundreds of candidates fit in the time of one DEM run.
#pragma once

#include <cstdint>
#include <vector>

#include "virtual_finishing/diagnose/contact_population.hpp"
#include "virtual_finishing/diagnose/mechanisms.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/sensor/front_end.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"
#include "virtual_finishing/sensor/sensor_event.hpp"

namespace vf::diagnose {

struct ReplaySettings {
  double enduring_factor = 3;   // -, a contact lasting longer than this many linear impact durations
                                //   is a lasting contact (pressed by the bed), replayed as recorded
  int steps_per_impact = 60;    // -, integration steps over one linear impact
  double reference_speed = 0;   // m/s, where a power law and the linear law give the same peak
                                //   (the median approach speed of the baseline's impacts)
};

// One sample stream of the contact body: `duration` s from process time `process_time_h`.
struct ReplayWindow {
  double duration = 0;          // s
  double process_time_h = 0;    // h, time since the start of the process (media wear)
};

// The load (N, one value per sample) the contact body feels over one window: contacts drawn
// from `population` at its contact-body rate, at random times, each one a pulse under `p`.
// `pool_seed` != 0 first resamples the population (bootstrap), so that the spread over pool
// seeds shows how much a finite DEM run leaves uncertain.
std::vector<double> replay_load(const ContactPopulation& population, const ModelParameters& p,
                                const ReplaySettings& s, const ReplayWindow& w, double sample_rate_hz,
                                std::uint64_t seed, std::uint64_t pool_seed);

// The force of one impact, sampled: the mean force over each sample interval from the first touch
// (appended to `out` starting at out[first]); returns the number of samples touched.
int impact_pulse(const SensorContact& c, const ModelParameters& p, const ReplaySettings& s, double mass_factor,
                 double sample_rate_hz, double phase, std::vector<double>& out, std::size_t first);

// The instrument: load -> counts (FrontEnd with the mechanism's offset and ringing), with its
// noise drawn from `seed`, or taken from `tape` (drawn with that seed) when given.
std::vector<std::uint16_t> instrument_counts(std::vector<double> load, const sensor::SensorConfig& base,
                                             const ModelParameters& p, std::uint64_t seed,
                                             const sensor::NoiseTape* tape = nullptr);
// Contacts in counts, detected as in a real log (nominal config, `t0` the first sample's time).
std::vector<sensor::SensorEvent> detect_events(const std::vector<std::uint16_t>& counts,
                                               const sensor::SensorConfig& base, double t0);

// dRa (%) at each of `centres` (m, x_w) after the process: I_c from the face contacts (kernel
// density of half-width `kernel` m across the face, over the population's simulated time, on a
// strip of `face_width` x `face_length` of each face; a contact's work is W_c plus its friction work at the predictor's
// sliding_work_weight plus sliding_weight), the roughness law of `predictor` with coefficient_scale, fluid
// abrasion on top: 1 - dRa_total = (1 - dRa_media)(1 - fluid_removal). Media wear lowers the work
// by the mean mass factor over `process_time_h`. `pool_seed` != 0 resamples the face contacts.
std::vector<double> dra_profile(const ContactPopulation& population, const ModelParameters& p,
                                const predict::PredictorConfig& predictor, const std::vector<double>& centres,
                                double kernel, double process_time_h, std::uint64_t pool_seed);

// Mass of worn media relative to new at process time t (h): 1 - wear_rate t, at least 0.5.
double wear_mass_factor(const ModelParameters& p, double process_time_h);

}  // namespace vf::diagnose
