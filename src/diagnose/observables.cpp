#include "virtual_finishing/diagnose/observables.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace vf::diagnose {

std::string Observable::key() const {
  return setting + "|" + name + (part == "roughness" ? "|" + std::to_string(std::lround(x_lo * 1e4)) : "");
}

std::string Observable::interval_text() const {
  std::ostringstream s;
  s << x_lo * 1e3;
  if (x_hi > x_lo) s << ".." << x_hi * 1e3;
  s << " mm";
  return s.str();
}

namespace {

// Interpolated between the order statistics i and i + 1, found by selection: the same values a
// sort gives, at a third of its cost (a window's peaks were sorted seven times per evaluation).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  std::nth_element(v.begin(), v.begin() + i, v.end());
  if (i + 1 >= v.size()) return v[i];
  return v[i] * (1 - f) + *std::min_element(v.begin() + i + 1, v.end()) * f;
}

struct Statistic {
  std::string name;
  const char* unit;
  std::function<double(const ForceWindow&)> of;
};

std::vector<double> field(const ForceWindow& w, double sensor::SensorEvent::*f, double scale) {
  std::vector<double> v;
  for (const auto& e : w.events) v.push_back(e.*f * scale);
  return v;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

double sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

// Least-squares slope of log(impulse) on log(peak) over the events of a window: impulse ~ peak^b.
// A linear contact law gives impulse and peak both proportional to the impact speed (b near 1
// after the instrument); a stiffening law (Hertz) gives peak ~ v^1.2, so b ~ 0.8. Being a relation
// within each event, it does not depend on how fast or how often the media came (the DEM run).
double impulse_peak_exponent(const ForceWindow& w) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& e : w.events) {
    if (!(e.peak_force > 0 && e.impulse > 0)) continue;
    const double x = std::log(e.peak_force), y = std::log(e.impulse);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  const double d = n * sxx - sx * sx;
  return n > 2 && d > 0 ? (n * sxy - sx * sy) / d : 0.0;
}

// Whether event i starts within `gap` s of the end of the one before: a contact split off by the
// contact body's ringing after a hard impact (or media arriving in bursts).
bool follows(const ForceWindow& w, std::size_t i, double gap) {
  if (i == 0) return false;
  const auto& a = w.events[i - 1];
  return w.events[i].start_time - (a.start_time + a.duration) < gap;
}

// Share of events that follow the one before (see follows).
double follow_up_fraction(const ForceWindow& w, double gap) {
  if (w.events.size() < 2) return 0.0;
  int n = 0;
  for (std::size_t i = 1; i < w.events.size(); ++i) n += follows(w, i, gap) ? 1 : 0;
  return static_cast<double>(n) / (w.events.size() - 1);
}

// Median impulse / peak (ms) of the primary impacts (events up to `longest` s that do not follow
// another within `gap` s) with peaks in [lo, hi) N; NaN when the window has fewer than five. For a
// half-sine pulse it is 2/pi of its length: a linear contact law gives the same in every band, a
// stiffening one shorter pulses in the strong bands. Media pressed by the bed (the sensor's weight,
// ms long) would set the median of the band of that weight by how often a run saw them, so they are
// left out. So are the lobes of the contact body's ringing after a hard impact: they last as long as
// the body's own period, whatever the contact law, and they are about half of all events. With them
// a weak band held two kinds of pulse, and its median jumped from one to the other when a run's
// impacts were a little softer (the stiffness that conceals an effect moves them so).
double impulse_over_peak(const ForceWindow& w, double lo, double hi, double longest, double gap) {
  std::vector<double> v;
  for (std::size_t i = 0; i < w.events.size(); ++i) {
    const auto& e = w.events[i];
    if (!follows(w, i, gap) && e.peak_force >= lo && e.peak_force < hi && e.duration <= longest)
      v.push_back(1e3 * e.impulse / e.peak_force);
  }
  return v.size() >= 5 ? quantile(v, 0.5) : NAN;
}

std::string band_name(double lo, double hi) {
  std::ostringstream s;
  s << "impulse_over_peak_" << lo << "_" << hi << "N";
  return s.str();
}

// Peak-force quantile over the median: the shape of the distribution, free of its scale (which
// the stiffness factor and the DEM run's impact speeds set).
double quantile_ratio(const ForceWindow& w, double q) {
  const auto peaks = field(w, &sensor::SensorEvent::peak_force, 1);
  const double median = quantile(peaks, 0.5);
  return median > 0 ? quantile(peaks, q) / median : 0.0;
}

