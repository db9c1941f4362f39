#include "virtual_finishing/diagnose/ranking.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace vf::diagnose {

namespace {

constexpr double kGolden = 0.6180339887498949;

// Golden-section search for the minimum of f on [a, b]; returns the best x seen.
double golden(const std::function<double(double)>& f, double a, double b, int steps, double& best) {
  double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
  double fc = f(c), fd = f(d);
  double x = fc < fd ? c : d;
  best = std::min(fc, fd);
  for (int i = 0; i < steps; ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - kGolden * (b - a);
      fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + kGolden * (b - a);
      fd = f(d);
    }
    if (fc < best) best = fc, x = c;
    if (fd < best) best = fd, x = d;
  }
  return x;
}

// Successive parabolic interpolation for the minimum of a smooth f on [lo, hi], from x0 with a
// first step: a handful of evaluations where golden section needs a dozen. Returns the best x.
double parabolic(const std::function<double(double)>& f, double x0, double step, double lo, double hi, int evaluations,
                 double& best) {
  auto clamp = [&](double x) { return std::min(hi, std::max(lo, x)); };
  double a = clamp(x0 - step), b = clamp(x0), c = clamp(x0 + step);
  double fa = f(a), fb = f(b), fc = f(c);
  int used = 3;
  while (used < evaluations) {
    double x;
    if (fa < fb && a > lo) x = clamp(a - 1.6 * (b - a));        // walk down the slope
    else if (fc < fb && c < hi) x = clamp(c + 1.6 * (c - b));
    else {
      const double p = (b - a) * (b - a) * (fb - fc) - (b - c) * (b - c) * (fb - fa);
      const double q = (b - a) * (fb - fc) - (b - c) * (fb - fa);
      x = q != 0 ? b - 0.5 * p / q : b;
      if (!(x > a && x < c)) x = fa < fc ? 0.5 * (a + b) : 0.5 * (b + c);
      if (std::abs(x - b) < 1e-4 * (hi - lo)) break;
    }
    const double fx = f(x);
    ++used;
    // Keep three points with the best in the middle when possible.
    std::vector<std::pair<double, double>> pts = {{a, fa}, {b, fb}, {c, fc}, {x, fx}};
    std::sort(pts.begin(), pts.end());
    std::size_t m = 0;
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (pts[i].second < pts[m].second) m = i;
    const std::size_t first = m == 0 ? 0 : (m == pts.size() - 1 ? m - 2 : m - 1);
    a = pts[first].first, fa = pts[first].second;
    b = pts[first + 1].first, fb = pts[first + 1].second;
    c = pts[first + 2].first, fc = pts[first + 2].second;
  }
  const double fs[3] = {fa, fb, fc}, xs[3] = {a, b, c};
  const int i = static_cast<int>(std::min_element(fs, fs + 3) - fs);
  best = fs[i];
  return xs[i];
}

// Whether any of the mechanisms changes the force observables (first) and the dRa profile (second).
std::pair<bool, bool> parts_changed(const std::vector<const Mechanism*>& mechanisms) {
  bool force = false, roughness = false;
  for (const Mechanism* m : mechanisms) force = force || m->changes_forces, roughness = roughness || m->changes_roughness;
  return {force, roughness};
}

// Which end of [lo, hi] x lies within `tolerance` of, if any.
std::string end_of_range(double x, double lo, double hi, double tolerance) {
  if (x <= lo + tolerance) return "lower";
  if (x >= hi - tolerance) return "upper";
  return "";
}

// For the log: the figures, comma-separated.
std::string joined(const std::vector<double>& values) {
  std::string s;
  for (double v : values) s += (s.empty() ? "" : ", ") + std::to_string(v);
  return s;
}

}  // namespace

bool survives_confirmation(const Fit& f, double evidence_bic) {
  if (f.surrogate_chi2 >= 0) return f.reference_gain >= evidence_bic + f.reference_range;  // on its DEM runs
  return !f.screened || f.reference_gain >= evidence_bic;
}

