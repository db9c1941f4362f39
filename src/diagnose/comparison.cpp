#include "virtual_finishing/diagnose/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "virtual_finishing/diagnose/student_t.hpp"

namespace vf::diagnose {

std::map<std::string, const Observable*> by_key(const std::vector<Observable>& obs) {
  std::map<std::string, const Observable*> m;
  for (const Observable& o : obs) m[o.key()] = &o;
  return m;
}

SimulationVariance simulation_variance(const std::vector<Observable>& sim, double factor) {
  // Pooled by what the observable is, whatever the setting (and for a profile, whatever the
  // interval): a variance from a few DEM runs has as many degrees of freedom as runs less one, and a
  // profile interval where by chance no run had a contact would otherwise count as certain. Where
  // no medium reaches the face, none machines it in any run: those intervals are certain, a pool
  // of their own. A profile interval whose own runs spread more than the pool keeps its own: next
  // to the edge of the media's reach a few contacts decide the dRa, and there seven sets of four
  // runs spread by 16 points where the pool said 6 (docs/diagnosis_history.md, forty-fourth session).
  // The pool's degrees of freedom are the sum of its members': for a profile's intervals, which share
  // their runs and overlap through the kernel, an upper bound.
  struct Pool {
    double sum = 0, dof = 0;
    int n = 0;
  };
  std::map<std::string, Pool> pooled;
  auto kind = [](const Observable& o) {
    if (o.part == "roughness") return o.name + (o.beyond_reach ? " beyond reach" : "");
    return o.key().substr(o.setting.size());
  };
  for (const Observable& o : sim) {
    Pool& p = pooled[kind(o)];
    p.sum += o.se * o.se;
    p.dof += o.dof;
    p.n += 1;
  }
  SimulationVariance v;
  for (const Observable& o : sim) {
    const Pool& p = pooled[kind(o)];
    const bool own = o.part == "roughness" && !o.beyond_reach && o.se * o.se > p.sum / p.n;
    v[o.key()] = own ? EstimatedVariance{factor * o.se * o.se, o.dof} : EstimatedVariance{factor * p.sum / p.n, p.dof};
  }
  return v;
}

namespace {

// z of the difference and the degrees of freedom of its variance.
std::pair<double, double> z_of(const Observable& real, const Observable& sim, const SimulationVariance& variance) {
  const auto v = variance.find(real.key());
  const EstimatedVariance simulated = v == variance.end() ? EstimatedVariance{sim.se * sim.se, sim.dof} : v->second;
  // A resolution floor of 0.1 % of the values: a capped dRa of 100 % on both sides, or an
  // observable without scatter, is not an infinitely certain one.
  const double floor = 1e-3 * std::max(std::abs(real.value), std::abs(sim.value));
  const double recorded = real.se * real.se;
  const double var = recorded + simulated.variance + floor * floor;
  const double dof = welch_dof(recorded, real.dof, simulated.variance, simulated.dof, floor * floor);
  if (!(var > 0)) return {real.value == sim.value ? 0.0 : INFINITY, dof};
  return {(real.value - sim.value) / std::sqrt(var), dof};
}

}  // namespace

double chi_square(const std::vector<Observable>& real, const std::vector<Observable>& sim,
                  const SimulationVariance& variance, const std::string& part) {
  const auto s = by_key(sim);
  double chi2 = 0;
  for (const Observable& r : real) {
    if (!part.empty() && r.part != part) continue;
    const auto it = s.find(r.key());
    if (it == s.end()) continue;
    const double z = z_of(r, *it->second, variance).first;
    chi2 += std::isfinite(z) ? z * z : 1e6;
  }
  return chi2;
}

Comparison compare(const std::vector<Observable>& real, const std::vector<Observable>& sim,
                   const SimulationVariance& variance, double alpha) {
  Comparison c;
  const auto s = by_key(sim);
  for (const Observable& r : real) {
    const auto it = s.find(r.key());
    if (it == s.end()) continue;
    Difference d{r, *it->second};
    std::tie(d.z, d.dof) = z_of(r, d.sim, variance);
    d.p = two_sided_p(d.z, d.dof);
    d.effect_size = r.spread > 0 ? (r.value - d.sim.value) / r.spread : 0.0;
    c.chi2 += std::isfinite(d.z) ? d.z * d.z : 1e6;
    c.differences.push_back(d);
  }
  // Holm: the i-th smallest p (0-based) is multiplied by (m - i), made monotone.
  std::vector<std::size_t> order(c.differences.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.differences[a].p < c.differences[b].p; });
  double running = 0;
  const std::size_t m = order.size();
  for (std::size_t i = 0; i < m; ++i) {
    Difference& d = c.differences[order[i]];
    running = std::max(running, std::min(1.0, (m - i) * d.p));
    d.p_adjusted = running;
    d.significant = d.p_adjusted < alpha;
    c.significant += d.significant ? 1 : 0;
  }
  return c;
}

}  // namespace vf::diagnose
