// The whole diagnosis of one set of recordings against one baseline: compare and locate, explain
// (rank the library's candidates), model (the winner's fitted parameters with uncertainties),
// and show (the fit before and after, per observable), written as report.json and report.md.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "virtual_finishing/diagnose/comparison.hpp"
#include "virtual_finishing/diagnose/diagnose_config.hpp"
#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/ranking.hpp"

namespace vf::diagnose {

struct DiagnosisResult {
  std::vector<Observable> real;
  Comparison before;               // the baseline as configured
  Comparison after;                // the best candidate, fitted
  std::vector<Fit> ranking;        // best first
  std::string best;                // label of the chosen candidate ("baseline": nothing is missing)
  std::vector<std::string> equally_good;  // other candidates within tie_bic of the best
  std::vector<std::string> untested;      // mechanisms acting only where nothing could be compared
  std::vector<std::string> not_run;       // flow mechanisms not fitted: no DEM runs could be made for them
  // Candidates that beat the baseline by the evidence level on their fit but were not named: pinned
  // to a range's end, flow candidates turned down by their screen or on their DEM runs or never run
  // at their fitted value, or candidates not holding on the baseline's other DEM realisations (the
  // findings say which, and why).
  std::vector<std::string> turned_down;
  // Where differences remained after the fit (and the chosen fit has no flow mechanism): z of the
  // chosen fit on each of the baseline machine's other sets of DEM seeds (its ordinary parameters
  // refitted there), by observable key; NaN (null in report.json) where a realisation does not
  // compare the observable. Empty otherwise.
  std::map<std::string, std::vector<double>> z_other_dem_seeds;
  std::vector<std::string> findings;      // sentences for the person reading the report
  int evaluations = 0;             // forward-model runs
};

// `explain` false: compare and locate only (no candidates are fitted; `after` is `before`).
// `flow` makes the DEM runs of the flow candidates (flow_models.hpp); without it they are not fitted.
DiagnosisResult diagnose(const ForwardModel& model, const std::vector<SettingData>& real, const DiagnoseConfig& config,
                         std::uint64_t seed, std::function<void(const std::string&)> log = nullptr, bool explain = true,
                         FlowModels* flow = nullptr);

// The findings on what remains after the fit (`after`'s significant differences). On a short run
// the DEM realisation is the largest uncertainty, and the variance a few DEM runs give can miss how
// far another realisation moves an observable: a difference is put down to physics the library
// lacks only where each of the `other_sets` other realisations that compares it (z_other, by
// observable key: z there, NaN where it does not compare it) reproduces it, at least
// `replication_z` standard errors the same way. Found beyond the Holm-corrected level on the
// tool's runs, it needs no such correction again to be reproduced. other_sets 0: the tool's runs alone.
std::vector<std::string> residual_findings(const Comparison& after, const std::map<std::string, std::vector<double>>& z_other,
                                           int other_sets, double replication_z);

// report.json and report.md in `dir`.
void write_report(const DiagnosisResult& r, const std::string& dir);

}  // namespace vf::diagnose