bool holds_on_realisations(const Fit& f, double evidence_bic) {
  return f.realisation_chi2.empty() || f.realisation_gain >= evidence_bic;
}

const FittedValue* pinned_value(const Fit& f, const ModelParameters& baseline) {
  for (const Mechanism* m : f.mechanisms)
    for (const MechanismParameter& q : m->parameters)
      for (const FittedValue& v : f.values) {
        if (v.name != q.name) continue;
        const double tolerance = 1e-9 * (q.hi - q.lo);
        const double end = std::abs(v.value - q.lo) <= tolerance ? q.lo : std::abs(v.value - q.hi) <= tolerance ? q.hi : NAN;
        if (std::isfinite(end) && std::abs(end - baseline.*(q.field)) > tolerance) return &v;
      }
  return nullptr;
}

Diagnoser::Diagnoser(const ForwardModel& model, std::vector<Observable> real, RankSettings settings, std::uint64_t seed,
                     std::function<void(const std::string&)> log, FlowModels* flow)
    : model_(model), real_(std::move(real)), settings_(settings), seed_(seed), log_(std::move(log)), flow_(flow) {
  const bool force = std::any_of(real_.begin(), real_.end(), [](const Observable& o) { return o.part == "force"; });
  const bool roughness = std::any_of(real_.begin(), real_.end(), [](const Observable& o) { return o.part == "roughness"; });
  variance_ = simulation_variance(model_.observe(model_.baseline(), settings_.uncertainty_replicates, force, roughness, seed_ + 1),
                                  settings_.simulation_variance_factor);
  const auto sim = model_.observe(model_.baseline(), 1, force, roughness, seed_);
  for (const Observable& r : real_)
    for (const Observable& s : sim)
      if (r.key() == s.key()) {
        ++n_;
        (r.part == "force" ? force_compared_ : roughness_compared_) = true;
      }
}

std::vector<Observable> Diagnoser::observe(const ModelParameters& p, int replicates, bool force, bool roughness,
                                           std::uint64_t seed, bool keep_noise) const {
  if (realisation_) return realisation_->observe(p, replicates, force, roughness, seed, keep_noise);
  if (flow_)
    if (const Mechanism* m = flow_->active(flow_mechanisms_, p))
      return flow_->observe(*m, p, replicates, force, roughness, seed, keep_noise);
  return model_.observe(p, replicates, force, roughness, seed, keep_noise);
}

std::vector<Observable> Diagnoser::simulated(const ModelParameters& p) const {
  return observe(p, settings_.uncertainty_replicates, true, true, seed_ + 1);
}

std::vector<Observable> Diagnoser::simulated_on(const ForwardModel& realisation, ModelParameters p) {
  const On on(*this, realisation);
  Score s;
  converge_ordinary(p, true, true, s, kRefitStep);
  return simulated(p);
}

double Diagnoser::fit_chi2(const ModelParameters& p) {
  return (force_compared_ ? evaluate(p, true, false).force : 0.0) +
         (roughness_compared_ ? evaluate(p, false, true).roughness : 0.0);
}

Diagnoser::Score Diagnoser::evaluate(const ModelParameters& p, bool force, bool roughness) {
  ++evaluations_;
  const auto sim = observe(p, settings_.fit_replicates, force, roughness, seed_, true);
  Score s;
  if (force) s.force = chi_square(real_, sim, variance_, "force");
  if (roughness) s.roughness = chi_square(real_, sim, variance_, "roughness");
  return s;
}

