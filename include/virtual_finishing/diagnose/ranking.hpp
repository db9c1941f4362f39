// Explain and model: every candidate (the baseline alone, each mechanism, pairs of the best
// mechanisms) gets its parameters fitted with the forward model in the loop, the ordinary
// parameters (stiffness factor, roughness-law coefficient) always fitted along, and the
// candidates are ranked by BIC = chi^2 + k ln(n), so a mechanism must buy its parameters.
//
// The search per parameter is a bracketing one: a coarse grid over the physical range, then
// golden-section steps around the best grid point. Every evaluation uses the same random numbers
// (common random numbers), so the objective is a deterministic function of the parameters and
// differences between candidates are not noise of the replay.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "virtual_finishing/diagnose/comparison.hpp"
#include "virtual_finishing/diagnose/flow_models.hpp"
#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/mechanisms.hpp"

namespace vf::diagnose {

struct RankSettings {
  int grid_points = 5;             // -, coarse grid over each mechanism parameter's range
  int refine_steps = 6;            // -, golden-section steps after the grid
  int nuisance_steps = 6;          // -, evaluations to fit an ordinary parameter (parabolic)
  double stiffness_scale_lo = 0.2, stiffness_scale_hi = 5;       // -, range of f_k / f_k baseline
  double coefficient_scale_lo = 0.5, coefficient_scale_hi = 2;   // -, range of the law's coefficient
  int fit_replicates = 2;          // -, simulation replicates per evaluation
  int uncertainty_replicates = 6;  // -, replicates for the simulation's uncertainty
  double evidence_bic = 10;        // -, BIC gain over the baseline needed to name a mechanism
  double tie_bic = 2;              // -, candidates within this of the best explain the data equally well
  int pair_top = 3;                // -, pairs are tried among this many best single mechanisms
  double simulation_variance_factor = 2;  // -, see simulation_variance()
};

struct FittedValue {
  std::string name, unit;
  double value = 0, error = 0;     // error: from the curvature of chi^2 (delta chi^2 = 1), at most hi - lo
  double lo = 0, hi = 0;           // the range searched
  // "lower" or "upper" when the fit ended at that end of the range: the data may ask for a value
  // beyond it, so the value is a limit, not an estimate, and the error is one-sided.
  std::string at_end;
  double dem_error = -1;           // the spread from the DEM realisation (dem_spread.hpp); < 0: not estimated
};

struct Fit {
  std::string label;               // "baseline", "hertz", "hertz + ringing"
  std::vector<const Mechanism*> mechanisms;  // into the library given to rank(): valid while it lives
  ModelParameters params;
  std::vector<FittedValue> values; // mechanism parameters, then the ordinary ones
  double chi2 = 0, chi2_force = 0, chi2_roughness = 0;
  int parameters = 0;              // k of the BIC
  double bic = 0;
  double delta_bic = 0;            // BIC(baseline) - BIC: > 0 is better than the baseline
  int evaluations = 0;             // forward-model runs spent on this fit
  // A flow candidate: the chi^2 of the surrogate at the fitted value before confirm() ran the DEM
  // there (< 0: not confirmed, or not a flow candidate). Once confirmed, delta_bic is taken against
  // the best of the baseline's DEM realisations (its own and the other sets of seeds), and the fit
  // is weighed against its reference: the same fit without its flow mechanism (the baseline for a
  // flow mechanism alone, the other mechanism for a pair), whose chi^2 on each realisation
  // (its own first), range over them, and the gain in BIC over the best of them are kept.
  double surrogate_chi2 = -1;
  // A flow candidate weighed against its reference on its surrogate score before any DEM runs at
  // its value (Diagnoser::screen): the reference's fields then hold that weighing, until confirm()
  // weighs it again on the DEM runs.
  bool screened = false;
  std::string reference;
  std::vector<double> reference_chi2;
  double reference_range = 0;
  double reference_gain = 0;
  // A candidate without a flow mechanism, replayed on the baseline machine's other DEM
  // realisations (Diagnoser::weigh_on_realisations): its chi^2 on each, its own first, its fitted values kept
  // and the ordinary parameters refitted; and the least of its BIC gains over the baseline on one
  // realisation (the baseline refitted there too). Empty and 0 until weighed so; reference and
  // reference_chi2 then name the baseline and hold its chi^2 on each realisation.
  std::vector<double> realisation_chi2;
  double realisation_gain = 0;
};

// Whether a flow candidate scored on DEM runs at its fitted value (Diagnoser::confirm) stays in the
// choice: it must beat the best of its reference's realisations by the evidence level plus their
// range. The candidate has one realisation at its value, and that one may be lucky by as much as
// the reference's realisations differ among themselves; against the best of them alone that luck
// would pass for a mechanism. A pair is weighed against its other mechanism alone: beating the
// baseline shows only what that mechanism explains. A fit screened on its surrogate score
// (Diagnoser::screen) and not confirmed must beat the best of them by the evidence level; the
// realisation's luck, their range, is left to its DEM runs. True for a fit neither screened nor
// confirmed.
bool survives_confirmation(const Fit& f, double evidence_bic);

// Whether a candidate replayed on the baseline machine's other DEM realisations
// (Diagnoser::weigh_on_realisations) beats the baseline on every one of them by the evidence level. Physics the
// simulation left out is missing from every realisation of it; a gain that one realisation's chance
// gives is not found on the others. True for a fit not weighed so.
bool holds_on_realisations(const Fit& f, double evidence_bic);

// The first mechanism parameter of `f` whose best value is an end of its physical range other than
// its value in `baseline` (the mechanism's null value), or nullptr. The search keeps an end itself
// only when no value inside the range fits better, so the data ask for a value beyond what the
// range calls physical: the value is the range's limit, not a measurement, and the candidate
// explains the data only with physics the range rules out. (FittedValue::at_end marks values
// within one uncertainty step of an end, which may still be estimates.)
const FittedValue* pinned_value(const Fit& f, const ModelParameters& baseline);

class Diagnoser {
 public:
  // `log` (optional) hears of every candidate fitted. `flow` (optional) makes the DEM runs of flow
  // candidates; without it they are not fitted (see not_run()).
  Diagnoser(const ForwardModel& model, std::vector<Observable> real, RankSettings settings, std::uint64_t seed,
            std::function<void(const std::string&)> log = nullptr, FlowModels* flow = nullptr);

