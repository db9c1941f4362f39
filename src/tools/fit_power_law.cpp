// vf_fit_power_law: refits the SPEC 9 power law dRa[%] = a I_c^b from measured pairs.
//
//   vf_fit_power_law PAIRS.csv [--write-config OUT.yaml] [--config PREDICTOR.yaml]
//
// PAIRS.csv has a header naming the columns intensity_W_m2 and dRa_percent (others ignored).
// Prints a and b with their standard errors and a table of the pairs against the fit and the
// reference model (--config, else the built-in defaults of SPEC 9); pairs outside the reference
// model's fitted range are flagged, as the published law extrapolates there. --write-config
// writes a `predictor:` YAML snippet with the refitted model keys. Exit 0 on success, 1 on an
// error, 2 on bad usage.
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "virtual_finishing/predict/pairs_csv.hpp"
#include "virtual_finishing/predict/power_law_fit.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/predict/roughness_model.hpp"

using namespace vf::predict;

namespace {

int usage(const char* why) {
  std::cerr << "vf_fit_power_law: " << why << "\n"
            << "usage: vf_fit_power_law PAIRS.csv [--write-config OUT.yaml] [--config PREDICTOR.yaml]\n"
            << "  PAIRS.csv: header with columns intensity_W_m2 (I_c, W/m^2) and dRa_percent (%)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string pairs_path, out_path, config_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--write-config" || a == "--config") {
      if (i + 1 >= argc) return usage((a + " needs a file name").c_str());
      (a == "--config" ? config_path : out_path) = argv[++i];
    } else if (a == "-h" || a == "--help") {
      usage("refits dRa[%] = a I_c^b by least squares in log-log space");
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (pairs_path.empty()) {
      pairs_path = a;
    } else {
      return usage("more than one pairs file given");
    }
  }
  if (pairs_path.empty()) return usage("no pairs file given");

  try {
    const PredictorConfig reference = config_path.empty() ? PredictorConfig() : load_predictor_config(config_path);
    const RoughnessModel ref(reference);
    const PairsTable table = read_pairs_csv(pairs_path);
    if (table.pairs.size() < 3)
      throw std::runtime_error(pairs_path + ": " + std::to_string(table.pairs.size()) +
                               " pairs, at least 3 are needed for a fit with standard errors");
    const PowerLawFit fit = fit_power_law(table.pairs);

    std::printf("%d pairs from %s, I_c = %.4g .. %.4g W/m^2\n", fit.pairs, pairs_path.c_str(), fit.intensity_min,
                fit.intensity_max);
    std::printf("  coefficient a = %.6g +- %.3g (standard error)\n", fit.coefficient, fit.coefficient_se);
    std::printf("  exponent    b = %.6g +- %.3g (standard error)\n", fit.exponent, fit.exponent_se);
    std::printf("  residual rms %.3g %% (dRa), %.3g (ln dRa)\n", fit.residual_rms_percent, fit.log_residual_rms);
    std::printf("reference model (%s): dRa = %.6g I_c^%.6g, fitted on %.4g .. %.4g W/m^2\n",
                config_path.empty() ? "built-in defaults, SPEC 9" : config_path.c_str(), reference.coefficient,
                reference.exponent, reference.fit_intensity_min, reference.fit_intensity_max);
    std::printf("%6s %12s %10s %10s %12s  %s\n", "line", "I_c[W/m^2]", "dRa[%]", "fit[%]", "reference[%]",
                "reference range");
    int outside = 0;
    for (std::size_t k = 0; k < table.pairs.size(); ++k) {
      const auto [ic, dra] = table.pairs[k];
      const FitRange r = ref.range(ic);
      const bool extrapolated = ref.extrapolated(ic);
      outside += extrapolated;
      std::printf("%6d %12.5g %10.4g %10.4g %12.4g  %s%s\n", table.lines[k], ic, dra,
                  fit.coefficient * std::pow(ic, fit.exponent), ref.dra_percent(ic), to_string(r),
                  extrapolated ? " (extrapolated)" : "");
    }
    if (outside > 0)
      std::printf("note: %d of %d pairs lie outside the reference fitted range %.4g .. %.4g W/m^2, where the\n"
                  "      reference law is extrapolated (SPEC 9)\n",
                  outside, fit.pairs, reference.fit_intensity_min, reference.fit_intensity_max);
    if (fit.exponent <= 0.0)
      std::printf("warning: the exponent is not > 0: dRa does not rise with I_c in these pairs\n");

    if (!out_path.empty()) {
      const std::string yaml = power_law_config_yaml(fit, pairs_path);
      std::ofstream out(out_path);
      out << yaml;
      out.close();
      if (!out) throw std::runtime_error(out_path + ": cannot write the config snippet");
      std::printf("wrote %s\n", out_path.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "vf_fit_power_law: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
