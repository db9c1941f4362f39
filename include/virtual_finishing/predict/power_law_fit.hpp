// Refitting the SPEC 9 power law dRa[%] = a I_c^b from measured pairs (I_c, dRa).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vf::predict {

struct PowerLawFit {
  double coefficient = 0.0, exponent = 0.0;         // a (-), b (-)
  double coefficient_se = 0.0, exponent_se = 0.0;   // standard errors (a's by the delta method from ln a's)
  double residual_rms_percent = 0.0;                // rms of dRa - a I^b, percentage points
  double log_residual_rms = 0.0;                    // rms of ln dRa - ln(a I^b), the fitted residual
  double intensity_min = 0.0, intensity_max = 0.0;  // W/m^2, range of the pairs (the fit's valid range)
  int pairs = 0;
};

// Least squares of ln dRa = ln a + b ln I_c (a power law through the origin). Standard errors
// from the residual variance with n - 2 degrees of freedom. Throws std::invalid_argument for
// fewer than 3 pairs, a value that is not finite and > 0 (naming the pair), or pairs that all
// have the same intensity.
PowerLawFit fit_power_law(const std::vector<std::pair<double, double>>& intensity_dra);

// A `predictor:` YAML snippet with the model keys of a fit (model, coefficient, exponent,
// fit_intensity_min/max), commented with the standard errors and `source`; loadable by
// load_predictor_config (the other keys keep their defaults). std::invalid_argument when the
// fit cannot be used as the model (exponent <= 0).
std::string power_law_config_yaml(const PowerLawFit& fit, const std::string& source);

}  // namespace vf::predict
