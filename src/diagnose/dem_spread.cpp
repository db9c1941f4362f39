#include "virtual_finishing/diagnose/dem_spread.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace vf::diagnose {

void add_dem_spread(Fit& fit, const ForwardModel& model, const std::vector<Observable>& real,
                    const RankSettings& settings, std::uint64_t seed, const std::function<void(const std::string&)>& log) {
  std::size_t runs = SIZE_MAX;
  for (const SettingRuns& r : model.runs()) runs = std::min(runs, r.size());
  if (runs < 3 || runs == SIZE_MAX) return;
  // A flow candidate's values would need its DEM runs at every value refitted without each run.
  for (const Mechanism* m : fit.mechanisms)
    if (m->acts_in == ActsIn::Flow) {
      if (log) log("DEM spread of " + fit.label + ": not estimated (a flow candidate)");
      return;
    }
  const int kept = static_cast<int>(runs) - 1;
  // The same number of replicates per DEM run as the fit on all runs.
  RankSettings fewer = settings;
  fewer.fit_replicates = std::max(kept, settings.fit_replicates * kept / static_cast<int>(runs));
  fewer.uncertainty_replicates = std::max(2 * kept, settings.uncertainty_replicates * kept / static_cast<int>(runs));
  std::map<std::string, std::vector<double>> values;
  for (std::size_t k = 0; k < runs; ++k) {
    std::vector<SettingRuns> without = model.runs();
    for (SettingRuns& r : without) r.erase(r.begin() + static_cast<long>(k));
    ForwardModel m(std::move(without), model.plans(), model.sensor(), model.predictor(), model.settings());
    m.share_noise(model);  // its windows' instrument seeds are the full model's: noise drawn once
    Diagnoser d(m, real, fewer, seed);
    const Fit f = fit.mechanisms.empty() ? d.fit_baseline() : d.fit(fit.mechanisms);
    for (const FittedValue& v : f.values) values[v.name].push_back(v.value);
    if (log) log("DEM spread of " + fit.label + ": fitted again without DEM run " + std::to_string(k + 1) + " of " +
                 std::to_string(runs));
  }
  for (FittedValue& v : fit.values) {
    const std::vector<double>& x = values[v.name];
    // Leaving a run out can change which dRa intervals are compared, and with them whether an
    // ordinary parameter is fitted at all: no spread then.
    if (x.size() != runs) continue;
    double mean = 0;
    for (double t : x) mean += t / runs;
    double sum = 0;
    for (double t : x) sum += (t - mean) * (t - mean);
    v.dem_error = std::sqrt(sum * (runs - 1) / runs);
  }
}

}  // namespace vf::diagnose