  const SimulationVariance& variance() const { return variance_; }
  const std::vector<Observable>& real() const { return real_; }
  int observable_count() const { return n_; }

  Fit fit_baseline();
  Fit fit(const std::vector<const Mechanism*>& mechanisms);
  // Baseline, every single mechanism, pairs of the best; sorted by BIC (best first). A mechanism
  // that acts only on parts with no compared observable is not fitted: see untested().
  std::vector<Fit> rank(const std::vector<Mechanism>& library);
  // The mechanisms rank() left out: the data can neither show nor rule them out.
  const std::vector<const Mechanism*>& untested() const { return untested_; }
  // The flow mechanisms rank() did not fit: no DEM runs could be made for them (no FlowModels).
  const std::vector<const Mechanism*>& not_run() const { return not_run_; }
  // For a fit with a flow mechanism: runs the DEM at its fitted value and scores the fit there
  // (the ordinary parameters refitted), so that its chi^2 is one simulation's, not the surrogate's;
  // takes its delta BIC against the best of the baseline's DEM realisations (FlowModels), and its
  // reference's chi^2 on each realisation for survives_confirmation. Returns whether DEM runs were
  // made: a fit whose flow mechanisms are all at 0 is scored on the baseline's own runs.
  bool confirm(Fit& f);
  // For a fit with a flow mechanism, before confirm: weighs its surrogate score against its
  // reference's DEM realisations as confirm weighs its DEM runs (the baseline's other sets of seeds
  // are made if they are not yet), so that survives_confirmation can tell whether DEM runs at its
  // value are worth making. The interpolation is no bound on what those runs give (concealed fluid
  // drag 0.02 m, forty-fifth session: chi^2 58.1 interpolated, 34.1 on DEM runs at the fitted
  // value), so the screen asks only the evidence level over the best realisation.
  void screen(Fit& f);
  // For a fit without a flow mechanism: scores it on each of the baseline machine's other DEM
  // realisations (made if they are not yet), its mechanisms' fitted values kept and its ordinary
  // parameters refitted there, against the baseline refitted on the same realisation; sets
  // realisation_chi2 and realisation_gain for holds_on_realisations().
  void weigh_on_realisations(Fit& f);

