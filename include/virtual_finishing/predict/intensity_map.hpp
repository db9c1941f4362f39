// Contact work per cell of a surface grid and the contact intensity I_c = sum W_c / (dt_c A_c)
// in W/m^2 with the predicted dRa (SPEC 9).
#pragma once

#include <vector>

#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/predict/roughness_model.hpp"
#include "virtual_finishing/predict/surface_contact.hpp"
#include "virtual_finishing/predict/surface_grid.hpp"

namespace vf::predict {

class IntensityMap {
 public:
  // Takes the work (`work: loading` or `total`), plane tolerance and model from the config.
  IntensityMap(SurfaceGrid grid, const PredictorConfig& c);

  // Adds a contact's work to the cell of its point. Contacts on other regions are counted in
  // ignored(); those on this region whose point is not within plane_tolerance of the surface,
  // or whose work is not finite, in off_surface(). Returns true when the work was added.
  bool add(const SurfaceContact& c);
  void clear();                            // forgets all contacts

  std::vector<double> work() const { return work_; }        // J per cell
  std::vector<long> contacts() const { return contacts_; }  // per cell
  double total_work() const;                                // J
  long accepted() const { return accepted_; }
  long ignored() const { return ignored_; }
  long off_surface() const { return off_surface_; }
  double first_start() const { return first_start_; }       // s, earliest start of an added contact (0 if none)
  double last_end() const { return last_end_; }             // s, latest end of an added contact (0 if none)

  // I_c per cell in W/m^2 for an interval dt_c (s, > 0, else std::invalid_argument); 0 where
  // the cell has no area.
  std::vector<double> intensity(double interval) const;
  // The model's dRa (%) per cell; 0 where the cell has no area or no work (see RoughnessModel).
  std::vector<double> dra_percent(double interval) const;

  const SurfaceGrid& grid() const { return grid_; }
  const RoughnessModel& model() const { return model_; }

 private:
  SurfaceGrid grid_;
  RoughnessModel model_;
  bool use_total_;
  double sliding_weight_;  // -, PredictorConfig::sliding_work_weight
  double plane_tolerance_;
  std::vector<double> work_;
  std::vector<long> contacts_;
  long accepted_ = 0, ignored_ = 0, off_surface_ = 0;
  double first_start_ = 0.0, last_end_ = 0.0;
};

// One map per region of config.regions on a workpiece mesh (in that order); ConfigError for a
// region the mesh lacks or that is not planar.
std::vector<IntensityMap> make_maps(const vf::dem::TriangleMesh& mesh, const PredictorConfig& c);

}  // namespace vf::predict
