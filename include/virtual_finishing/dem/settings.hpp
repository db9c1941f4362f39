// Engine settings (config/dem.yaml). Defaults documented there; validated at load.
#pragma once

#include <string>

#include "virtual_finishing/dem/process_fluid.hpp"
#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

struct Settings {
  double stiffness_factor = 1.0e-3;   // f_k, -
  double timestep = 0.0;              // s; 0 = timestep_fraction x the critical timestep of SPEC section 5
  double timestep_fraction = 1.0;     // -, (0, 1]; used when timestep = 0
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  // m/s^2
  double skin = 0.25;                 // neighbour-list skin as a fraction of the largest sphere diameter
  double max_speed = 50.0;            // m/s; a faster body stops the run
  double max_overlap_fraction = 0.5;  // of the smaller body size (stiffness length L); more stops the run
                                      //   (at most 1.4: Simulation::wall_hold_depth)
  double mesh_merge_angle_deg = 15.0; // wall contacts of one sphere closer in normal are one contact
  int threads = 0;                    // OpenMP threads, 0 = all cores
  // Turn centred spheres (bodies whose orientation acts on nothing) as they spin. Off, they keep
  // the orientation they were added with, as spheres do in LIGGGHTS; the dynamics are the same
  // to the bit either way.
  bool sphere_orientation = false;
  // Steps between re-sorts of the interchangeable bodies in memory into the neighbour grid's
  // cell order (body_order.cpp, Simulation::body_index; 0: never): a flowing bed loses the
  // order it was added in.
  int resort_steps = 2000;
  // A body that falls, all of it, this far below the lowest point of the machine walls has left
  // the machine (thrown over the bowl's rim): it is frozen there and counted as lost
  // (lost_bodies.cpp). 0: never.
  double loss_depth = 0.1;            // m
  ProcessFluid fluid;                 // none by default (density 0)
};

class YamlReader;

// Reads the keys of a `dem:` map; unknown or out-of-range keys are refused with a message
// naming the file and the key. Missing keys keep the values in `base`.
Settings parse_settings(const YamlReader& reader, Settings base = Settings());
Settings load_settings(const std::string& yaml_path, const Settings& base = Settings());

}  // namespace vf::dem
