// How much a fit's values owe to the DEM realisation. The uncertainty from the chi^2 curvature
// (ranking.hpp) holds the recordings' noise for the DEM runs the simulation happened to make;
// other runs would have put the contacts elsewhere and moved the fitted values too. This is a
// jackknife over the runs: the fit is repeated with each run left out in turn (the k-th run of
// every setting together), and the values' spread over those fits is scaled up to the spread of
// the fit on all runs: sqrt((R - 1) / R sum_k (theta_k - mean)^2).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/ranking.hpp"

namespace vf::diagnose {

// Sets `dem_error` on each of `fit`'s values (fitted again with the same mechanisms, settings
// and random numbers). Needs at least 3 DEM runs in every setting; with fewer it does nothing.
// Costs R fits of the candidate.
void add_dem_spread(Fit& fit, const ForwardModel& model, const std::vector<Observable>& real,
                    const RankSettings& settings, std::uint64_t seed,
                    const std::function<void(const std::string&)>& log = nullptr);

}  // namespace vf::diagnose
