#include "virtual_finishing/diagnose/flow_models.hpp"

#include <algorithm>
#include <iomanip>
#include <set>
#include <sstream>
#include <utility>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/diagnose/comparison.hpp"

namespace vf::diagnose {

FlowModels::FlowModels(const ForwardModel& baseline, Maker make, Realiser realise, int grid_values)
    : baseline_(baseline), make_(std::move(make)), realise_(std::move(realise)), grid_values_(grid_values) {}

const std::vector<std::unique_ptr<ForwardModel>>& FlowModels::other_baselines() {
  while (static_cast<int>(other_baselines_.size()) < grid_values_)
    other_baselines_.push_back(adopt(realise_(static_cast<int>(other_baselines_.size()) + 1)));
  return other_baselines_;
}

std::unique_ptr<ForwardModel> FlowModels::adopt(std::unique_ptr<ForwardModel> model) {
  model->share_noise(baseline_);
  ++dem_sets_;
  return model;
}

const Mechanism* FlowModels::active(const std::vector<const Mechanism*>& flow, const ModelParameters& p) const {
  for (const Mechanism* m : flow)
    if (p.*(m->parameters.front().field) != 0) return m;
  return nullptr;
}

void FlowModels::add_value(const Mechanism& m, double value) {
  if (value == 0) return;  // the baseline's machine
  auto& by_value = models_[m.name];
  if (by_value.count(value)) return;
  by_value[value] = adopt(make_(m, value));
}

void FlowModels::make_grid(const Mechanism& m) {
  const MechanismParameter& q = m.parameters.front();
  for (int k = 1; k <= grid_values_; ++k) add_value(m, q.lo + (q.hi - q.lo) * k / grid_values_);
}

std::vector<std::string> FlowModels::unreported_lost_bodies_findings() {
  std::vector<std::string> found;
  auto add = [&](const ForwardModel& model, const std::string& machine) {
    if (!reported_.insert(&model).second) return;
    for (std::string& f : vf::diagnose::lost_bodies_findings(model, machine)) found.push_back(std::move(f));
  };
  for (const auto& [name, by_value] : models_)
    for (const auto& [value, model] : by_value) {
      std::ostringstream machine;
      machine << name << " = " << std::setprecision(4) << value << ", a flow candidate's DEM runs";
      add(*model, machine.str());
    }
  for (std::size_t k = 0; k < other_baselines_.size(); ++k)
    add(*other_baselines_[k], "the baseline on its other DEM seeds, set " + std::to_string(k + 1));
  return found;
}

std::vector<double> FlowModels::values(const Mechanism& m) const {
  std::vector<double> v{0.0};
  if (const auto it = models_.find(m.name); it != models_.end())
    for (const auto& [value, model] : it->second) v.push_back(value);
  return v;
}

std::vector<Observable> FlowModels::observe(const Mechanism& m, const ModelParameters& p, int replicates, bool force,
                                            bool roughness, std::uint64_t seed, bool keep_noise) {
  if (grid_values_ < 1) throw dem::ConfigError("rank.flow_values is 0: the flow candidate " + m.name + " cannot be evaluated");
  if (!models_.count(m.name)) make_grid(m);
  const double x = p.*(m.parameters.front().field);
  const std::vector<double> v = values(m);
  // The bracket [v[i], v[i + 1]] holding x (clamped to the values there are).
  std::size_t i = 0;
  while (i + 2 < v.size() && x > v[i + 1]) ++i;
  const double w = std::clamp((x - v[i]) / (v[i + 1] - v[i]), 0.0, 1.0);
  auto model_at = [&](std::size_t k) -> const ForwardModel& { return k == 0 ? baseline_ : *models_[m.name][v[k]]; };
  // The replay's mechanisms are p's; the flow parameter itself only chose the machines.
  std::vector<Observable> out;
  if (w < 1) out = model_at(i).observe(p, replicates, force, roughness, seed, keep_noise);
  if (w == 1) out = model_at(i + 1).observe(p, replicates, force, roughness, seed, keep_noise);
  std::set<std::string> have;
  for (const Observable& o : out) have.insert(o.key());
  // Appends the observables of `more` that `out` lacks.
  auto add_missing = [&](const std::vector<Observable>& more) {
    for (const Observable& o : more)
      if (have.insert(o.key()).second) out.push_back(o);
  };
  if (w > 0 && w < 1) {
    const std::vector<Observable> b = model_at(i + 1).observe(p, replicates, force, roughness, seed, keep_noise);
    const auto by = by_key(b);
    for (Observable& o : out)
      if (const auto it = by.find(o.key()); it != by.end()) {
        o.value = (1 - w) * o.value + w * it->second->value;
        o.se = (1 - w) * o.se + w * it->second->se;
        o.dof = std::min(o.dof, it->second->dof);
        o.spread = (1 - w) * o.spread + w * it->second->spread;
      }
    add_missing(b);
  }
  // Which observables the baseline compares does not depend on p: learnt once per part.
  std::vector<std::string>& keys = baseline_keys_[(force ? 2 : 0) + (roughness ? 1 : 0)];
  if (keys.empty())
    for (const Observable& o : baseline_.observe(p, 1, force, roughness, seed)) keys.push_back(o.key());
  if (!std::all_of(keys.begin(), keys.end(), [&](const std::string& k) { return have.count(k) > 0; }))
    add_missing(baseline_.observe(p, replicates, force, roughness, seed, keep_noise));
  return out;
}

}  // namespace vf::diagnose