// Fits the ordinary parameters of the parts that are evaluated; returns the total chi^2 of those parts.
double Diagnoser::fit_ordinary(ModelParameters& p, bool force, bool roughness, Score& s, double step) {
  force = force && force_compared_;
  roughness = roughness && roughness_compared_;
  if (force) {
    double best = 0;
    const double x = parabolic(
        [&](double log_k) {
          ModelParameters q = p;
          q.stiffness_scale = std::exp(log_k);
          return evaluate(q, true, false).force;
        },
        std::log(p.stiffness_scale), step, std::log(settings_.stiffness_scale_lo), std::log(settings_.stiffness_scale_hi),
        settings_.nuisance_steps, best);
    p.stiffness_scale = std::exp(x);
    s.force = best;
  }
  if (roughness) {
    double best = 0;
    p.coefficient_scale = parabolic(
        [&](double c) {
          ModelParameters q = p;
          q.coefficient_scale = c;
          return evaluate(q, false, true).roughness;
        },
        p.coefficient_scale, step, settings_.coefficient_scale_lo, settings_.coefficient_scale_hi, settings_.nuisance_steps, best);
    s.roughness = best;
  }
  return s.force + s.roughness;
}

int Diagnoser::ordinary_values(const ModelParameters& p, std::vector<FittedValue>& values) const {
  // The parabolic search clamps to its range, so an optimum beyond it lands on the end itself.
  const auto ordinary = [&](const char* name, double x, double lo, double hi) {
    values.push_back({name, "-", x, 0, lo, hi, end_of_range(x, lo, hi, 1e-3 * (hi - lo))});
  };
  if (force_compared_)
    ordinary("stiffness_scale", p.stiffness_scale, settings_.stiffness_scale_lo, settings_.stiffness_scale_hi);
  if (roughness_compared_)
    ordinary("coefficient_scale", p.coefficient_scale, settings_.coefficient_scale_lo, settings_.coefficient_scale_hi);
  return (force_compared_ ? 1 : 0) + (roughness_compared_ ? 1 : 0);
}

// Every candidate refits the ordinary parameters from the baseline's values, so a mechanism at its
// null value is one more pass of the baseline's own fit: had the baseline stopped early, that pass
// would gain in chi^2 and the mechanism in BIC for nothing it does (measured: 29 in chi^2 for a
// mechanism at its null value, after one pass of six evaluations from the configured f_k). The
// candidates' own scores and the baseline's on other DEM realisations converge the same way.
double Diagnoser::converge_ordinary(ModelParameters& p, bool force, bool roughness, Score& s, double first_step) {
  fit_ordinary(p, force, roughness, s, first_step);
  for (int pass = 1;; ++pass) {
    if (pass == kMaxOrdinaryPasses) {
      if (log_) log_("the ordinary parameters did not converge in " + std::to_string(pass) + " passes");
      break;
    }
    ModelParameters q = p;
    Score t;
    fit_ordinary(q, force, roughness, t);
    const double gain_force = s.force - t.force, gain_roughness = s.roughness - t.roughness;
    if (gain_force > 0 || (gain_force == 0 && gain_roughness > 0)) p = q, s = t;
    if (gain_force <= kConvergedChi2 && gain_roughness <= kConvergedChi2) break;
  }
  return s.force + s.roughness;
}

Fit Diagnoser::fit_baseline() {
  if (have_baseline_) return baseline_;
  const int before = evaluations_;
  Fit f;
  f.label = "baseline";
  f.params = model_.baseline();
  Score s;
  converge_ordinary(f.params, true, true, s, kFirstFitStep);
  f.chi2_force = s.force;
  f.chi2_roughness = s.roughness;
  f.chi2 = s.force + s.roughness;
  f.parameters = ordinary_values(f.params, f.values);
  f.bic = f.chi2 + f.parameters * std::log(std::max(1, n_));
  f.evaluations = evaluations_ - before;
  baseline_ = f;
  have_baseline_ = true;
  if (log_) log_("baseline: chi^2 " + std::to_string(f.chi2) + " with the ordinary parameters refitted (" +
                 std::to_string(f.evaluations) + " runs)");
  return f;
}

