// The DEM stage of the diagnosis: one run of the baseline's machine experiment per setting, with
// the force sensor and a workpiece dropped in, collecting the contact population (every media
// contact on the sensor and on the workpieces' measured faces). Runs are cached by the
// experiment and the files it names, the setting and the seed, so the DEM runs once per baseline.
#pragma once

#include <functional>
#include <string>

#include "virtual_finishing/diagnose/contact_population.hpp"

namespace vf::diagnose {

struct PopulationRequest {
  std::string baseline_experiment;   // machine experiment YAML of the baseline
  std::string setting;               // name, e.g. "RS 11 G 140"
  std::string media;                 // media type for machine.media
  double disc_speed_rpm = 140;       // min^-1
  double run_stiffness_factor = 0;   // f_k of the run (0: the baseline's own)
  unsigned long seed = 1;            // machine.seed of the run (a different seed pours a different fill)
  std::string cache_dir;             // where populations are kept ("" = never cached)
};

// Runs (or reads from the cache) the population of one setting. The stiffness of every contact
// is stored as the run had it, with stiffness_rescale = f_k baseline / f_k run.
ContactPopulation dem_population(const PopulationRequest& r, const std::function<void(const std::string&)>& log);

}  // namespace vf::diagnose
