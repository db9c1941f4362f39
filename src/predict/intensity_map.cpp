// Contact work and intensity per cell (intensity_map.hpp).
#include "virtual_finishing/predict/intensity_map.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace vf::predict {

IntensityMap::IntensityMap(SurfaceGrid grid, const PredictorConfig& c)
    : grid_(std::move(grid)),
      model_(c),
      use_total_(c.work == "total"),
      sliding_weight_(c.sliding_work_weight),
      plane_tolerance_(c.plane_tolerance),
      work_(grid_.cells(), 0.0),
      contacts_(grid_.cells(), 0) {}

bool IntensityMap::add(const SurfaceContact& c) {
  if (c.region != grid_.region()) {
    ++ignored_;
    return false;
  }
  const double w = (use_total_ ? c.work_total : c.work_loading) + sliding_weight_ * c.work_sliding;
  const int cell = std::isfinite(w) ? grid_.cell_of(c.point, plane_tolerance_) : -1;
  if (cell < 0) {
    ++off_surface_;
    return false;
  }
  work_[cell] += w;
  ++contacts_[cell];
  const double end = c.start_time + c.duration;
  if (accepted_ == 0) first_start_ = c.start_time, last_end_ = end;
  first_start_ = std::min(first_start_, c.start_time);
  last_end_ = std::max(last_end_, end);
  ++accepted_;
  return true;
}

void IntensityMap::clear() {
  std::fill(work_.begin(), work_.end(), 0.0);
  std::fill(contacts_.begin(), contacts_.end(), 0L);
  accepted_ = ignored_ = off_surface_ = 0;
  first_start_ = last_end_ = 0.0;
}

double IntensityMap::total_work() const { return std::accumulate(work_.begin(), work_.end(), 0.0); }

std::vector<double> IntensityMap::intensity(double interval) const {
  if (!(interval > 0.0) || !std::isfinite(interval)) {
    std::ostringstream s;
    s << "IntensityMap::intensity: the interval dt_c = " << interval << " s must be > 0";
    throw std::invalid_argument(s.str());
  }
  std::vector<double> ic(work_.size(), 0.0);
  const std::vector<double>& area = grid_.cell_areas();
  for (std::size_t i = 0; i < ic.size(); ++i)
    if (area[i] > 0.0) ic[i] = work_[i] / (interval * area[i]);
  return ic;
}

std::vector<double> IntensityMap::dra_percent(double interval) const {
  std::vector<double> dra = intensity(interval);
  for (double& d : dra) d = model_.dra_percent(d);
  return dra;
}

std::vector<IntensityMap> make_maps(const vf::dem::TriangleMesh& mesh, const PredictorConfig& c) {
  std::vector<IntensityMap> maps;
  for (const std::string& region : c.regions)
    maps.emplace_back(SurfaceGrid::from_region(mesh, region, c.cell_size, c.planarity_tolerance_deg), c);
  return maps;
}

}  // namespace vf::predict
