#include "virtual_finishing/diagnose/diagnose_config.hpp"

#include <cmath>


#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::diagnose {

namespace {

int whole(const dem::YamlReader& r, const std::string& key, int lo, int hi) {
  const double v = r.number(key);
  if (v != std::floor(v) || v < lo || v > hi)
    r.fail(key, "= " + std::to_string(v) + ": must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

double range(const dem::YamlReader& r, const std::string& key, double lo, double hi) {
  const double v = r.number(key);
  if (!(v >= lo && v <= hi)) r.fail(key, "= " + std::to_string(v) + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace

DiagnoseConfig load_diagnose_config(const std::string& path, const std::vector<std::string>& overrides) {
  const dem::YamlReader root = dem::YamlReader::open(path, overrides);
  const dem::YamlReader d = root.child("diagnose");
  d.only_keys({"baseline", "sensor", "predictor", "population", "process_length_min", "replay", "rank", "locate",
               "mechanisms", "generator"});
  DiagnoseConfig c;
  c.file = path;
  c.baseline = dem::resolve_path(path, d.text("baseline"));
  c.sensor_config = dem::resolve_path(path, d.text("sensor"));
  c.predictor_config = dem::resolve_path(path, d.text("predictor"));
  c.process_length_min = range(d, "process_length_min", 1e-3, 1e5);

  const dem::YamlReader pop = d.child("population");
  pop.only_keys({"stiffness_factor", "seed", "runs", "parallel_runs", "cache", "fluid_density"});
  c.run_stiffness_factor = pop.positive("stiffness_factor");
  c.population_seed = whole(pop, "seed", 0, 1 << 30);
  c.population_runs = whole(pop, "runs", 1, 1000);
  c.population_parallel = whole(pop, "parallel_runs", 0, 256);
  c.fluid_density = range(pop, "fluid_density", 1e-3, 5000);
  c.cache_dir = pop.text("cache").empty() ? "" : dem::resolve_path(path, pop.text("cache"));

  const dem::YamlReader rp = d.child("replay");
  rp.only_keys({"window_s", "enduring_factor", "steps_per_impact", "kernel_m", "interval_m", "peak_bands_n",
                "impact_max_s", "follow_up_gap_s", "min_face_contacts", "min_reach_contacts", "trace_band_m"});
  c.forward.window_s = range(rp, "window_s", 0.01, 3600);
  c.forward.replay.enduring_factor = range(rp, "enduring_factor", 1, 1000);
  c.forward.replay.steps_per_impact = whole(rp, "steps_per_impact", 10, 10000);
  c.forward.kernel = range(rp, "kernel_m", 1e-5, 0.01);
  c.forward.trace_band = range(rp, "trace_band_m", 0, 0.1);
  c.forward.analysis.interval = range(rp, "interval_m", 1e-4, 0.02);
  c.forward.analysis.impact_max_duration = range(rp, "impact_max_s", 1e-5, 1);
  c.forward.analysis.follow_up_gap = range(rp, "follow_up_gap_s", 0, 1);
  c.forward.analysis.min_face_contacts = range(rp, "min_face_contacts", 0, 1e6);
  c.forward.analysis.min_reach_contacts = range(rp, "min_reach_contacts", 1, 1e6);
  const std::string bands_rule = "a list of at least two increasing forces > 0 (N)";
  c.forward.analysis.peak_bands = rp.numbers("peak_bands_n", 2, 1000, bands_rule);
  for (std::size_t i = 0; i < c.forward.analysis.peak_bands.size(); ++i)
    if (!(c.forward.analysis.peak_bands[i] > (i ? c.forward.analysis.peak_bands[i - 1] : 0.0)))
      rp.fail("peak_bands_n", "must be " + bands_rule);

  const dem::YamlReader rk = d.child("rank");
  rk.only_keys({"grid_points", "refine_steps", "nuisance_steps", "stiffness_scale", "coefficient_scale", "fit_replicates",
                "uncertainty_replicates", "evidence_bic", "tie_bic", "pair_top", "dem_spread", "flow_values"});
  c.rank.grid_points = whole(rk, "grid_points", 3, 100);
  c.rank.refine_steps = whole(rk, "refine_steps", 0, 100);
  c.rank.nuisance_steps = whole(rk, "nuisance_steps", 3, 100);
  for (const char* key : {"stiffness_scale", "coefficient_scale"}) {
    const std::vector<double> r = rk.numbers(key, 2, 2, "a range [lo, hi] with 0 < lo < 1 < hi");
    const double lo = r[0], hi = r[1];
    if (!(lo > 0 && lo < 1 && hi > 1)) rk.fail(key, "must be a range [lo, hi] with 0 < lo < 1 < hi");
    (std::string(key) == "stiffness_scale" ? c.rank.stiffness_scale_lo : c.rank.coefficient_scale_lo) = lo;
    (std::string(key) == "stiffness_scale" ? c.rank.stiffness_scale_hi : c.rank.coefficient_scale_hi) = hi;
  }
  c.rank.fit_replicates = whole(rk, "fit_replicates", 1, 1000);
  c.rank.uncertainty_replicates = whole(rk, "uncertainty_replicates", 2, 1000);
  c.rank.evidence_bic = range(rk, "evidence_bic", 0, 1e6);
  c.rank.tie_bic = range(rk, "tie_bic", 0, 1e6);
  c.rank.pair_top = whole(rk, "pair_top", 0, 100);
  c.flow_values = whole(rk, "flow_values", 0, 20);
  if (!rk.has("dem_spread")) rk.fail("dem_spread", "is required (true or false)");
  c.dem_spread = rk.flag("dem_spread", true);
  // Replicate r comes from DEM run r mod runs: every run must weigh the same.
  if (c.rank.fit_replicates % c.population_runs != 0)
    rk.fail("fit_replicates", "= " + std::to_string(c.rank.fit_replicates) + ": must be a multiple of population.runs = " +
                                  std::to_string(c.population_runs));
  if (c.rank.uncertainty_replicates % c.population_runs != 0 || c.rank.uncertainty_replicates < 2 * c.population_runs)
    rk.fail("uncertainty_replicates", "= " + std::to_string(c.rank.uncertainty_replicates) +
                                          ": must be a multiple of population.runs = " + std::to_string(c.population_runs) +
                                          ", at least twice it");

  const dem::YamlReader lc = d.child("locate");
  lc.only_keys({"alpha", "simulation_variance_factor", "replication_z"});
  c.alpha = range(lc, "alpha", 1e-9, 0.5);
  c.replication_z = range(lc, "replication_z", 0, 10);
  c.rank.simulation_variance_factor = range(lc, "simulation_variance_factor", 1, 100);

  c.mechanisms = mechanism_library(d.child("mechanisms"));

  const dem::YamlReader g = d.child("generator");
  g.only_keys({"ra_noise", "ra_resolution_um", "roughness_repetitions", "roughness_step_m", "population_seed", "population_runs",
               "conceal_tolerance"});
  c.generator.ra_noise = range(g, "ra_noise", 0, 0.5);
  c.generator.ra_resolution_um = range(g, "ra_resolution_um", 0, 10);
  c.generator.roughness_repetitions = whole(g, "roughness_repetitions", 2, 1000);
  c.generator.roughness_step = range(g, "roughness_step_m", 1e-4, 0.01);
  c.generator.population_seed = whole(g, "population_seed", 0, 1 << 30);
  c.generator.population_runs = whole(g, "population_runs", 1, 1000);
  c.generator.conceal_tolerance = range(g, "conceal_tolerance", 1e-6, 0.5);
  // The tool's seeds: its runs, and as many sets again per flow value (the baseline's other realisations).
  const unsigned long tool_end = c.population_seed + c.population_runs * (1 + c.flow_values);
  const unsigned long truth_end = c.generator.population_seed + c.generator.population_runs;
  if (c.generator.population_seed < tool_end && c.population_seed < truth_end)
    g.fail("population_seed", "its seeds (population_seed .. + population_runs - 1) must not overlap the tool's "
                               "(population.seed .. + runs x (1 + rank.flow_values) - 1): the truth's DEM runs are not the tool's");
  return c;
}

}  // namespace vf::diagnose
