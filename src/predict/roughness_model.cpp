// The dRa(I_c) model (roughness_model.hpp).
#include "virtual_finishing/predict/roughness_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vf::predict {

const char* to_string(FitRange r) {
  switch (r) {
    case FitRange::None: return "none";
    case FitRange::Below: return "below";
    case FitRange::Inside: return "inside";
    case FitRange::Above: return "above";
  }
  return "?";
}

RoughnessModel::RoughnessModel(const PredictorConfig& c)
    : model_(c.model),
      coefficient_(c.coefficient),
      exponent_(c.exponent),
      ra0_um_(c.ra0_um),
      max_dra_(c.max_dra_percent),
      fit_min_(c.fit_intensity_min),
      fit_max_(c.fit_intensity_max) {
  if (model_ != "power_law") throw std::invalid_argument("RoughnessModel: unknown model '" + model_ + "' (known: power_law)");
}

double RoughnessModel::dra_percent(double intensity) const {
  if (!(intensity > 0.0)) return 0.0;  // also NaN
  return std::min(max_dra_, coefficient_ * std::pow(intensity, exponent_));
}

double RoughnessModel::ra_after_um(double intensity) const { return ra0_um_ * (1.0 - dra_percent(intensity) / 100.0); }

FitRange RoughnessModel::range(double intensity) const {
  if (!(intensity > 0.0)) return FitRange::None;
  if (intensity < fit_min_) return FitRange::Below;
  if (intensity > fit_max_) return FitRange::Above;
  return FitRange::Inside;
}

}  // namespace vf::predict