Fit Diagnoser::fit(const std::vector<const Mechanism*>& mechanisms) {
  const Fit base = fit_baseline();
  const int before = evaluations_;
  Fit f;
  f.mechanisms = mechanisms;
  const auto [force, roughness] = parts_changed(mechanisms);
  std::vector<const MechanismParameter*> params;
  for (const Mechanism* m : mechanisms) {
    f.label += (f.label.empty() ? "" : " + ") + m->name;
    for (const MechanismParameter& q : m->parameters) params.push_back(&q);
    if (m->acts_in == ActsIn::Flow && std::find(flow_mechanisms_.begin(), flow_mechanisms_.end(), m) == flow_mechanisms_.end())
      flow_mechanisms_.push_back(m);
  }
  // The part a candidate leaves alone keeps the baseline's fit.
  ModelParameters p = base.params;
  // chi^2 of the evaluated parts at q (mechanism values set), ordinary parameters refitted.
  auto chi2_at = [&](ModelParameters q) {
    Score s;
    return fit_ordinary(q, force, roughness, s);
  };

  // Coordinate-wise bracketing: grid, then golden steps around the best grid point; twice round
  // for more than one parameter.
  const int rounds = params.size() > 1 ? 2 : 1;
  for (int round = 0; round < rounds; ++round)
    for (const MechanismParameter* q : params) {
      const int g = std::max(3, settings_.grid_points);
      double best_x = p.*(q->field), best_here = INFINITY;
      int best_i = 0;
      for (int i = 0; i < g; ++i) {
        ModelParameters t = p;
        t.*(q->field) = q->lo + (q->hi - q->lo) * i / (g - 1);
        const double c = chi2_at(t);
        if (c < best_here) best_here = c, best_x = t.*(q->field), best_i = i;
      }
      const double step = (q->hi - q->lo) / (g - 1);
      const double a = std::max(q->lo, q->lo + (best_i - 1) * step), b = std::min(q->hi, q->lo + (best_i + 1) * step);
      double refined = INFINITY;
      const double x = golden(
          [&](double v) {
            ModelParameters t = p;
            t.*(q->field) = v;
            return chi2_at(t);
          },
          a, b, settings_.refine_steps, refined);
      p.*(q->field) = refined < best_here ? x : best_x;
    }
  f.params = p;
  score(f, base, force, roughness, 0);
  p = f.params;
  // Uncertainty from the curvature of the profile chi^2 at the optimum (delta chi^2 = 1).
  for (const MechanismParameter* q : params) {
    const double h = 0.05 * (q->hi - q->lo);
    const double x0 = p.*(q->field);
    // Three points a step apart around the optimum, shifted inside the range at a bound.
    const double centre = std::min(q->hi - h, std::max(q->lo + h, x0));
    double xs[3] = {centre - h, centre, centre + h}, cs[3];
    for (int i = 0; i < 3; ++i) {
      ModelParameters t = p;
      t.*(q->field) = xs[i];
      cs[i] = chi2_at(t);  // the ordinary parameters refitted from the same start at every point
    }
    const double curvature = (cs[0] - 2.0 * cs[1] + cs[2]) / (h * h);
    const double error = curvature > 0 ? std::sqrt(2.0 / curvature) : (q->hi - q->lo);
    // Within a step of an end, the golden-section search was pressing against the range.
    f.values.push_back({q->name, q->unit, x0, std::min(error, q->hi - q->lo), q->lo, q->hi, end_of_range(x0, q->lo, q->hi, h)});
  }
  f.parameters = ordinary_values(p, f.values) + static_cast<int>(params.size());
  f.bic = f.chi2 + f.parameters * std::log(std::max(1, n_));
  f.delta_bic = base.bic - f.bic;
  f.evaluations = evaluations_ - before;
  if (log_) log_(f.label + ": chi^2 " + std::to_string(f.chi2) + ", delta BIC " + std::to_string(f.delta_bic) + " (" +
                 std::to_string(f.evaluations) + " runs)");
  return f;
}

