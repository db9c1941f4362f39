// What both diagnosis tools do first: the DEM populations of the settings, the forward model.
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include "virtual_finishing/dem/simulation.hpp"
#include "virtual_finishing/diagnose/dem_population.hpp"
#include "virtual_finishing/diagnose/diagnose_config.hpp"
#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/recordings.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::tools {

// `runs` DEM runs per setting with machine seeds first_seed, first_seed + 1, ..., telling which
// run starts, which population comes from the cache, and which media a run lost over the bowl's
// wall (the engine's other lines are left out); `overrides` change the machine (a flow
// mechanism's, diagnose::flow_overrides).
inline std::vector<diagnose::SettingRuns> runs_of(const diagnose::DiagnoseConfig& c,
                                                 const std::vector<diagnose::RecordedSetting>& settings,
                                                 unsigned long first_seed, int runs,
                                                 const std::vector<std::string>& overrides = {}) {
  return diagnose::setting_runs(
      c, settings, first_seed, runs,
      [](const std::string& line) {
        if (line.rfind("DEM run", 0) == 0 || line.rfind("population", 0) == 0 ||
            line.find(dem::Simulation::kLeftTheMachine) != std::string::npos)
          std::cerr << line << '\n';
      },
      overrides);
}

}  // namespace vf::tools
