// Log-log least squares of the power law (power_law_fit.hpp).
#include "virtual_finishing/predict/power_law_fit.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace vf::predict {

PowerLawFit fit_power_law(const std::vector<std::pair<double, double>>& data) {
  const int n = static_cast<int>(data.size());
  if (n < 3) {
    throw std::invalid_argument("fit_power_law: " + std::to_string(n) +
                                " pairs given, at least 3 are needed for a fit with standard errors");
  }
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    const auto [intensity, dra] = data[i];
    if (!(intensity > 0.0) || !std::isfinite(intensity) || !(dra > 0.0) || !std::isfinite(dra)) {
      std::ostringstream s;
      s << "fit_power_law: pair " << i + 1 << " (I_c = " << intensity << " W/m^2, dRa = " << dra
        << " %): both must be finite and > 0 (the fit is in log-log space)";
      throw std::invalid_argument(s.str());
    }
    x[i] = std::log(intensity);
    y[i] = std::log(dra);
  }
  double xm = 0.0, ym = 0.0;
  for (int i = 0; i < n; ++i) xm += x[i] / n, ym += y[i] / n;
  double sxx = 0.0, sxy = 0.0;
  for (int i = 0; i < n; ++i) sxx += (x[i] - xm) * (x[i] - xm), sxy += (x[i] - xm) * (y[i] - ym);
  const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
  if (!(*xhi - *xlo > 1e-12)) throw std::invalid_argument("fit_power_law: all pairs have the same intensity");

  PowerLawFit f;
  f.pairs = n;
  f.exponent = sxy / sxx;
  const double ln_a = ym - f.exponent * xm;
  f.coefficient = std::exp(ln_a);
  double ssr = 0.0, ssr_percent = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = y[i] - ln_a - f.exponent * x[i];
    ssr += r * r;
    const double d = data[i].second - f.coefficient * std::pow(data[i].first, f.exponent);
    ssr_percent += d * d;
  }
  const double s2 = ssr / (n - 2);
  f.exponent_se = std::sqrt(s2 / sxx);
  f.coefficient_se = f.coefficient * std::sqrt(s2 * (1.0 / n + xm * xm / sxx));
  f.log_residual_rms = std::sqrt(ssr / n);
  f.residual_rms_percent = std::sqrt(ssr_percent / n);
  f.intensity_min = std::exp(*xlo);
  f.intensity_max = std::exp(*xhi);
  return f;
}

std::string power_law_config_yaml(const PowerLawFit& f, const std::string& source) {
  if (!(f.exponent > 0.0)) {
    std::ostringstream s;
    s << "the fitted exponent " << f.exponent << " is not > 0 (dRa would not rise with I_c): not usable as the model";
    throw std::invalid_argument(s.str());
  }
  std::ostringstream y;
  y << std::setprecision(8);
  y << "# Power law refitted by vf_fit_power_law from " << source << ": " << f.pairs << " pairs, residual rms "
    << f.residual_rms_percent << " % (dRa), " << f.log_residual_rms << " (ln dRa).\n"
    << "# Merge these keys into the predictor: section of config/predictor.yaml.\n"
    << "predictor:\n"
    << "  model: power_law\n"
    << "  coefficient: " << f.coefficient << "   # -, dRa[%] = coefficient * I_c^exponent (I_c in W/m^2), "
    << "standard error " << f.coefficient_se << "\n"
    << "  exponent: " << f.exponent << "   # -, > 0, standard error " << f.exponent_se << "\n"
    << "  fit_intensity_min: " << f.intensity_min << "   # W/m^2, smallest I_c of the fitted pairs\n"
    << "  fit_intensity_max: " << f.intensity_max << "   # W/m^2, largest I_c of the fitted pairs\n";
  return y.str();
}

}  // namespace vf::predict