std::vector<Statistic> statistics(double follow_up_gap) {
  using E = sensor::SensorEvent;
  return {
      {"event_rate", "1/s", [](const ForceWindow& w) { return w.events.size() / w.duration; }},
      {"peak_force_mean", "N", [](const ForceWindow& w) { return mean(field(w, &E::peak_force, 1)); }},
      {"peak_force_q50", "N", [](const ForceWindow& w) { return quantile(field(w, &E::peak_force, 1), 0.50); }},
      {"peak_force_q25_over_q50", "-", [](const ForceWindow& w) { return quantile_ratio(w, 0.25); }},
      {"peak_force_q75_over_q50", "-", [](const ForceWindow& w) { return quantile_ratio(w, 0.75); }},
      {"peak_force_q90_over_q50", "-", [](const ForceWindow& w) { return quantile_ratio(w, 0.90); }},
      {"duration_mean", "ms", [](const ForceWindow& w) { return mean(field(w, &E::duration, 1e3)); }},
      {"impulse_q50", "mN s", [](const ForceWindow& w) { return quantile(field(w, &E::impulse, 1e3), 0.50); }},
      {"impulse_peak_exponent", "-", impulse_peak_exponent},
      {"follow_up_fraction", "-", [=](const ForceWindow& w) { return follow_up_fraction(w, follow_up_gap); }},
  };
}


// Relative drift of the mean peak force over the process time (1/h): the least-squares slope of
// the windows' mean peak against their process time, over the mean; with its standard error.
std::pair<double, double> drift(const std::vector<const ForceWindow*>& ws) {
  std::vector<double> t, f;
  for (const ForceWindow* w : ws) {
    if (w->events.empty()) continue;
    double sum = 0;
    for (const auto& e : w->events) sum += e.peak_force;
    t.push_back(w->process_time_h);
    f.push_back(sum / w->events.size());
  }
  if (t.size() < 3) return {0.0, INFINITY};
  const double tm = mean(t), fm = mean(f);
  double stt = 0, stf = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    stt += (t[i] - tm) * (t[i] - tm);
    stf += (t[i] - tm) * (f[i] - fm);
  }
  if (!(stt > 0) || !(fm > 0)) return {0.0, INFINITY};
  const double b = stf / stt;
  double sse = 0;
  for (std::size_t i = 0; i < t.size(); ++i) sse += std::pow(f[i] - fm - b * (t[i] - tm), 2);
  return {b / fm, std::sqrt(sse / (t.size() - 2) / stt) / fm};
}

// Standard error of a simulated value from its replicates (replicate r from DEM run r mod runs):
// the spread of the runs' means over sqrt(runs), since runs differ by more than the resampling of
// one run shows (where a tumbling sensor went is chance). One run: the replicates' spread.
double simulation_se(const std::vector<double>& replicate_values, int runs) {
  if (runs < 2 || static_cast<int>(replicate_values.size()) < runs) return sd(replicate_values);
  std::vector<double> sum(runs, 0.0), count(runs, 0.0);
  for (std::size_t r = 0; r < replicate_values.size(); ++r) {
    sum[r % runs] += replicate_values[r];
    count[r % runs] += 1;
  }
  std::vector<double> run_means;
  for (int k = 0; k < runs; ++k) run_means.push_back(sum[k] / count[k]);
  return sd(run_means) / std::sqrt(runs);
}

// The degrees of freedom of simulation_se's estimate: the runs less one, or the replicates less one.
double simulation_dof(std::size_t replicates, int runs) {
  if (runs < 2 || static_cast<int>(replicates) < runs) return static_cast<double>(replicates) - 1.0;
  return runs - 1.0;
}

}  // namespace

