// Recordings from a hidden truth, to prove the diagnosis on data whose cause is known: the
// baseline plus mechanisms at chosen strengths, on DEM populations of another seed than the
// tool's, through the instrument model with its noise, with the study's repetitions (force logs as
// SD-card files, Ra readings with scatter). The effect is concealed: the stiffness factor (for
// force-side mechanisms) and the roughness law's coefficient (for roughness-side ones) are retuned
// so that the headline figures - the mean contact force over the settings and the face-average
// dRa - match those of the truth's own baseline.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "virtual_finishing/diagnose/diagnose_config.hpp"
#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/recordings.hpp"

namespace vf::diagnose {

struct TruthSpec {
  std::vector<std::pair<std::string, double>> mechanisms;  // name -> value of its parameter (none: a null case)
};

struct GeneratedTruth {
  ModelParameters params;          // everything, after concealment
  double headline_force_baseline = 0, headline_force = 0;   // N, mean contact force over the settings
  double headline_dra_baseline = 0, headline_dra = 0;       // %, face-average dRa over the settings
  bool concealed = true;           // both headlines matched within generator.conceal_tolerance (else the
                                   //   ordinary parameter ran into its range: the effect shows in them)
  // What the hidden effect leaves in the recordings at best: chi^2 of the truth's expected
  // observables against its own baseline's with the ordinary parameters refitted to them (the
  // same DEM runs, so no simulation noise), over the recordings' own uncertainty. A tool with a
  // perfect simulation could not name an effect whose signal is below its evidence level plus
  // the parameter's BIC cost.
  double signal_chi2 = 0;
  // The same seen through the tool's uncertainty: the recordings' and, counted as the tool
  // counts it (locate.simulation_variance_factor times the spread of rank.uncertainty_replicates),
  // that of a simulation made of the truth's DEM runs. Those are merged into one population, so
  // the spread leaves out the run-to-run part that the tool's own runs have: the figure is an
  // upper bound of what this tool, with its DEM stage, could see. Below the evidence level plus
  // the parameter's BIC cost it cannot name the effect.
  double tool_signal_chi2 = 0;
};

// Writes recordings.yaml, the SD-card logs and roughness.csv into `dir` (the settings' names,
// media and speeds from `settings`); returns the truth (the caller keeps it away from the tool).
// When the truth changes the bulk flow, `truth_model` is the machine with it and `baseline_machine`
// the baseline's at the same DEM seeds: the headline figures are concealed against that one.
GeneratedTruth generate_recordings(const ForwardModel& truth_model, const DiagnoseConfig& config,
                                   const std::vector<RecordedSetting>& settings, const TruthSpec& truth,
                                   const sensor::SensorConfig& sensor, const std::string& dir, std::uint64_t seed,
                                   const ForwardModel* baseline_machine = nullptr);

// The plans the generator records: repetitions x measurement_duration_s of force, spread evenly
// over the process, and Ra every roughness_step across the face.
std::vector<SettingPlan> generator_plans(const std::vector<RecordedSetting>& settings, const DiagnoseConfig& config,
                                         const sensor::SensorConfig& sensor, double face_width);

}  // namespace vf::diagnose
