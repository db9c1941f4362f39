// Settings of the diagnosis (config/diagnose.yaml, section `diagnose:`): the baseline, the DEM
// stage, the replay, the search and the mechanism library's parameter ranges.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/mechanisms.hpp"
#include "virtual_finishing/diagnose/ranking.hpp"

namespace vf::diagnose {

struct GeneratorSettings {
  double ra_noise = 0.03;          // -, relative scatter of one Ra reading
  double ra_resolution_um = 0.1;   // um, scatter floor of a reading (stylus resolution)
  int roughness_repetitions = 3;   // -, workpieces measured per setting
  double roughness_step = 0.001;   // m, between Ra readings across the face
  unsigned long population_seed = 100;  // machine.seed of the truth's first DEM run (another fill)
  int population_runs = 3;         // DEM runs merged into the truth's population per setting
  double conceal_tolerance = 0.01; // -, relative match of the headline figures after concealment
};

struct DiagnoseConfig {
  std::string file;                // this config
  std::string baseline;            // machine experiment of the baseline (absolute)
  std::string sensor_config, predictor_config;  // absolute
  double run_stiffness_factor = 0; // f_k of the DEM population runs
  unsigned long population_seed = 1;  // machine.seed of the first DEM run of a setting
  int population_runs = 2;         // DEM runs per setting (seeds population_seed, +1, ...)
  std::string cache_dir;           // absolute ("" = no cache)
  int population_parallel = 0;     // DEM runs at once when populations are made (0: one per core)
  double fluid_density = 1000;     // kg/m^3, the fluid of the fluid_drag candidate
  int flow_values = 2;             // values of a flow candidate's parameter with DEM runs (flow_models.hpp)
  double process_length_min = 120; // min, process length of generated recordings
  ForwardSettings forward;
  RankSettings rank;
  bool dem_spread = true;          // the chosen fit's values get their spread over the DEM runs (dem_spread.hpp)
  double alpha = 0.05;             // family-wise significance of the located differences
  double replication_z = 2;        // -, |z| the same way on every other DEM realisation for a difference
                                   //   left after the fit to be put down to the library (residual_findings)
  std::vector<Mechanism> mechanisms;
  GeneratorSettings generator;
};

// Reads the `diagnose:` section; paths are relative to the file. Every key is required;
// unknown keys and bad values are refused with a ConfigError naming the file and the key.
DiagnoseConfig load_diagnose_config(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace vf::diagnose