  // The simulated observables of a fit (with the uncertainty replicates).
  std::vector<Observable> simulated(const ModelParameters& p) const;
  // The same on another DEM realisation of p's machine, p's ordinary parameters refitted there
  // first (as chi2_on scores it): what the fit gives where only the DEM stage's chance differs.
  std::vector<Observable> simulated_on(const ForwardModel& realisation, ModelParameters p);
  // chi^2 at p as the fits score it: on the fit replicates, each compared part on its own. Runs
  // the forward model once per compared part, and counts those runs as evaluations.
  double fit_chi2(const ModelParameters& p);
  // Forward-model runs spent so far (every fit's, and those of chi2_on, simulated_on, fit_chi2).
  int evaluations() const { return evaluations_; }

 private:
  struct Score {
    double force = 0, roughness = 0;
  };
  Score evaluate(const ModelParameters& p, bool force, bool roughness);
  // The forward model's observables at p, through the flow models where p sets a flow mechanism.
  std::vector<Observable> observe(const ModelParameters& p, int replicates, bool force, bool roughness, std::uint64_t seed,
                                  bool keep_noise = false) const;
  // Refits the ordinary parameters of f.params (to convergence, the mechanisms' values kept) and
  // sets f's chi^2; with `parameters` > 0 also its BIC against `base`.
  void score(Fit& f, const Fit& base, bool force, bool roughness, int parameters);
  // chi^2 at p, the ordinary parameters refitted, on another DEM realisation of its machine.
  double chi2_on(const ForwardModel& realisation, ModelParameters p);
  // One pass over the ordinary parameters from p, a first step of `step` (log f_k; the
  // coefficient's scale); returns the total chi^2 of the evaluated parts.
  double fit_ordinary(ModelParameters& p, bool force, bool roughness, Score& s, double step = kRefitStep);
  // Passes of fit_ordinary until neither part gains more than kConvergedChi2 (the force part
  // first: it depends on f_k alone, the profile on both); returns the total chi^2.
  double converge_ordinary(ModelParameters& p, bool force, bool roughness, Score& s, double first_step);
  static constexpr double kFirstFitStep = 0.35;   // from the configured values: 35 %
  static constexpr double kRefitStep = 0.15;      // from the baseline's values: 15 %
  static constexpr double kConvergedChi2 = 0.1;   // -, far below the ln n a parameter costs in the BIC
  static constexpr int kMaxOrdinaryPasses = 10;
  // Appends the fitted ordinary parameters of the compared parts to `values`; returns their count.
  int ordinary_values(const ModelParameters& p, std::vector<FittedValue>& values) const;

  const ForwardModel& model_;
  std::vector<Observable> real_;
  RankSettings settings_;
  std::uint64_t seed_;
  std::function<void(const std::string&)> log_;
  SimulationVariance variance_;
  int n_ = 0;
  // Whether any recorded force / roughness observable has a simulated one to be compared with. A
  // part without any has no ordinary parameter to fit (its value would be wherever the search
  // stopped) and none to count in the BIC.
  bool force_compared_ = false, roughness_compared_ = false;
  std::vector<const Mechanism*> untested_, not_run_;
  FlowModels* flow_ = nullptr;
  const ForwardModel* realisation_ = nullptr;  // while set, observe() uses it (chi2_on, simulated_on)
  // Sets realisation_ for its lifetime, also when a refit on it throws.
  struct On {
    On(Diagnoser& d, const ForwardModel& realisation) : d_(d) { d_.realisation_ = &realisation; }
    ~On() { d_.realisation_ = nullptr; }
    On(const On&) = delete;
    On& operator=(const On&) = delete;
    Diagnoser& d_;
  };
  // A flow fit's reference: the same fit without its flow mechanism (the baseline for a flow
  // mechanism alone, or for no mechanisms; the baseline is also what weigh_on_realisations weighs
  // the other candidates against), and its chi^2 on each of the baseline machine's DEM
  // realisations, its own first (the ordinary parameters refitted on each). Made once per
  // reference (reference_of, given the fit's mechanisms).
  struct Reference {
    Fit fit;
    std::vector<double> chi2;
  };
  const Reference& reference_of(const std::vector<const Mechanism*>& mechanisms);
  // Sets f's reference fields from reference_of(f.mechanisms) and f's BIC.
  void weigh_against_reference(Fit& f);
  std::map<std::string, Reference> references_;  // by the reference's label
  std::vector<const Mechanism*> flow_mechanisms_;  // those of the candidates fitted so far
  int evaluations_ = 0;
  bool have_baseline_ = false;
  Fit baseline_;
};

}  // namespace vf::diagnose
