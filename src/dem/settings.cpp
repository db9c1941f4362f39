#include "virtual_finishing/dem/settings.hpp"

#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::dem {

Settings parse_settings(const YamlReader& r, Settings s) {
  r.only_keys({"stiffness_factor", "timestep", "timestep_fraction", "gravity", "skin", "max_speed",
               "max_overlap_fraction", "mesh_merge_angle_deg", "threads", "sphere_orientation", "resort_steps", "loss_depth",
               "fluid"});
  s.stiffness_factor = r.positive("stiffness_factor", s.stiffness_factor);
  s.timestep = r.in_range("timestep", 0.0, 1.0, s.timestep);
  s.timestep_fraction = r.in_range("timestep_fraction", 1e-3, 1.0, s.timestep_fraction);
  s.gravity = r.vec3("gravity", s.gravity);
  s.skin = r.in_range("skin", 0.01, 2.0, s.skin);
  s.max_speed = r.positive("max_speed", s.max_speed);
  s.max_overlap_fraction = r.in_range("max_overlap_fraction", 0.01, 1.4, s.max_overlap_fraction);
  s.mesh_merge_angle_deg = r.in_range("mesh_merge_angle_deg", 0.0, 60.0, s.mesh_merge_angle_deg);
  s.threads = static_cast<int>(r.in_range("threads", 0, 256, s.threads));
  s.sphere_orientation = r.flag("sphere_orientation", s.sphere_orientation);
  s.resort_steps = r.whole("resort_steps", 0, 1000000000, s.resort_steps);
  s.loss_depth = r.in_range("loss_depth", 0.0, 100.0, s.loss_depth);
  if (r.has("fluid")) {
    const YamlReader f = r.child("fluid");
    f.only_keys({"density", "viscosity", "level", "wet_friction"});
    s.fluid.density = f.in_range("density", 0.0, 5000.0, s.fluid.density);
    s.fluid.viscosity = f.in_range("viscosity", 1e-6, 10.0, s.fluid.viscosity);
    s.fluid.level = f.in_range("level", -10.0, 10.0, s.fluid.level);
    s.fluid.wet_friction = f.in_range("wet_friction", 1e-3, 1.0, s.fluid.wet_friction);
  }
  return s;
}

Settings load_settings(const std::string& yaml_path, const Settings& base) {
  return parse_settings(YamlReader::open(yaml_path), base);
}

}  // namespace vf::dem
