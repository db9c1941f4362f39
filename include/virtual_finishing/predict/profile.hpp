// The x_w profile of an intensity map (SPEC 8: roughness is measured along x_w across the face).
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/predict/intensity_map.hpp"
#include "virtual_finishing/predict/roughness_model.hpp"

namespace vf::predict {

struct ProfilePoint {
  double x_w = 0.0;            // m, centre of the column's part of the region, from the region's lower u edge
  double intensity = 0.0;      // W/m^2, area-weighted I_c over the column = column work / (dt_c column area)
  double dra_percent = 0.0;    // %, the model's dRa of that I_c
  double ra_um = 0.0;          // um, Ra0 (1 - dRa/100)
  long contacts = 0;           // contacts counted in the column
  double work = 0.0;           // J, contact work in the column
  double area = 0.0;           // m^2, the column's area
  FitRange range = FitRange::None;  // where I_c lies relative to the fitted range
};

// One point per grid column with area (columns along u; for a measured face u = x, so x_w is
// x + cube_edge/2). The column is averaged over v (the whole width of the face), then the model
// is applied to the mean I_c. std::invalid_argument when interval <= 0.
std::vector<ProfilePoint> x_w_profile(const IntensityMap& map, const RoughnessModel& model, double interval);

// Writes a CSV with the header
//   x_w_m,intensity_W_m2,dRa_percent,Ra_um,contacts,work_J,area_m2,fit_range
// fit_range is none (no work, dRa = 0), below or above (extrapolated) or inside the fitted range.
// Throws std::runtime_error when the file cannot be written.
void write_profile_csv(const std::string& path, const std::vector<ProfilePoint>& profile);

}  // namespace vf::predict
