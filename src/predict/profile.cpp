// x_w profile of a map and its CSV (profile.hpp).
#include "virtual_finishing/predict/profile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vf::predict {

std::vector<ProfilePoint> x_w_profile(const IntensityMap& map, const RoughnessModel& model, double interval) {
  if (!(interval > 0.0) || !std::isfinite(interval)) {
    std::ostringstream s;
    s << "x_w_profile: the interval dt_c = " << interval << " s must be > 0";
    throw std::invalid_argument(s.str());
  }
  const SurfaceGrid& g = map.grid();
  const std::vector<double> work = map.work();
  const std::vector<long> contacts = map.contacts();
  std::vector<ProfilePoint> profile;
  for (int c = 0; c < g.columns(); ++c) {
    ProfilePoint p;
    for (int r = 0; r < g.rows(); ++r) {
      p.area += g.cell_area(c, r);
      p.work += work[g.index(c, r)];
      p.contacts += contacts[g.index(c, r)];
    }
    if (!(p.area > 0.0)) continue;
    const double h = g.cell_size();
    p.x_w = 0.5 * (c * h + std::min((c + 1) * h, g.width()));
    p.intensity = p.work / (interval * p.area);
    p.dra_percent = model.dra_percent(p.intensity);
    p.ra_um = model.ra_after_um(p.intensity);
    p.range = model.range(p.intensity);
    profile.push_back(p);
  }
  return profile;
}

void write_profile_csv(const std::string& path, const std::vector<ProfilePoint>& profile) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write the profile CSV");
  f.precision(9);
  f << "x_w_m,intensity_W_m2,dRa_percent,Ra_um,contacts,work_J,area_m2,fit_range\n";
  for (const ProfilePoint& p : profile)
    f << p.x_w << ',' << p.intensity << ',' << p.dra_percent << ',' << p.ra_um << ',' << p.contacts << ',' << p.work
      << ',' << p.area << ',' << to_string(p.range) << '\n';
  f.close();
  if (!f) throw std::runtime_error(path + ": writing the profile CSV failed");
}

}  // namespace vf::predict
