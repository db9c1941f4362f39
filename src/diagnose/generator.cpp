#include "virtual_finishing/diagnose/generator.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "virtual_finishing/dem/random.hpp"
#include "virtual_finishing/diagnose/comparison.hpp"
#include "virtual_finishing/diagnose/ranking.hpp"
#include "virtual_finishing/sensor/sd_log.hpp"

namespace vf::diagnose {

namespace {

// Evaluations per ordinary parameter in the signal's refit. To the optimum, however far: the tool
// starts near it (the recordings are concealed), this fit may not (an unconcealed truth's f_k or
// coefficient can be far from the baseline's; six steps of the parabolic search stopped short).
constexpr int kSignalFitSteps = 24;

double headline(const std::vector<Observable>& obs, const std::string& name) {
  double sum = 0;
  int n = 0;
  for (const Observable& o : obs)
    if (o.name == name) sum += o.value, ++n;
  return n ? sum / n : 0.0;
}

// Solves f(x) = target for an increasing f on [lo, hi] by bisection (x in log space if `log`).
double solve(const std::function<double(double)>& f, double target, double lo, double hi, bool log, double tol) {
  double a = log ? std::log(lo) : lo, b = log ? std::log(hi) : hi;
  for (int i = 0; i < 40 && b - a > 1e-6; ++i) {
    const double m = 0.5 * (a + b);
    const double v = f(log ? std::exp(m) : m);
    if (std::abs(v - target) <= tol * std::abs(target)) return log ? std::exp(m) : m;
    (v < target ? a : b) = m;
  }
  return log ? std::exp(0.5 * (a + b)) : 0.5 * (a + b);
}

}  // namespace

std::vector<SettingPlan> generator_plans(const std::vector<RecordedSetting>& settings, const DiagnoseConfig& config,
                                         const sensor::SensorConfig& sensor, double face_width) {
  std::vector<SettingPlan> plans;
  for (const RecordedSetting& s : settings) {
    SettingPlan p;
    p.name = s.name;
    p.process_length_h = config.process_length_min / 60.0;
    for (int k = 0; k < sensor.repetitions; ++k) p.process_times_h.push_back((k + 0.5) * p.process_length_h / sensor.repetitions);
    const int n = static_cast<int>(std::lround(face_width / config.generator.roughness_step));
    for (int i = 0; i <= n; ++i) p.x_w.push_back(i * face_width / n);
    plans.push_back(p);
  }
  return plans;
}

GeneratedTruth generate_recordings(const ForwardModel& model, const DiagnoseConfig& config,
                                   const std::vector<RecordedSetting>& settings, const TruthSpec& truth,
                                   const sensor::SensorConfig& sensor, const std::string& dir, std::uint64_t seed,
                                   const ForwardModel* baseline_machine) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  GeneratedTruth g;
  g.params = model.baseline();
  bool force = false, roughness = false;
  for (const auto& [name, value] : truth.mechanisms) {
    const Mechanism& m = find_mechanism(config.mechanisms, name);
    g.params.*(m.parameters.front().field) = value;
    force = force || m.changes_forces;
    roughness = roughness || m.changes_roughness;
  }
  const int reps = config.rank.uncertainty_replicates;
  const ForwardModel& baseline = baseline_machine ? *baseline_machine : model;
  const auto base = baseline.observe(baseline.baseline(), reps, true, true, seed + 11);
  g.headline_force_baseline = headline(base, "peak_force_mean");
  g.headline_dra_baseline = headline(base, "dra");
  const double tol = config.generator.conceal_tolerance;
  if (force)
    g.params.stiffness_scale = solve(
        [&](double k) {
          ModelParameters q = g.params;
          q.stiffness_scale = k;
          return headline(model.observe(q, reps, true, false, seed + 11), "peak_force_mean");
        },
        g.headline_force_baseline, config.rank.stiffness_scale_lo, config.rank.stiffness_scale_hi, true, tol);
  if (roughness)
    g.params.coefficient_scale = solve(
        [&](double c) {
          ModelParameters q = g.params;
          q.coefficient_scale = c;
          return headline(model.observe(q, reps, false, true, seed + 11), "dra");
        },
        g.headline_dra_baseline, config.rank.coefficient_scale_lo, config.rank.coefficient_scale_hi, false, tol);
  const auto concealed = model.observe(g.params, reps, true, true, seed + 11);
  g.headline_force = headline(concealed, "peak_force_mean");
  g.headline_dra = headline(concealed, "dra");
  // A few per cent of slack over the bisection's tolerance: the check uses other replicates' noise.
  auto matched = [&](double a, double b) { return std::abs(a - b) <= 4 * tol * std::abs(b); };
  g.concealed = matched(g.headline_force, g.headline_force_baseline) && matched(g.headline_dra, g.headline_dra_baseline);

