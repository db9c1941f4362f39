// Walls described in experiment YAML: which STL, its material, placement and motion.
#pragma once

#include <string>

#include "virtual_finishing/dem/simulation.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::dem {

struct WallConfig {
  std::string mesh_file;      // absolute or relative to the config file
  std::string material;
  MeshTransform transform;
  MeshMotion motion;
};

// Keys: mesh, material, scale (-, 1), translation ([m], 0), flip_normals (false),
// motion: {type: rest | rotation, axis ([-], z), axis_point ([m], 0), speed_rpm (min^-1),
// start_time (s, 0)}.
WallConfig parse_wall(const YamlReader& r);

// Loads the wall's STL and adds it; returns the wall id.
int add_wall(Simulation& sim, const WallConfig& wall);

// A flat rectangular plate at height z (normal +z), made of 2 x nx x ny triangles.
TriangleMesh make_plate(const std::string& name, double half_x, double half_y, double z, int nx = 1, int ny = 1);

}  // namespace vf::dem
