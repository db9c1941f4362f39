#include "virtual_finishing/diagnose/diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/diagnose/dem_spread.hpp"
#include "virtual_finishing/diagnose/student_t.hpp"

namespace vf::diagnose {

namespace {

std::string describe(const Difference& d) {
  std::ostringstream s;
  s.precision(3);
  s << d.real.setting << ": " << d.real.name;
  if (d.real.part == "roughness") s << " at x_w = " << d.real.interval_text();
  s << " recorded " << d.real.value << " " << d.real.unit << ", simulated " << d.sim.value << " (z = " << d.z
    << ", effect " << d.effect_size << " scatter, p adjusted " << d.p_adjusted;
  if (d.dof < kNormalFromDof) s << ", t with " << std::lround(d.dof) << " degrees of freedom";
  s << ")";
  return s.str();
}

// What the comparison says: agreement, or the differences beyond the uncertainty, most certain first.
std::vector<std::string> located_findings(const Comparison& c, double alpha) {
  std::vector<std::string> out;
  if (c.significant == 0) {
    out.push_back("Agreement: no observable differs beyond its uncertainty (family-wise alpha " + std::to_string(alpha).substr(0, 5) + ").");
    return out;
  }
  out.push_back(std::to_string(c.significant) + " of " + std::to_string(c.differences.size()) +
                " observables differ beyond their uncertainty (Holm-corrected):");
  std::vector<const Difference*> sig;
  for (const Difference& d : c.differences)
    if (d.significant) sig.push_back(&d);
  std::sort(sig.begin(), sig.end(), [](const Difference* a, const Difference* b) { return a->p < b->p; });
  for (std::size_t i = 0; i < sig.size() && i < 12; ++i) out.push_back("  " + describe(*sig[i]));
  return out;
}

// Recorded dRa intervals that the simulation could not be compared with, per setting: its DEM runs
// put too few face contacts there (observables.cpp). Saying so is part of the answer.
std::vector<std::string> uncompared_findings(const std::vector<Observable>& real, const Comparison& c, double min_contacts) {
  std::map<std::string, int> compared, recorded;
  for (const Difference& d : c.differences)
    if (d.real.part == "roughness") ++compared[d.real.setting];
  for (const Observable& o : real)
    if (o.part == "roughness") ++recorded[o.setting];
  std::vector<std::string> out;
  for (const auto& [setting, n] : recorded)
    if (const int left = n - compared[setting]; left > 0) {
      std::ostringstream s;
      s << setting << ": " << left << " of " << n << " dRa intervals not compared: the simulation's DEM runs put fewer than "
        << min_contacts << " face contacts near them (longer runs, or more workpieces, resolve them).";
      out.push_back(s.str());
    }
  return out;
}

// Where the simulation's media touch the measured faces: outside that span it predicts no
// machining by media, and a recorded dRa there is machining by something else.
std::vector<std::string> reach_findings(const ForwardModel& model) {
  std::vector<std::string> out;
  for (std::size_t s = 0; s < model.plans().size(); ++s) {
    const auto [lo, hi] = model.face_reach(static_cast<int>(s));
    if (!std::isfinite(lo) || model.plans()[s].x_w.empty()) continue;
    std::ostringstream t;
    t.precision(3);
    t << model.plans()[s].name << ": the simulation's media touch the measured faces only from x_w = " << 1e3 * lo
      << " to " << 1e3 * hi << " mm; more than a kernel width (" << 1e3 * model.settings().kernel
      << " mm) outside that they do not machine them at all, and those dRa intervals are compared.";
    out.push_back(t.str());
  }
  return out;
}

// "name = value +- error", and where the fit ended at an end of its range, which end: the value
// is then a limit the range imposed, which a reader must not take for a measurement.
std::string describe(const FittedValue& v) {
  std::ostringstream s;
  s.precision(4);
  s << v.name << " = " << v.value;
  if (v.error > 0) s << " +- " << v.error;
  if (v.dem_error >= 0) s << (v.error > 0 ? " (recordings) +- " : " +- ") << v.dem_error << " (DEM runs)";
  if (!v.at_end.empty()) s << " (at the " << v.at_end << " end of the range searched, " << v.lo << " to " << v.hi << ")";
  return s.str();
}

// z of every observable of the chosen fit on each of the baseline machine's other sets of DEM
// seeds (its ordinary parameters refitted on each): where only the DEM stage's chance differs from
// the tool's own runs. NaN where a realisation leaves an observable out (a band without impacts).
std::map<std::string, std::vector<double>> z_on_other_realisations(Diagnoser& diagnoser, FlowModels& flow, const Fit& chosen,
                                                                   const std::vector<Observable>& real) {
  constexpr double kAnyAlpha = 1;  // only the z are read, not these comparisons' Holm levels
  std::map<std::string, std::vector<double>> z;
  const auto& others = flow.other_baselines();
  for (std::size_t k = 0; k < others.size(); ++k)
    for (const Difference& d :
         compare(real, diagnoser.simulated_on(*others[k], chosen.params), diagnoser.variance(), kAnyAlpha).differences) {
      std::vector<double>& of = z[d.real.key()];
      of.resize(others.size(), NAN);
      of[k] = d.z;
    }
  return z;
}

}  // namespace

std::vector<std::string> residual_findings(const Comparison& after, const std::map<std::string, std::vector<double>>& z_other,
                                           int other_sets, double replication_z) {
  std::vector<std::string> standing, wavering;
  for (const Difference& d : after.differences) {
    if (!d.significant) continue;
    bool stands = true;
    std::ostringstream zs;
    zs.precision(3);
    const auto z = z_other.find(d.real.key());
    for (int k = 0; k < other_sets; ++k) {
      const double zk = z != z_other.end() && k < static_cast<int>(z->second.size()) ? z->second[k] : NAN;
      zs << (k ? ", " : "; z on the other seeds ");
      if (std::isnan(zk)) {
        zs << "not compared";
        continue;
      }
      stands = stands && std::abs(zk) >= replication_z && zk * d.z > 0;
      zs << zk;
    }
    (stands ? standing : wavering).push_back("  " + describe(d) + zs.str());
  }
  std::vector<std::string> out;
  const std::string seeds = std::to_string(other_sets) + " other set" + (other_sets == 1 ? "" : "s") + " of DEM seeds";
  if (!standing.empty()) {
    out.push_back(std::to_string(standing.size()) + " difference(s) remain after the fit" +
                  (other_sets == 0 ? "" : ", on the tool's DEM runs and on each of the baseline machine's " + seeds + " that compares them") +
                  ": the library lacks what explains them:");
    out.insert(out.end(), standing.begin(), standing.end());
  }
  if (!wavering.empty()) {
    std::ostringstream level;
    level << replication_z;
    out.push_back(std::to_string(wavering.size()) + " difference(s) remain after the fit on the tool's DEM runs, but not on every one of the baseline machine's " +
                  seeds + " (the fit refitted there; at least " + level.str() + " standard errors the same way, locate.replication_z): " +
                  "they may be the DEM stage's chance rather than missing physics; more DEM runs (population.runs) would tell:");
    out.insert(out.end(), wavering.begin(), wavering.end());
  }
  return out;
}

namespace {

// Whether a candidate holds a flow mechanism: its fit stands on DEM runs of its own.
bool acts_on_flow(const Fit& f) {
  return std::any_of(f.mechanisms.begin(), f.mechanisms.end(), [](const Mechanism* m) { return m->acts_in == ActsIn::Flow; });
}

// A flow candidate fitted at 0: on the baseline's machine (Diagnoser::confirm makes no DEM runs for it).
const MechanismParameter* flow_at_zero(const Fit& f) {
  for (const Mechanism* m : f.mechanisms)
    if (m->acts_in == ActsIn::Flow && f.params.*(m->parameters.front().field) == 0) return &m->parameters.front();
  return nullptr;
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

// What would tell the candidates that beat the baseline on the tool's own DEM runs but not on its
// other DEM realisations from the baseline: the DEM stage's chance decided, not the recordings.
std::string undecided_finding(const std::vector<std::string>& labels, int runs) {
  const bool one = labels.size() == 1;
  return "The DEM stage decides here, not the recordings: " + joined(labels) + (one ? " beats" : " beat") +
         " the baseline by the evidence level on the tool's own DEM runs, but not the baseline on its other DEM "
         "realisations, which differ among themselves as much. Each realisation is " + std::to_string(runs) +
         " DEM runs per setting; more or longer runs (diagnose.population.runs; the duration of the baseline's machine "
         "experiment) make them differ less, and may then tell " + (one ? "it" : "them") + " from the baseline.";
}

// chi^2 figures, comma-separated.
std::string listed(const std::vector<double>& chi2) {
  std::ostringstream t;
  t.precision(4);
  for (std::size_t i = 0; i < chi2.size(); ++i) t << (i ? ", " : "") << chi2[i];
  return t.str();
}

// The chi^2 of a weighed candidate's reference on each DEM realisation, its own first.
std::string realisations(const Fit& candidate) { return listed(candidate.reference_chi2); }

// The chi^2 of a candidate replayed on the baseline machine's DEM realisations, its own first.
std::string realisations_of(const Fit& candidate) { return listed(candidate.realisation_chi2); }

std::string values_of(const Fit& f) {
  std::vector<std::string> values;
  for (const FittedValue& v : f.values) values.push_back(describe(v));
  return joined(values);
}

}  // namespace

DiagnosisResult diagnose(const ForwardModel& model, const std::vector<SettingData>& real, const DiagnoseConfig& config,
                         std::uint64_t seed, std::function<void(const std::string&)> log, bool explain, FlowModels* flow) {
  DiagnosisResult r;
  for (const SettingData& d : real) {
    auto o = observables(d, model.settings().analysis);
    r.real.insert(r.real.end(), o.begin(), o.end());
  }
  Diagnoser diagnoser(model, r.real, config.rank, seed, log, flow);
  r.before = compare(r.real, diagnoser.simulated(model.baseline()), diagnoser.variance(), config.alpha);
  r.findings = located_findings(r.before, config.alpha);
  for (const std::string& f : uncompared_findings(r.real, r.before, model.settings().analysis.min_face_contacts))
    r.findings.push_back(f);
  for (const std::string& f : reach_findings(model)) r.findings.push_back(f);
  for (const std::string& f : lost_bodies_findings(model)) r.findings.push_back(f);
  if (!explain) {
    r.best = "baseline";
    r.after = r.before;
    return r;
  }
  r.ranking = diagnoser.rank(config.mechanisms);
  for (const Mechanism* m : diagnoser.untested()) r.untested.push_back(m->name);
  if (!r.untested.empty())
    r.findings.push_back("Not ranked: " + joined(r.untested) + ". They act only on a part of the data (forces or the dRa profile) "
                         "with no observable compared, so these data can neither show nor rule them out.");
  for (const Mechanism* m : diagnoser.not_run()) r.not_run.push_back(m->name);
  if (!r.not_run.empty())
    r.findings.push_back("Not fitted: " + joined(r.not_run) + ". They change the bulk flow, so every value needs DEM runs "
                         "of its own, and none could be made here.");
  // Parsimony: a candidate with more mechanisms must beat the best one with fewer by the same
  // evidence that naming a mechanism at all needs (the ranking is sorted by BIC). A flow candidate
  // that would be chosen is first scored on the DEM at its fitted value (Diagnoser::confirm), and
  // the choice made again: its surrogate score may have been a lucky interpolation.
  // A confirmed flow candidate that does not beat its reference's DEM realisations (the baseline's,
  // or for a pair its other mechanism's) by the evidence level plus their range is out of the
  // choice (survives_confirmation), and so, once the confirmations end, is one still scored on the
  // interpolation only.
  // A candidate pinned to an end of a physical range is out of the choice as well.
  // Before its DEM runs a flow candidate's surrogate score is weighed against the best of its
  // reference's realisations (Diagnoser::screen): one that does not clear the evidence level even
  // on the interpolation it was fitted on is not worth DEM runs at its value.
  // A candidate without a flow mechanism that would be chosen is first replayed on the baseline
  // machine's other DEM realisations (Diagnoser::weigh_on_realisations): out of the choice unless
  // it beats the baseline on each by the evidence level.
  bool confirming = true;
  const double evidence_bic = config.rank.evidence_bic;
  const auto unconfirmed = [&](const Fit& f) { return !survives_confirmation(f, evidence_bic); };
  const auto interpolated_only = [&](const Fit& f) { return !confirming && f.surrogate_chi2 < 0 && acts_on_flow(f); };
  const auto out = [&](const Fit& f) {
    return unconfirmed(f) || interpolated_only(f) || !holds_on_realisations(f, evidence_bic) ||
           pinned_value(f, model.baseline()) != nullptr;
  };
  auto choose = [&] {
    const Fit* top = &*std::find_if(r.ranking.begin(), r.ranking.end(), [&](const Fit& f) { return !out(f); });
    for (const Fit& f : r.ranking)
      if (!out(f) && f.mechanisms.size() < top->mechanisms.size() && f.bic < top->bic + evidence_bic) top = &f;
    return top;
  };
  const auto unweighed = [&](const Fit& f) {
    return !acts_on_flow(f) && f.label != "baseline" && f.delta_bic >= evidence_bic && f.realisation_chi2.empty();
  };
  const Fit* top = choose();
  constexpr int kMostConfirmations = 3;  // each costs population.runs DEM runs per setting
  int confirmed = 0;
  while (flow) {
    Fit& candidate = r.ranking[top - r.ranking.data()];
    if (acts_on_flow(candidate) && candidate.surrogate_chi2 < 0) {
      if (confirmed == kMostConfirmations) {
        confirming = false;  // the flow candidates still on their interpolation leave the choice
      } else {
        if (!candidate.screened) diagnoser.screen(candidate);
        if (!unconfirmed(candidate)) {
          if (diagnoser.confirm(candidate)) ++confirmed;
          std::sort(r.ranking.begin(), r.ranking.end(), [](const Fit& a, const Fit& b) { return a.bic < b.bic; });
        }
      }
    } else if (unweighed(candidate)) {
      diagnoser.weigh_on_realisations(candidate);
    } else {
      break;
    }
    top = choose();
  }
  confirming = false;  // (the loop ends on a top that does not depend on it)
  // Those as good as the one chosen are weighed too before the report calls them equally good.
  if (flow && top->label != "baseline" && top->delta_bic >= evidence_bic)
    for (Fit& f : r.ranking)
      if (unweighed(f) && !out(f) && std::abs(f.bic - top->bic) <= config.rank.tie_bic) diagnoser.weigh_on_realisations(f);
  if (flow)
    for (const std::string& f : flow->unreported_lost_bodies_findings()) r.findings.push_back(f);
  const Fit* baseline = nullptr;
  for (const Fit& f : r.ranking) {
    if (f.label == "baseline") baseline = &f;
    r.evaluations += f.evaluations;
  }
  bool pinned_evidence = false;  // a candidate beat the baseline by the evidence level, but only at a range's end
  for (const Fit& f : r.ranking)
    if (const FittedValue* v = pinned_value(f, model.baseline()); v && f.delta_bic >= evidence_bic) {
      pinned_evidence = true;
      std::ostringstream t;
      t.precision(4);
      const bool interpolated = f.surrogate_chi2 < 0 && acts_on_flow(f);
      t << f.label << ": BIC better than the baseline by " << f.delta_bic
        << (interpolated ? " (on the interpolation between its DEM runs)" : "") << ", but only with " << v->name << " = "
        << v->value << " " << v->unit << ", the " << v->at_end << " end of its physical range (" << v->lo << " to " << v->hi
        << "): not named. The data ask for a value beyond what that physics allows, so what it absorbs may be physics "
           "the library lacks; if the range is too narrow for this process, widen it in the diagnose config.";
      r.findings.push_back(t.str());
    }
  for (const Fit& f : r.ranking) {
    std::ostringstream t;
    t.precision(4);
    if (unconfirmed(f) && f.surrogate_chi2 < 0)
      t << f.label << ": on the interpolation between its DEM runs chi^2 " << f.chi2 << ", BIC better by "
        << f.reference_gain << " than the best of " << f.reference << "'s DEM realisations (chi^2 " << realisations(f)
        << "), short of the evidence level " << evidence_bic << ": not run at its fitted value, not named; "
        << (std::min_element(f.reference_chi2.begin(), f.reference_chi2.end()) == f.reference_chi2.begin()
                ? "it does not clear that level even against " + f.reference + "'s own DEM runs."
                : f.reference + " on another of its DEM realisations fits about as well.");
    else if (const MechanismParameter* q = flow_at_zero(f); unconfirmed(f) && q)
      t << f.label << ": with " << q->name << " fitted at 0, on the baseline's machine, BIC better by " << f.reference_gain
        << " than " << f.reference << " (chi^2 " << realisations(f) << " on its DEM realisations), short of the evidence level "
        << evidence_bic << " plus their range " << f.reference_range << ": not named.";
    else if (unconfirmed(f))
      t << f.label << ": on DEM runs at its fitted value chi^2 " << f.chi2 << " (" << f.surrogate_chi2
        << " on the interpolation), BIC better by " << f.reference_gain << " than the best of " << f.reference
        << "'s DEM realisations (chi^2 " << realisations(f) << "), short of the evidence level "
        << evidence_bic << " plus their range " << f.reference_range
        << ": not named; what it fitted was within what another DEM realisation changes.";
    else if (interpolated_only(f) && f.delta_bic >= evidence_bic && !pinned_value(f, model.baseline()))
      t << f.label << ": BIC better than the baseline by " << f.delta_bic << " on the interpolation between its DEM "
        << "runs, but not run at its fitted value ("
        << (confirmed == kMostConfirmations ? "the " + std::to_string(kMostConfirmations) + " confirmations were spent on the candidates above it"
                                            : "the choice settled on " + top->label + " without it")
        << "): not named.";
    else if (!holds_on_realisations(f, evidence_bic))
      t << f.label << ": BIC better than the baseline by " << f.delta_bic << " on the tool's DEM runs, but by "
        << f.realisation_gain << " on one of the baseline machine's other sets of DEM seeds, its values kept (chi^2 on "
        << "its own and the others " << realisations_of(f) << "; the baseline's " << realisations(f)
        << "), short of the evidence level " << evidence_bic << ": not named. Its gain does not carry over to every "
        << "realisation of the same simulation, so it is not physics that the simulation lacks wherever it runs.";
    if (!t.str().empty()) r.findings.push_back(t.str());
  }
  for (const Fit& f : r.ranking)
    if (out(f) && f.delta_bic >= evidence_bic) r.turned_down.push_back(f.label);
  const bool evidence = top->label != "baseline" && top->delta_bic >= evidence_bic;
  Fit& chosen = r.ranking[(evidence ? top : baseline) - r.ranking.data()];
  if (config.dem_spread) add_dem_spread(chosen, model, r.real, config.rank, seed, log);
  r.best = chosen.label;
  r.after = compare(r.real, diagnoser.simulated(chosen.params), diagnoser.variance(), config.alpha);

  std::ostringstream s;
  s.precision(3);
  if (evidence) {
    s << "Best explanation: " << chosen.label << " (BIC better than the baseline by " << chosen.delta_bic
      << "), fitted " << values_of(chosen) << ".";
    r.findings.push_back(s.str());
    for (const Mechanism* m : chosen.mechanisms)
      r.findings.push_back("  " + m->name + " (" + to_string(m->acts_in) + "): " + m->physics);
    if (chosen.surrogate_chi2 >= 0) {
      std::ostringstream c;
      c.precision(4);
      c << "  fitted on the DEM runs made at that value (chi^2 " << chosen.chi2 << "; " << chosen.surrogate_chi2
        << " interpolated between the values run before), against " << chosen.reference << " on its own and on "
        << chosen.reference_chi2.size() - 1 << " other sets of DEM seeds (chi^2 " << realisations(chosen)
        << "; the best counts, and it had to win by the evidence level plus their range " << chosen.reference_range
        << "; it won by " << chosen.reference_gain << "). The errors of its values are the recordings' alone: each "
        << "value of a flow mechanism is DEM runs of its own, so there is no spread over the runs to add, and "
        << "what the DEM realisation puts into the value can be larger (docs/diagnosis.md)";
      r.findings.push_back(c.str());
    }
    if (!chosen.realisation_chi2.empty()) {
      std::ostringstream c;
      c.precision(4);
      c << "  replayed on the baseline machine's own and " << chosen.realisation_chi2.size() - 1
        << " other sets of DEM seeds, its values kept: chi^2 " << realisations_of(chosen) << " against the baseline's "
        << realisations(chosen) << " (each refitted there); it beat the baseline on each by " << chosen.realisation_gain
        << " in BIC or more";
      r.findings.push_back(c.str());
    }
  } else {
    // What the choice weighed against the evidence level: the candidate it ended on, or, where
    // that is the baseline, the best candidate still in the choice.
    const Fit* runner = top;
    for (const Fit& f : r.ranking)
      if (runner == baseline && f.label != "baseline" && !out(f)) runner = &f;
    const bool replay_evidence = std::any_of(r.ranking.begin(), r.ranking.end(), [&](const Fit& f) {
      return !holds_on_realisations(f, evidence_bic) && f.delta_bic >= evidence_bic;
    });
    s << (pinned_evidence   ? "No mechanism of the library explains the data within its physical range"
          : replay_evidence ? "No mechanism of the library explains the data on every DEM realisation of the baseline"
                            : "No mechanism of the library is needed")
      << ": ";
    if (runner == baseline)
      s << "no candidate inside its range is left to weigh against the baseline with its ordinary parameters refitted ("
        << values_of(*baseline) << ").";
    else
      s << "the best candidate still in the choice (" << runner->label << ") gains only " << runner->delta_bic
        << " in BIC over the baseline with its ordinary parameters refitted (" << values_of(*baseline)
        << "), below the evidence level " << evidence_bic << ".";
    r.findings.push_back(s.str());
    std::vector<std::string> undecided;
    for (const Fit& f : r.ranking)
      if (f.label != "baseline" && f.delta_bic >= evidence_bic && !pinned_value(f, model.baseline()) &&
          ((unconfirmed(f) && f.reference == "baseline") || !holds_on_realisations(f, evidence_bic)))
        undecided.push_back(f.label);
    if (!undecided.empty()) r.findings.push_back(undecided_finding(undecided, config.population_runs));
  }
  for (const Fit& f : r.ranking)
    if (&f != &chosen && f.label != "baseline" && !out(f) && std::abs(f.bic - chosen.bic) <= config.rank.tie_bic && evidence)
      r.equally_good.push_back(f.label);
  if (!r.equally_good.empty())
    r.findings.push_back("Equally good (within " + std::to_string(config.rank.tie_bic).substr(0, 4) +
                         " in BIC): " + joined(r.equally_good) + "; the data do not tell them apart.");
  if (r.after.significant > 0) {
    const bool check = flow && !acts_on_flow(chosen);  // a flow fit's own machine has no other realisations
    const int before_check = diagnoser.evaluations();
    if (check) r.z_other_dem_seeds = z_on_other_realisations(diagnoser, *flow, chosen, r.real);
    r.evaluations += diagnoser.evaluations() - before_check;
    const int other_sets = check ? static_cast<int>(flow->other_baselines().size()) : 0;
    for (const std::string& f : residual_findings(r.after, r.z_other_dem_seeds, other_sets, config.replication_z))
      r.findings.push_back(f);
    // The check may have made those realisations first: what their DEM runs lost is said here.
    if (check)
      for (const std::string& f : flow->unreported_lost_bodies_findings()) r.findings.push_back(f);
  }
  std::ostringstream fit;
  fit.precision(4);
  fit << "Fit: chi^2 " << r.before.chi2 << " before (baseline as configured), " << r.after.chi2 << " after ("
      << chosen.label << "), over the " << r.before.differences.size() << " observables compared (of "
      << r.real.size() << " recorded).";
  // Before and after are scored on the uncertainty replicates, the fits on the fit replicates:
  // two draws of the forward model's noise. A refit that moved little can read higher on the
  // draw it was not fitted on; say so, with the figures of the draw it was fitted on.
  if (r.after.chi2 > r.before.chi2) {
    const double fit_before = diagnoser.fit_chi2(model.baseline()), fit_after = chosen.chi2;
    fit << " After is above before: these are scored on the uncertainty replicates, the fit on other replicates"
        << " of the forward model, where it took chi^2 from " << fit_before << " to " << fit_after
        << (fit_after <= fit_before ? ". The rise is that noise, not a worse fit."
                                    : ". The fit did not lower it on its own replicates either.");
  }
  r.findings.push_back(fit.str());
  return r;
}

void write_report(const DiagnosisResult& r, const std::string& dir) {
  std::ofstream json(dir + "/report.json");
  if (!json) throw dem::ConfigError(dir + "/report.json: cannot be written");
  json << std::setprecision(8);
  auto quote = [](const std::string& t) {
    std::string o = "\"";
    for (char c : t) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return o + "\"";
  };
  // A JSON number, or null where it is not finite (JSON has no NaN); and an array of them.
  auto number = [](double x) {
    std::ostringstream a;
    a << std::setprecision(8);
    if (std::isfinite(x)) a << x;
    else a << "null";
    return a.str();
  };
  auto numbers = [&](const std::vector<double>& xs) {
    std::string a = "[";
    for (std::size_t k = 0; k < xs.size(); ++k) a += (k ? ", " : "") + number(xs[k]);
    return a + "]";
  };
  auto quoted = [&](const std::vector<std::string>& items) {
    std::vector<std::string> q;
    for (const std::string& i : items) q.push_back(quote(i));
    return joined(q);
  };
  json << "{\n  \"best\": " << quote(r.best) << ",\n  \"evaluations\": " << r.evaluations
       << ",\n  \"chi2_before\": " << r.before.chi2 << ",\n  \"chi2_after\": " << r.after.chi2
       << ",\n  \"equally_good\": [" << quoted(r.equally_good) << "],\n  \"untested\": [" << quoted(r.untested)
       << "],\n  \"not_run\": [" << quoted(r.not_run) << "],\n  \"turned_down\": [" << quoted(r.turned_down)
       << "],\n  \"findings\": [";
  for (std::size_t i = 0; i < r.findings.size(); ++i) json << (i ? ",\n    " : "\n    ") << quote(r.findings[i]);
  json << "],\n  \"observables\": [";
  for (std::size_t i = 0; i < r.before.differences.size(); ++i) {
    const Difference& b = r.before.differences[i];
    const Difference* a = nullptr;
    for (const Difference& d : r.after.differences)
      if (d.real.key() == b.real.key()) a = &d;
    json << (i ? ",\n    " : "\n    ") << "{\"setting\": " << quote(b.real.setting) << ", \"name\": " << quote(b.real.name)
         << ", \"unit\": " << quote(b.real.unit) << ", \"part\": " << quote(b.real.part) << ", \"x_lo_m\": " << b.real.x_lo
         << ", \"x_hi_m\": " << b.real.x_hi << ", \"real\": " << b.real.value << ", \"real_se\": " << b.real.se
         << ", \"baseline\": " << b.sim.value << ", \"baseline_se\": " << b.sim.se << ", \"z_baseline\": " << b.z
         << ", \"dof\": ";
    if (std::isfinite(b.dof)) json << b.dof;
    else json << "null";
    json << ", \"p_adjusted\": " << b.p_adjusted << ", \"significant\": " << (b.significant ? "true" : "false");
    if (a) json << ", \"best\": " << a->sim.value << ", \"best_se\": " << a->sim.se << ", \"z_best\": " << a->z;
    if (const auto z = r.z_other_dem_seeds.find(b.real.key()); z != r.z_other_dem_seeds.end()) {
      json << ", \"z_best_other_dem_seeds\": " << numbers(z->second);
    }
    json << "}";
  }
  json << "],\n  \"ranking\": [";
  for (std::size_t i = 0; i < r.ranking.size(); ++i) {
    const Fit& f = r.ranking[i];
    json << (i ? ",\n    " : "\n    ") << "{\"label\": " << quote(f.label) << ", \"delta_bic\": " << f.delta_bic
         << ", \"bic\": " << f.bic << ", \"chi2\": " << f.chi2 << ", \"parameters\": " << f.parameters << ", \"values\": [";
    for (std::size_t k = 0; k < f.values.size(); ++k) {
      const FittedValue& v = f.values[k];
      json << (k ? ", " : "") << "{\"name\": " << quote(v.name) << ", \"unit\": " << quote(v.unit)
           << ", \"value\": " << v.value << ", \"error\": " << v.error << ", \"dem_error\": ";
      if (v.dem_error >= 0) json << v.dem_error;
      else json << "null";
      json << ", \"at_end\": " << quote(v.at_end) << "}";
    }
    json << "]";
    // A flow candidate weighed against its reference's realisations: on its interpolation if it got no
    // DEM runs at its value, on those runs if it did (with its chi^2 on the interpolation before).
    if (f.screened || f.surrogate_chi2 >= 0)
      json << ", \"screened\": " << (f.screened ? "true" : "false") << ", \"reference\": " << quote(f.reference)
           << ", \"reference_gain\": " << f.reference_gain << ", \"reference_range\": " << f.reference_range;
    if (f.surrogate_chi2 >= 0) json << ", \"interpolated_chi2\": " << f.surrogate_chi2;
    // A candidate without a flow mechanism replayed on the baseline machine's realisations.
    if (!f.realisation_chi2.empty()) {
      json << ", \"realisation_chi2\": " << numbers(f.realisation_chi2) << ", \"baseline_realisation_chi2\": "
           << numbers(f.reference_chi2) << ", \"realisation_gain\": " << number(f.realisation_gain);
    }
    json << "}";
  }
  json << "]\n}\n";

  std::ofstream md(dir + "/report.md");
  md << std::setprecision(4) << "# Diagnosis: recordings against the baseline simulation\n\n";
  for (const std::string& f : r.findings) md << (f.rfind("  ", 0) == 0 ? "  - " + f.substr(2) : "- " + f) << '\n';
  md << "\n## Candidates (best first)\n\n| candidate | delta BIC | chi^2 | k | fitted |\n|---|---|---|---|---|\n";
  for (const Fit& f : r.ranking) {
    md << "| " << f.label << " | " << f.delta_bic << " | " << f.chi2 << " | " << f.parameters << " | ";
    md << values_of(f) << " |\n";
  }
  md << "\n## Observables (z = (recorded - simulated) / uncertainty)\n\n| setting | observable | recorded | baseline | z before | best | z after |\n|---|---|---|---|---|---|---|\n";
  for (const Difference& b : r.before.differences) {
    const Difference* a = nullptr;
    for (const Difference& d : r.after.differences)
      if (d.real.key() == b.real.key()) a = &d;
    md << "| " << b.real.setting << " | " << b.real.name;
    if (b.real.part == "roughness") md << " " << b.real.interval_text();
    md << " (" << b.real.unit << ") | " << b.real.value << " | " << b.sim.value << " | " << b.z << (b.significant ? " **" : "")
       << " | " << (a ? a->sim.value : NAN) << " | " << (a ? a->z : NAN) << (a && a->significant ? " **" : "") << " |\n";
  }
  md << "\n** : beyond the uncertainty after the Holm correction.\n";
}

}  // namespace vf::diagnose
