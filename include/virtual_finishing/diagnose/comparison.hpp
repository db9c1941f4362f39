// Compare and locate: every observable of the recordings against the simulation's, with the
// uncertainty of both, and the differences that stand beyond it after correcting for the number
// of comparisons made (Holm's step-down procedure on two-sided p-values of Student's t: the
// variances are estimated from a few measurements and DEM runs).
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "virtual_finishing/diagnose/observables.hpp"

namespace vf::diagnose {

// Variance (squared standard error) of the simulated value of each observable, by key. The few
// DEM runs of one setting give a rough estimate, so it is pooled over the settings (the same
// observable has one variance) and, for the dRa profile, over its intervals (an interval that
// spreads more than that pool keeps its own), and counted `factor` times: a
// recording differs from a finite simulation also by the simulation's model discrepancy, taken
// to be of the same order (config: locate.simulation_variance_factor). The degrees of freedom are
// those of the estimate used (the factor adds none).
struct EstimatedVariance {
  double variance = 0;   // squared unit of the observable
  double dof = INFINITY;
};
using SimulationVariance = std::map<std::string, EstimatedVariance>;

// The observables by key (pointers into `obs`).
std::map<std::string, const Observable*> by_key(const std::vector<Observable>& obs);

SimulationVariance simulation_variance(const std::vector<Observable>& sim, double factor);

struct Difference {
  Observable real, sim;
  double z = 0;              // (real - sim) / sqrt(se_real^2 + var_sim)
  double dof = INFINITY;     // Welch-Satterthwaite degrees of freedom of that variance
  double p = 1;              // two-sided, of Student's t with dof
  double p_adjusted = 1;     // Holm, over all differences of the comparison
  double effect_size = 0;    // (real - sim) / scatter of one real measurement
  bool significant = false;  // p_adjusted < alpha
};

struct Comparison {
  std::vector<Difference> differences;   // in the order of the real observables
  double chi2 = 0;                       // sum of z^2
  int significant = 0;
};

// Matches observables by key; an observable without a partner is left out.
Comparison compare(const std::vector<Observable>& real, const std::vector<Observable>& sim,
                   const SimulationVariance& variance, double alpha);

// sum of z^2 over the observables of `part` ("" = all) that both sides have.
double chi_square(const std::vector<Observable>& real, const std::vector<Observable>& sim,
                  const SimulationVariance& variance, const std::string& part);

}  // namespace vf::diagnose
