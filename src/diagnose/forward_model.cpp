#include "virtual_finishing/diagnose/forward_model.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <utility>

namespace vf::diagnose {

namespace {

// Independent streams for every (setting, replicate, window, use) from one seed.
std::uint64_t mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + a * 0xBF58476D1CE4E5B9ull + b * 0x94D049BB133111EBull + c;
  x ^= x >> 31;
  x *= 0xD6E8FEB86659FD93ull;
  x ^= x >> 32;
  return x | 1;  // never 0: 0 means "no resampling" to replay_load
}

// The face contacts within the central strip of width `band` along y: the stylus traces the
// middle of the face. At the face's ends (variant B: where the channel opens) media from outside
// touch its edge at every x_w, which a trace across the middle never sees.
void keep_trace_band(ContactPopulation& p, double band) {
  const double mid = 0.5 * p.face_width;
  std::vector<FaceContact> kept;
  for (const FaceContact& c : p.face)
    if (std::abs(c.y_w - mid) <= 0.5 * band) kept.push_back(c);
  p.face.swap(kept);
  p.face_length = band;
}

// f(i) for i in [0, n), side by side on the OpenMP threads; the first exception thrown (one may
// not leave a parallel loop) is rethrown after.
template <typename F>
void parallel_for(std::size_t n, const F& f) {
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t i = 0; i < n; ++i) try {
    f(i);
  } catch (...) {
#pragma omp critical(vf_forward_failure)
    if (!failure) failure = std::current_exception();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

double median_approach_speed(const std::vector<SettingRuns>& runs) {
  std::vector<double> v;
  for (const auto& setting : runs)
    for (const auto& p : setting)
      for (const auto& c : p.sensor)
        if (c.approach_speed > 0) v.push_back(c.approach_speed);
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

ForwardModel::ForwardModel(std::vector<SettingRuns> runs, std::vector<SettingPlan> plans, sensor::SensorConfig sensor,
                           predict::PredictorConfig predictor, ForwardSettings settings)
    : runs_(std::move(runs)), plans_(std::move(plans)), sensor_(std::move(sensor)), predictor_(std::move(predictor)),
      settings_(settings), noise_(std::make_shared<NoiseTapes>(sensor_)) {
  if (runs_.size() != plans_.size()) throw std::invalid_argument("ForwardModel: one set of DEM runs per setting");
  for (const SettingRuns& r : runs_)
    if (r.empty()) throw std::invalid_argument("ForwardModel: a setting without a DEM run");
  if (settings_.trace_band > 0)
    for (SettingRuns& r : runs_)
      for (ContactPopulation& p : r) keep_trace_band(p, settings_.trace_band);
  for (const SettingRuns& r : runs_) pooled_.push_back(merge_runs(r));
  for (std::size_t s = 0; s < plans_.size(); ++s) {
    const std::vector<FaceContact>& face = pooled_[s].face;
    // The workpieces are symmetric across the face (variant B's adapters stand at both ends of
    // x_w): the media reach as near to one end as to the other, so the span is the nearer approach
    // mirrored. A few contacts that all landed mid-face would otherwise leave both ends unreached.
    std::pair<double, double> reach{NAN, NAN};
    if (!face.empty() && face.size() >= settings_.analysis.min_reach_contacts) {
      const auto [lo, hi] = std::minmax_element(face.begin(), face.end(),
                                                [](const FaceContact& a, const FaceContact& b) { return a.x_w < b.x_w; });
      const double nearest = std::min(lo->x_w, pooled_[s].face_width - hi->x_w);
      reach = {nearest, pooled_[s].face_width - nearest};
    }
    reach_.push_back(reach);
    contacts_near_.emplace_back();
    for (double x : plans_[s].x_w)
      contacts_near_.back().push_back(static_cast<double>(
          std::count_if(face.begin(), face.end(), [&](const FaceContact& c) { return std::abs(c.x_w - x) < settings_.kernel; })));
  }
  if (!(settings_.replay.reference_speed > 0)) settings_.replay.reference_speed = median_approach_speed(runs_);
}

std::vector<double> ForwardModel::unreached(int setting) const {
  const auto [lo, hi] = reach_[setting];  // NaN (reach unknown): every comparison is false
  std::vector<double> out;
  for (std::size_t i = 0; i < plans_[setting].x_w.size(); ++i) {
    const double x = plans_[setting].x_w[i];
    out.push_back(contacts_near_[setting][i] == 0 && (x < lo || x > hi) ? 1.0 : 0.0);
  }
  return out;
}

ModelParameters ForwardModel::baseline() const {
  ModelParameters p;
  p.ringing_damping = sensor_.oscillation_damping_ratio;
  return p;
}

std::vector<std::uint16_t> ForwardModel::window_counts(int setting, int run, const ModelParameters& p, double duration,
                                                       double process_time_h, std::uint64_t seed,
                                                       std::uint64_t pool_seed, bool keep_noise) const {
  std::vector<double> load = replay_load(runs_[setting][run % runs_[setting].size()], p, settings_.replay, {duration, process_time_h},
                                         sensor_.sample_rate_hz, mix(seed, 1, 0, 0), pool_seed);
  const std::uint64_t noise_seed = mix(seed, 2, 0, 0);
  const auto t = noise_->get(noise_seed, load.size(), keep_noise);
  return instrument_counts(std::move(load), sensor_, p, noise_seed, t.get());
}

void ForwardModel::share_noise(const ForwardModel& other) {
  if (!other.noise_->fits(sensor_)) throw std::invalid_argument("ForwardModel::share_noise: the instruments' noise differs");
  noise_ = other.noise_;
}

std::vector<double> ForwardModel::profile(int setting, int run, const ModelParameters& p, std::uint64_t pool_seed) const {
  const SettingPlan& plan = plans_[setting];
  return dra_profile(runs_[setting][run % runs_[setting].size()], p, predictor_, plan.x_w, settings_.kernel, plan.process_length_h, pool_seed);
}

std::vector<double> ForwardModel::expected_profile(int setting, const ModelParameters& p) const {
  const SettingPlan& plan = plans_[setting];
  return dra_profile(pooled_[setting], p, predictor_, plan.x_w, settings_.kernel, plan.process_length_h, 0);
}

std::vector<SettingData> ForwardModel::simulate(const ModelParameters& p, int replicates, bool force, bool roughness,
                                                std::uint64_t seed, bool keep_noise) const {
  std::vector<SettingData> out(plans_.size());
  struct Task {
    int setting, replicate, window;
  };
  std::vector<Task> tasks;
  for (std::size_t s = 0; s < plans_.size(); ++s) {
    out[s].setting = plans_[s].name;
    out[s].dem_runs = static_cast<int>(runs_[s].size());
    if (!force) continue;
    for (int r = 0; r < replicates; ++r)
      for (std::size_t w = 0; w < plans_[s].process_times_h.size(); ++w)
        tasks.push_back({static_cast<int>(s), r, static_cast<int>(w)});
  }
  std::vector<ForceWindow> windows(tasks.size());
  parallel_for(tasks.size(), [&](std::size_t i) {
    const Task& t = tasks[i];
    const double tp = plans_[t.setting].process_times_h[t.window];
    const std::uint64_t window_seed = mix(seed, t.setting, t.replicate, t.window);
    const auto counts = window_counts(t.setting, t.replicate, p, settings_.window_s, tp, window_seed, mix(seed, t.setting, t.replicate, 7777), keep_noise);
    windows[i] = {tp, settings_.window_s, t.replicate, detect_events(counts, sensor_, 0.0)};
  });
  for (std::size_t i = 0; i < tasks.size(); ++i) out[tasks[i].setting].windows.push_back(std::move(windows[i]));
  if (roughness)
    for (std::size_t s = 0; s < plans_.size(); ++s) {
      if (plans_[s].x_w.empty()) continue;
      out[s].profile.x_w = plans_[s].x_w;
      out[s].profile.replicates = true;
      out[s].profile.expected = expected_profile(static_cast<int>(s), p);
      out[s].profile.contacts_near = contacts_near_[s];
      out[s].profile.unreached = unreached(static_cast<int>(s));
      for (int r = 0; r < replicates; ++r) out[s].profile.dra.push_back(profile(static_cast<int>(s), r, p, mix(seed, s, r, 7777)));
    }
  return out;
}

std::vector<Observable> ForwardModel::observe(const ModelParameters& p, int replicates, bool force, bool roughness,
                                              std::uint64_t seed, bool keep_noise) const {
  const std::vector<SettingData> data = simulate(p, replicates, force, roughness, seed, keep_noise);
  // The settings' analyses side by side: one after the other, the other thread waited for them.
  std::vector<std::vector<Observable>> per_setting(data.size());
  parallel_for(data.size(), [&](std::size_t s) { per_setting[s] = observables(data[s], settings_.analysis); });
  std::vector<Observable> out;
  for (const auto& o : per_setting) out.insert(out.end(), o.begin(), o.end());
  return out;
}

std::vector<std::string> lost_bodies_findings(const ForwardModel& model, const std::string& machine) {
  std::vector<std::string> found;
  for (const SettingRuns& runs : model.runs())
    if (std::string f = lost_bodies_finding(runs, machine); !f.empty()) found.push_back(f);
  return found;
}

}  // namespace vf::diagnose
