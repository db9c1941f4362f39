// Settings of the roughness predictor (config/predictor.yaml, section `predictor:`, SPEC 8 and 9).
// The defaults below are the documented defaults of that file; load validates every key.
#pragma once

#include <string>
#include <vector>

namespace vf::dem {
class YamlReader;
}

namespace vf::predict {

struct PredictorConfig {
  double cell_size = 0.001;                          // m, edge of a map cell
  std::vector<std::string> regions{"measured_face"}; // planar mesh regions that get a map
  std::string work = "loading";                      // "loading" (W_c over ds_n > 0) or "total" (whole contact)
  double sliding_work_weight = 0.0;                  // -, friction work added to W_c at this weight (0: SPEC 9)
  std::string model = "power_law";                   // prediction model (only "power_law" so far)
  double coefficient = 61.315;                       // -, dRa[%] = coefficient * I_c^exponent (SPEC 9)
  double exponent = 0.153;                           // -, > 0 (SPEC 9; misprinted negative in some copies)
  double ra0_um = 17.9;                              // um, roughness as built (SPEC 8)
  double max_dra_percent = 100.0;                    // %, dRa is capped here (100: Ra cannot go below 0)
  double fit_intensity_min = 1.9;                    // W/m^2, range the model was fitted on (SPEC 9);
  double fit_intensity_max = 9.5;                    //   outside it the prediction is flagged as extrapolated
  std::string profile_region = "measured_face";      // region whose x_w profile is written
  double plane_tolerance = 0.005;                    // m, how far from the region a contact point may lie
  double planarity_tolerance_deg = 1.0;              // deg, normals of a mapped region may differ this much
};

// Reads the keys of a `predictor:` map; unknown keys and bad values are refused with a
// ConfigError naming the file and the key. Missing keys keep the defaults above.
PredictorConfig parse_predictor_config(const vf::dem::YamlReader& section);
// Opens a file and reads its `predictor:` section (required).
PredictorConfig load_predictor_config(const std::string& yaml_path);

}  // namespace vf::predict