// Fits the ordinary parameters of f.params (the mechanisms' values kept) and sets f's chi^2; with
// `parameters` > 0 also its BIC against `base`.
void Diagnoser::score(Fit& f, const Fit& base, bool force, bool roughness, int parameters) {
  Score s;
  converge_ordinary(f.params, force, roughness, s, kRefitStep);
  f.chi2_force = force && force_compared_ ? s.force : base.chi2_force;
  f.chi2_roughness = roughness && roughness_compared_ ? s.roughness : base.chi2_roughness;
  f.chi2 = f.chi2_force + f.chi2_roughness;
  if (parameters > 0) {
    f.bic = f.chi2 + parameters * std::log(std::max(1, n_));
    f.delta_bic = base.bic - f.bic;
  }
}

double Diagnoser::chi2_on(const ForwardModel& realisation, ModelParameters p) {
  const On on(*this, realisation);
  Score s;
  return converge_ordinary(p, true, true, s, kRefitStep);
}

const Diagnoser::Reference& Diagnoser::reference_of(const std::vector<const Mechanism*>& mechanisms) {
  std::vector<const Mechanism*> others;
  std::string label;
  for (const Mechanism* q : mechanisms)
    if (q->acts_in != ActsIn::Flow) {
      others.push_back(q);
      label += (label.empty() ? "" : " + ") + q->name;
    }
  if (others.empty()) label = "baseline";
  if (const auto it = references_.find(label); it != references_.end()) return it->second;
  Reference r;
  r.fit = others.empty() ? fit_baseline() : fit(others);
  r.chi2 = {r.fit.chi2};
  for (const auto& other : flow_->other_baselines()) r.chi2.push_back(chi2_on(*other, r.fit.params));
  return references_.emplace(label, std::move(r)).first->second;
}

bool Diagnoser::confirm(Fit& f) {
  if (!flow_ || f.surrogate_chi2 >= 0) return false;
  // Fitted at 0, the fit's machine is the baseline's: it is scored on the tool's own DEM runs,
  // and none are made.
  const Mechanism* m = flow_->active(flow_mechanisms_, f.params);
  const double x = m ? f.params.*(m->parameters.front().field) : 0.0;
  const Fit base = fit_baseline();
  const int before = evaluations_;
  if (m) flow_->add_value(*m, x);  // the DEM runs at x: from now on the surrogate at x is that simulation
  f.surrogate_chi2 = f.chi2;
  const auto [force, roughness] = parts_changed(f.mechanisms);
  score(f, base, force, roughness, f.parameters);
  for (FittedValue& v : f.values)
    if (v.name == "stiffness_scale") v.value = f.params.stiffness_scale;
    else if (v.name == "coefficient_scale") v.value = f.params.coefficient_scale;
  const double ln_n = std::log(std::max(1, n_));
  const std::vector<double>& baselines = reference_of({}).chi2;
  f.delta_bic = *std::min_element(baselines.begin(), baselines.end()) + base.parameters * ln_n - f.bic;
  weigh_against_reference(f);
  f.evaluations += evaluations_ - before;
  if (log_) {
    log_(f.label +
         (m ? ": DEM runs at " + m->parameters.front().name + " = " + std::to_string(x)
            : std::string(": its flow mechanism at 0, on the baseline's DEM runs")) +
         ": chi^2 " + std::to_string(f.chi2) + " (interpolated " + std::to_string(f.surrogate_chi2) + "); " + f.reference +
         " on its own and other DEM seeds " + joined(f.reference_chi2) + " (range " + std::to_string(f.reference_range) +
         "); BIC gain over it " + std::to_string(f.reference_gain) + ", delta BIC " + std::to_string(f.delta_bic));
  }
  return m != nullptr;
}

void Diagnoser::weigh_against_reference(Fit& f) {
  const Reference& reference = reference_of(f.mechanisms);
  f.reference = reference.fit.label;
  f.reference_chi2 = reference.chi2;
  const auto [best, worst] = std::minmax_element(f.reference_chi2.begin(), f.reference_chi2.end());
  f.reference_range = *worst - *best;
  f.reference_gain = *best + reference.fit.parameters * std::log(std::max(1, n_)) - f.bic;
}

