// The DEM stage of the diagnosis: one run of the baseline's machine experiment per setting, with
// the force sensor and a workpiece dropped in, collecting the contact population (every media
// contact on the sensor and on the workpieces' measured faces). Runs are cached by the
// experiment and the files it names, the setting and the seed, so the DEM runs once per baseline.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "virtual_finishing/diagnose/contact_population.hpp"
#include "virtual_finishing/diagnose/diagnose_config.hpp"
#include "virtual_finishing/diagnose/recordings.hpp"

namespace vf::diagnose {

struct PopulationRequest {
  std::string baseline_experiment;   // machine experiment YAML of the baseline
  std::string setting;               // name, e.g. "RS 11 G 140"
  std::string media;                 // media type for machine.media
  double disc_speed_rpm = 140;       // min^-1
  double run_stiffness_factor = 0;   // f_k of the run (0: the baseline's own)
  unsigned long seed = 1;            // machine.seed of the run (a different seed pours a different fill)
  std::string cache_dir;             // where populations are kept ("" = never cached)
  int engine_threads = 0;            // the engine's threads for the run (0: as dem.yaml says)
  std::vector<std::string> overrides;  // further experiment overrides ("key.path=value"): a flow
                                       //   candidate's machine (flow_overrides); part of the cache key
};

// The file name of a request's population in its cache: the setting, the seed and a fingerprint
// (FNV-1a, the same on every machine) of the baseline's values (the experiment and the files it
// names, read as YAML, so comments do not count), the bytes of its meshes, the media, speed, f_k
// of the run and the overrides.
std::string population_cache_name(const PopulationRequest& r);

// Runs (or reads from the cache) the population of one setting. The stiffness of every contact
// is stored as the run had it, with stiffness_rescale = f_k baseline / f_k run.
// `log` may be called from several threads at once by dem_populations.
ContactPopulation dem_population(const PopulationRequest& r, const std::function<void(const std::string&)>& log);

// The populations of several requests, in their order. Runs that are not cached go `parallel` at a
// time (0: one per core), each on cores / parallel engine threads (one at a time: the threads
// dem.yaml gives). A small bed keeps two cores no busier than one (measured: the reduced machine's
// run took 15.4 s on one thread and 16.5 s on two), so runs side by side finish sooner, and
// their results do not depend on the thread count. Requests with the same seed share a settled
// fill: they run one after another, in their order, so that the first pours it and the others
// read it, as when every run goes one at a time.
std::vector<ContactPopulation> dem_populations(const std::vector<PopulationRequest>& requests, int parallel,
                                               const std::function<void(const std::string&)>& log);

// `runs` DEM runs of each setting of the baseline in `c` (machine seeds first_seed, first_seed + 1,
// ...), by setting in the order given, `c.population_parallel` at a time; `overrides` change the
// machine (PopulationRequest::overrides).
std::vector<std::vector<ContactPopulation>> setting_runs(const DiagnoseConfig& c,
                                                         const std::vector<RecordedSetting>& settings,
                                                         unsigned long first_seed, int runs,
                                                         const std::function<void(const std::string&)>& log,
                                                         const std::vector<std::string>& overrides = {});

}  // namespace vf::diagnose