  Recordings rec;
  rec.index = (fs::path(dir) / "recordings.yaml").string();
  rec.process_length_min = config.process_length_min;
  rec.roughness_csv = "roughness.csv";
  std::vector<RoughnessRow> rows;
  dem::Random noise(seed * 7919 + 3);
  for (std::size_t s = 0; s < settings.size(); ++s) {
    RecordedSetting rs = settings[s];
    rs.force_logs.clear();
    const SettingPlan& plan = model.plans()[s];
    for (std::size_t k = 0; k < plan.process_times_h.size(); ++k) {
      std::string file = rs.name + "_" + std::to_string(k + 1) + ".vflog";
      for (char& c : file)
        if (c == ' ' || c == '/') c = '_';
      const auto counts = model.window_counts(static_cast<int>(s), 0, g.params, sensor.measurement_duration_s,
                                              plan.process_times_h[k], seed * 1000 + s * 100 + k, 0);
      sensor::SdLogWriter log((fs::path(dir) / file).string(),
                              {sensor.sample_rate_hz, sensor.range_n, sensor.adc_bits, 0.0, "generated", "hidden truth"});
      log.append(counts.data(), counts.size());
      log.close();
      rs.force_logs.push_back({file, plan.process_times_h[k] * 60.0});
    }
    rec.settings.push_back(rs);
    // Each repetition is another workpiece after the whole process: the process's I_c (all the
    // truth's DEM runs together), read with the instrument's scatter.
    const auto dra = model.expected_profile(static_cast<int>(s), g.params);
    for (int r = 1; r <= config.generator.roughness_repetitions; ++r) {
      for (std::size_t i = 0; i < plan.x_w.size(); ++i) {
        const double res = config.generator.ra_resolution_um;
        const double ra0 = std::max(res, model.predictor().ra0_um * (1 + config.generator.ra_noise * noise.normal()));
        // Relative scatter and the stylus' resolution, which is also the least it reads (a polished
        // spot does not read 0).
        const double ra1 = std::max(res, ra0 * (1 - dra[i] / 100.0) * (1 + config.generator.ra_noise * noise.normal()) +
                                             res * noise.normal());
        rows.push_back({rs.name, plan.x_w[i] * 1e3, ra0, std::max(0.0, ra1), r});
      }
    }
  }
  write_roughness_csv((fs::path(dir) / rec.roughness_csv).string(), rows);
  write_recordings(rec);

  // The signal: the truth's expected observables, each with the recordings' uncertainty, against
  // the baseline's machine with f_k and the roughness coefficient refitted to them, as the tool
  // refits them; against the baseline as it stands, the concealment's own retuning would count
  // as signal (f_k 10 % up for a wear that lowers the forces by 1 % shortens every impact).
  // No simulation noise: no variance for it, and the same replicates and instrument noise as the
  // truth's expectation (the seed of `concealed`).
  const auto expected_truth = by_key(concealed);
  std::vector<Observable> expected;
  for (const SettingData& d : load_recordings(read_recordings(rec.index), sensor))
    for (const Observable& real : observables(d, model.settings().analysis)) {
      const auto t = expected_truth.find(real.key());
      if (t == expected_truth.end() || !(real.se > 0)) continue;
      expected.push_back(*t->second);
      expected.back().se = real.se;
    }
  RankSettings exact = config.rank;
  exact.fit_replicates = reps;
  exact.simulation_variance_factor = 0.0;
  exact.nuisance_steps = std::max(exact.nuisance_steps, kSignalFitSteps);
  g.signal_chi2 = Diagnoser(baseline, expected, exact, seed + 11).fit_baseline().chi2;
  // The simulation's variance from the truth's DEM runs stands for the tool's from its own: the
  // same machine, as many replicates (a roughness profile from a few face contacts per run is
  // uncertain by far more than the recordings' scatter, and hides what that scatter would not).
  // The truth's runs are one merged population, so this variance is the smaller: an upper bound.
  RankSettings tool_view = exact;
  tool_view.simulation_variance_factor = config.rank.simulation_variance_factor;
  g.tool_signal_chi2 = Diagnoser(baseline, expected, tool_view, seed + 11).fit_baseline().chi2;
  return g;
}

}  // namespace vf::diagnose