void Diagnoser::screen(Fit& f) {
  if (!flow_ || f.surrogate_chi2 >= 0 || f.screened || !flow_->active(flow_mechanisms_, f.params)) return;
  const int before = evaluations_;
  weigh_against_reference(f);
  f.screened = true;
  f.evaluations += evaluations_ - before;
  if (log_)
    log_(f.label + ": on the interpolation chi^2 " + std::to_string(f.chi2) + "; " + f.reference +
         " on its own and other DEM seeds " + joined(f.reference_chi2) + " (range " + std::to_string(f.reference_range) +
         "); BIC gain over it " + std::to_string(f.reference_gain));
}

void Diagnoser::weigh_on_realisations(Fit& f) {
  if (!flow_ || !f.realisation_chi2.empty()) return;
  const int before = evaluations_;
  const Reference& baseline = reference_of({});
  f.reference = baseline.fit.label;
  f.reference_chi2 = baseline.chi2;
  f.realisation_chi2 = {f.chi2};
  for (const auto& other : flow_->other_baselines()) f.realisation_chi2.push_back(chi2_on(*other, f.params));
  const double penalty = (f.parameters - baseline.fit.parameters) * std::log(std::max(1, n_));
  f.realisation_gain = INFINITY;
  for (std::size_t k = 0; k < f.realisation_chi2.size(); ++k)
    f.realisation_gain = std::min(f.realisation_gain, baseline.chi2[k] - f.realisation_chi2[k] - penalty);
  f.evaluations += evaluations_ - before;
  if (log_)
    log_(f.label + ": on the baseline machine's own and other DEM seeds chi^2 " + joined(f.realisation_chi2) +
         "; the baseline's there " + joined(f.reference_chi2) + "; least BIC gain on one " + std::to_string(f.realisation_gain));
}

std::vector<Fit> Diagnoser::rank(const std::vector<Mechanism>& library) {
  std::vector<Fit> fits{fit_baseline()};
  std::vector<Fit> singles;
  untested_.clear();
  not_run_.clear();
  for (const Mechanism& m : library) {
    if (m.acts_in == ActsIn::Flow && !flow_) {
      not_run_.push_back(&m);
      continue;
    }
    // Fitted where nothing compared can change, it would only pay ln n per parameter.
    const bool acts = (m.changes_forces && force_compared_) || (m.changes_roughness && roughness_compared_);
    if (acts) singles.push_back(fit({&m}));
    else untested_.push_back(&m);
  }
  std::sort(singles.begin(), singles.end(), [](const Fit& a, const Fit& b) { return a.bic < b.bic; });
  // Pairs only when the best single leaves more than noise: chi^2 above n + 3 sqrt(2 n); of the
  // best singles that are not pinned to a range's end (a pair with one could not be named).
  std::vector<const Fit*> partners;
  for (const Fit& f : singles)
    if (static_cast<int>(partners.size()) < settings_.pair_top && !pinned_value(f, model_.baseline())) partners.push_back(&f);
  const bool residual = !singles.empty() && singles.front().chi2 > n_ + 3.0 * std::sqrt(2.0 * n_);
  const int top = residual ? static_cast<int>(partners.size()) : 0;
  std::vector<Fit> pairs;
  for (int i = 0; i < top; ++i)
    for (int j = i + 1; j < top; ++j) {
      const Fit &a = *partners[i], &b = *partners[j];
      // Two flow candidates together would need DEM runs over a grid of both.
      if (a.delta_bic > 0 && b.delta_bic > 0 &&
          !(a.mechanisms[0]->acts_in == ActsIn::Flow && b.mechanisms[0]->acts_in == ActsIn::Flow))
        pairs.push_back(fit({a.mechanisms[0], b.mechanisms[0]}));
    }
  fits.insert(fits.end(), pairs.begin(), pairs.end());
  fits.insert(fits.end(), singles.begin(), singles.end());
  std::sort(fits.begin(), fits.end(), [](const Fit& a, const Fit& b) { return a.bic < b.bic; });
  return fits;
}

}  // namespace vf::diagnose
