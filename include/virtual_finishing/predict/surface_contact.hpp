// A contact as the predictor sees it: one ended media contact on a workpiece surface.
#pragma once

#include <string>

#include "virtual_finishing/dem/types.hpp"

namespace vf::predict {

struct SurfaceContact {
  std::string region;                                 // mesh region of the touched triangle
  vf::dem::Vec3 point = vf::dem::Vec3::Zero();        // m, in the workpiece's body frame
  double work_loading = 0.0;                          // J, W_c = integral of F_n ds_n over ds_n > 0
  double work_total = 0.0;                            // J, integral of F_n ds_n over the whole contact
  double work_sliding = 0.0;                          // J, integral of |F_t| |slip velocity| dt (friction work)
  double start_time = 0.0;                            // s
  double duration = 0.0;                              // s
};

}  // namespace vf::predict