std::vector<Observable> observables(const SettingData& d, const Analysis& analysis) {
  const std::vector<double>& peak_bands = analysis.peak_bands;
  const double interval = analysis.interval;
  std::vector<Observable> out;
  // Group windows: each real window alone, simulation windows by replicate.
  std::map<int, std::vector<const ForceWindow*>> groups;
  int next_real = 1000000;
  for (const ForceWindow& w : d.windows) groups[w.replicate >= 0 ? w.replicate : next_real++].push_back(&w);
  const bool replicates = !d.windows.empty() && d.windows.front().replicate >= 0;
  if (!d.windows.empty()) {
    std::vector<Statistic> stats = statistics(analysis.follow_up_gap);
    for (std::size_t b = 0; b + 1 < peak_bands.size(); ++b) {
      const double lo = peak_bands[b], hi = peak_bands[b + 1], longest = analysis.impact_max_duration;
      const double gap = analysis.follow_up_gap;
      stats.push_back({band_name(lo, hi), "ms", [=](const ForceWindow& w) { return impulse_over_peak(w, lo, hi, longest, gap); }});
    }
    for (const Statistic& s : stats) {
      std::vector<double> group_means, single;
      for (const auto& [id, ws] : groups) {
        std::vector<double> v;  // windows without a value (too few events in a band) are left out
        for (const ForceWindow* w : ws)
          if (const double x = s.of(*w); std::isfinite(x)) v.push_back(x);
        if (v.empty()) continue;
        group_means.push_back(mean(v));
        single.insert(single.end(), v.begin(), v.end());
      }
      // A replicate without a value would leave the runs unequally weighted: no observable.
      if (group_means.empty() || (replicates && group_means.size() != groups.size())) continue;
      Observable o{d.setting, s.name, s.unit, "force", 0, 0, mean(group_means), 0, sd(single), static_cast<int>(group_means.size())};
      o.se = replicates ? simulation_se(group_means, d.dem_runs) : o.spread / std::sqrt(std::max(1, o.n));
      o.dof = replicates ? simulation_dof(group_means.size(), d.dem_runs) : o.n - 1.0;
      out.push_back(o);
    }
    // Drift: over all windows of a measurement series (real) or of each replicate.
    std::vector<double> slopes, ses;
    for (const auto& [id, ws] : groups) {
      (void)id;
      if (!replicates) break;
      const auto [b, se] = drift(ws);
      slopes.push_back(b);
      ses.push_back(se);
    }
    std::vector<const ForceWindow*> all;
    for (const ForceWindow& w : d.windows) all.push_back(&w);
    Observable o{d.setting, "peak_force_drift", "1/h", "force", 0, 0, 0, 0, 0, 0};
    if (replicates) {
      o.value = mean(slopes);
      o.n = static_cast<int>(slopes.size());
      o.spread = sd(slopes);
      o.se = std::max(simulation_se(slopes, d.dem_runs), mean(ses) / std::sqrt(std::max<std::size_t>(1, slopes.size())));
      o.dof = simulation_dof(slopes.size(), d.dem_runs);
    } else {
      std::tie(o.value, o.se) = drift(all);
      o.n = static_cast<int>(all.size());
      o.spread = o.se * std::sqrt(o.n);
      // A slope and an intercept through the windows that had events (drift leaves the others out).
      o.dof = std::count_if(all.begin(), all.end(), [](const ForceWindow* w) { return !w->events.empty(); }) - 2.0;
    }
    if (std::isfinite(o.se)) out.push_back(o);
  }
  // Profile: mean over the positions of each interval, per row, then over rows.
  const Profile& p = d.profile;
  if (!p.x_w.empty() && !p.dra.empty()) {
    const double x_max = *std::max_element(p.x_w.begin(), p.x_w.end());
    for (int k = 0; k * interval <= x_max + 1e-9; ++k) {
      const double lo = k * interval;
      auto in_interval = [&](const std::vector<double>& row) {
        std::vector<double> v;
        for (std::size_t i = 0; i < p.x_w.size(); ++i)
          if (p.x_w[i] >= lo - 1e-9 && p.x_w[i] < lo + interval - 1e-9) v.push_back(row[i]);
        return v;
      };
      std::vector<double> rows;
      for (const auto& row : p.dra) {
        const std::vector<double> v = in_interval(row);
        if (!v.empty()) rows.push_back(mean(v));
      }
      if (rows.empty()) continue;
      // A profile from a handful of contacts is where they happened to land: a spot no contact
      // touched would read as certainly unmachined, and mechanisms that flatten the profile would
      // seem to fit. Such intervals are not compared (diagnosis.cpp reports them). Beyond the span
      // the media reach (next to variant B's adapters) no contact is not chance: there the
      // simulation says the media do not machine at all, which is what shows machining by
      // anything else (fluid abrasion).
      const std::vector<double> unreached = p.unreached.empty() ? std::vector<double>{} : in_interval(p.unreached);
      const bool out_of_reach = !unreached.empty() && std::all_of(unreached.begin(), unreached.end(), [](double u) { return u > 0.5; });
      if (p.replicates && !p.contacts_near.empty() && !out_of_reach &&
          mean(in_interval(p.contacts_near)) < analysis.min_face_contacts)
        continue;
      const double value = p.expected.empty() ? mean(rows) : mean(in_interval(p.expected));
      // The last interval may hold the face's end alone (x_w = 20 mm): it ends where its positions do.
      Observable o{d.setting, "dra", "%", "roughness", lo, std::min(lo + interval, x_max), value, 0, sd(rows),
                   static_cast<int>(rows.size())};
      o.se = p.replicates ? simulation_se(rows, d.dem_runs) : o.spread / std::sqrt(std::max(1, o.n));
      o.dof = p.replicates ? simulation_dof(rows.size(), d.dem_runs) : o.n - 1.0;
      o.beyond_reach = p.replicates && out_of_reach;
      out.push_back(o);
    }
    // Recorded: the scatter over a few workpieces (three: two degrees of freedom) can be small by
    // chance in one interval, which would then look certain. A roughness reading scatters in
    // proportion to what it reads, so dRa = 1 - Ra / Ra0 scatters in proportion to Ra / Ra0: that
    // relative scatter is pooled over the setting's intervals. (Pooled as it is, the well machined
    // middle of a face, which reads low and scatters little, made an unmachined end look four
    // standard errors off where it was two.)
    if (!p.replicates) {
      auto left = [](const Observable& o) { return std::max(0.01, 1.0 - o.value / 100.0); };  // Ra / Ra0
      double sum = 0, dof = 0;
      int n = 0;
      for (const Observable& o : out)
        if (o.name == "dra") sum += std::pow(o.se / left(o), 2), dof += o.dof, ++n;
      for (Observable& o : out)
        if (o.name == "dra") o.se = std::sqrt(sum / n) * left(o), o.dof = dof;  // dof: an upper bound (the same workpieces)
    }
  }
  return out;
}

}  // namespace vf::diagnose
