// The prediction model of SPEC 9: roughness reduction dRa (%) from the contact intensity I_c (W/m^2).
#pragma once

#include <string>

#include "virtual_finishing/predict/predictor_config.hpp"

namespace vf::predict {

// Where an intensity lies relative to the range the model was fitted on.
enum class FitRange {
  None,    // I_c <= 0: no contact work, dRa = 0 (the power law runs through the origin)
  Below,   // 0 < I_c < fit_intensity_min: extrapolated
  Inside,  // fit_intensity_min <= I_c <= fit_intensity_max
  Above,   // I_c > fit_intensity_max: extrapolated
};
const char* to_string(FitRange r);  // "none", "below", "inside", "above"

class RoughnessModel {
 public:
  // model "power_law": dRa = coefficient * I_c^exponent. std::invalid_argument for another model.
  explicit RoughnessModel(const PredictorConfig& c);

  // dRa in %. I_c <= 0 (or NaN) gives 0: a cell without contact work keeps Ra0. Outside
  // the fitted range the law is extrapolated (see range()), and the result is capped at
  // max_dra_percent (100 %: Ra cannot go below 0).
  double dra_percent(double intensity) const;
  double ra_after_um(double intensity) const;  // Ra0 (1 - dRa/100), um
  FitRange range(double intensity) const;
  bool extrapolated(double intensity) const { return range(intensity) == FitRange::Below || range(intensity) == FitRange::Above; }

  const std::string& name() const { return model_; }
  double ra0_um() const { return ra0_um_; }
  double fit_intensity_min() const { return fit_min_; }
  double fit_intensity_max() const { return fit_max_; }

 private:
  std::string model_;
  double coefficient_, exponent_, ra0_um_, max_dra_, fit_min_, fit_max_;
};

}  // namespace vf::predict
