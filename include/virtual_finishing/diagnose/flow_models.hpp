// Candidates that act on the bulk flow (ActsIn::Flow: rolling resistance of the media, drag of the
// process fluid) cannot be replayed from the baseline's contacts: every value of their parameter
// is another machine, with DEM runs of its own. FlowModels makes the forward model at a value
// when it is first needed (the DEM runs are cached like the baseline's) and keeps it.
//
// The search sees a surrogate: the observables at a value are interpolated linearly between the
// two nearest values that have a model (the baseline's 0 and `grid_values` evenly over the
// range, made when the candidate is first evaluated). Between two independent DEM realisations
// the interpolation averages their noise, so a surrogate fit can look better than any one
// simulation would: the value a winning candidate is fitted at gets DEM runs of its own and the
// candidate is scored again there (Diagnoser::confirm), so the fit ends on the simulation itself.
//
// A candidate that is another machine is also another realisation of the DEM, and on a short run
// the realisation is the largest uncertainty: having looked at several (its grid), a flow candidate
// can fit better than the baseline by chance alone. So the baseline's machine is run on as many
// other sets of DEM seeds as the grid has values, and a flow candidate must beat the best of the
// baseline's realisations by the evidence level plus how much they differ among themselves
// (survives_confirmation).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/mechanisms.hpp"

namespace vf::diagnose {

class FlowModels {
 public:
  // `make(m, value)`: the forward model of the baseline's machine with `m` at `value` (DEM runs).
  using Maker = std::function<std::unique_ptr<ForwardModel>(const Mechanism& m, double value)>;
  // `realise(k)`: the baseline's machine on its k-th other set of DEM seeds (k = 1, 2, ...).
  using Realiser = std::function<std::unique_ptr<ForwardModel>(int k)>;
  FlowModels(const ForwardModel& baseline, Maker make, Realiser realise, int grid_values);

  // The flow mechanism of the library whose parameter p sets away from 0, or nullptr. (At most
  // one: two flow candidates together would need DEM runs on a grid of both.)
  const Mechanism* active(const std::vector<const Mechanism*>& flow, const ModelParameters& p) const;

  // Observables at p, interpolated in p's value of `m` between the nearest values with a model.
  // An observable that neither of those two compares is taken from the baseline's machine, so that
  // a candidate is never scored on fewer observables than the baseline.
  std::vector<Observable> observe(const Mechanism& m, const ModelParameters& p, int replicates, bool force,
                                  bool roughness, std::uint64_t seed, bool keep_noise);

  // Gives `value` a model of its own (DEM runs), for confirm.
  void add_value(const Mechanism& m, double value);
  // The baseline's machine on other DEM seeds: grid_values of them, made when first asked for.
  const std::vector<std::unique_ptr<ForwardModel>>& other_baselines();
  // The values of `m` with a model, in increasing order (0 first).
  std::vector<double> values(const Mechanism& m) const;
  int dem_sets() const { return dem_sets_; }  // models made (each: population.runs DEM runs per setting)
  // For the report: lost_bodies_findings of every model made here and not yet reported by an
  // earlier call, each naming its machine: the candidates' values first (by mechanism and value),
  // then the baseline's other sets of seeds.
  std::vector<std::string> unreported_lost_bodies_findings();

 private:
  void make_grid(const Mechanism& m);
  // A model of another DEM set: it replays the same windows with the same noise as the baseline.
  std::unique_ptr<ForwardModel> adopt(std::unique_ptr<ForwardModel> model);
  const ForwardModel& baseline_;
  Maker make_;
  Realiser realise_;
  int grid_values_;
  std::vector<std::unique_ptr<ForwardModel>> other_baselines_;
  std::set<const ForwardModel*> reported_;  // whose lost bodies a report already holds
  int dem_sets_ = 0;
  std::map<std::string, std::map<double, std::unique_ptr<ForwardModel>>> models_;  // by mechanism and value (not 0)
  std::map<int, std::vector<std::string>> baseline_keys_;  // by the parts observed: what the baseline compares
};

}  // namespace vf::diagnose
