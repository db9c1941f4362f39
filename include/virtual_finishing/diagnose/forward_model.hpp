// The forward model: from the DEM contact populations of the baseline (one per setting) and a set
// of model parameters to the observables the recordings hold, through the same instrument model
// and the same analysis as the real data (replay.hpp, observables.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "virtual_finishing/diagnose/contact_population.hpp"
#include "virtual_finishing/diagnose/mechanisms.hpp"
#include "virtual_finishing/diagnose/noise_tapes.hpp"
#include "virtual_finishing/diagnose/observables.hpp"
#include "virtual_finishing/diagnose/replay.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::diagnose {

// What is recorded for one setting, so that the simulation produces the same observables.
struct SettingPlan {
  std::string name;                     // e.g. "RS 11 G 140"
  std::vector<double> process_times_h;  // h, start of each force measurement in the process
  std::vector<double> x_w;              // m, roughness positions (empty: no roughness recorded)
  double process_length_h = 2;          // h, process time before the roughness was measured
};

struct ForwardSettings {
  ReplaySettings replay;
  double window_s = 10;                 // s, simulated length of one measurement window
  double kernel = 0.001;                // m, half-width of the I_c kernel across the face
  double trace_band = 0;                // m, the profile comes from the face contacts within this central
                                        //   strip along y (where Ra is traced, away from the face's ends);
                                        //   0: the whole face
  Analysis analysis;                    // how recordings and simulation are analysed alike
};

// The DEM runs of one setting (several seeds: a short run of a tumbling sensor depends on where
// the sensor went, and the spread between runs is part of the simulation's uncertainty).
using SettingRuns = std::vector<ContactPopulation>;

class ForwardModel {
 public:
  // `runs[i]` are the DEM runs of `plans[i]` (at least one).
  ForwardModel(std::vector<SettingRuns> runs, std::vector<SettingPlan> plans, sensor::SensorConfig sensor,
               predict::PredictorConfig predictor, ForwardSettings settings);

  // The baseline's physics: every mechanism at its null value, the instrument as configured.
  ModelParameters baseline() const;

  // Simulated data: per setting `replicates` replicates, replicate r from DEM run r mod (runs),
  // each with its own resampled population (so their spread shows the finite DEM runs), and one
  // window per planned measurement.
  // `keep_noise`: keep the instrument noise of these seeds for the next call (a fit's common
  // random numbers; see noise_tapes.hpp).
  std::vector<SettingData> simulate(const ModelParameters& p, int replicates, bool force, bool roughness,
                                    std::uint64_t seed, bool keep_noise = false) const;
  std::vector<Observable> observe(const ModelParameters& p, int replicates, bool force, bool roughness,
                                  std::uint64_t seed, bool keep_noise = false) const;

  // One measurement window from DEM run `run` as a real instrument would have logged it: ADC counts.
  std::vector<std::uint16_t> window_counts(int setting, int run, const ModelParameters& p, double duration,
                                           double process_time_h, std::uint64_t seed, std::uint64_t pool_seed,
                                           bool keep_noise = false) const;
  std::vector<double> profile(int setting, int run, const ModelParameters& p, std::uint64_t pool_seed) const;
  // dRa from the face contacts of all the setting's DEM runs together, not resampled: the best
  // estimate of the process's I_c. (The mean of single runs' profiles is biased low where
  // contacts are few: the roughness law is concave in I_c.)
  std::vector<double> expected_profile(int setting, const ModelParameters& p) const;

  const std::vector<SettingPlan>& plans() const { return plans_; }
  const ForwardSettings& settings() const { return settings_; }
  const sensor::SensorConfig& sensor() const { return sensor_; }
  const predict::PredictorConfig& predictor() const { return predictor_; }
  // Takes its instrument noise from `other`'s tapes (tapes are by instrument seed, and the flow
  // candidates' models and the leave-one-out fits convert windows of the baseline's seeds). Throws
  // std::invalid_argument if the two instruments' noise differs.
  void share_noise(const ForwardModel& other);

  const std::vector<SettingRuns>& runs() const { return runs_; }  // face contacts: those in the trace band
  // m, the span of x_w the media reach: from the setting's DEM runs' face contacts together, their
  // nearest approach to either end of the face, mirrored; {NaN, NaN} when they put fewer than
  // analysis.min_reach_contacts there (too few to say where media reach).
  std::pair<double, double> face_reach(int setting) const { return reach_[setting]; }

 private:
  std::vector<SettingRuns> runs_;
  std::vector<ContactPopulation> pooled_;  // per setting, its runs merged
  std::vector<std::vector<double>> contacts_near_;  // per setting and x_w: pooled face contacts within a kernel width
  std::vector<std::pair<double, double>> reach_;    // per setting: face_reach()
  std::vector<SettingPlan> plans_;
  sensor::SensorConfig sensor_;
  predict::PredictorConfig predictor_;
  ForwardSettings settings_;
  std::vector<double> unreached(int setting) const;  // Profile::unreached of the setting's positions
  std::shared_ptr<NoiseTapes> noise_;  // the instrument noise by seed, perhaps shared (share_noise)
};

// Median approach speed of the contacts on the sensors of all populations (m/s): where the
// power-law candidates are matched to the linear law.
double median_approach_speed(const std::vector<SettingRuns>& runs);

// lost_bodies_finding of each of the model's settings whose DEM runs lost bodies; `machine` as there.
std::vector<std::string> lost_bodies_findings(const ForwardModel& model, const std::string& machine = "");

}  // namespace vf::diagnose
