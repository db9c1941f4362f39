// Drop test (SPEC section 6): a sphere falls from h0 onto a flat plate; e = sqrt(h1 / h0)
// from the apex h1 of the rebound (heights of the sphere's lowest point above the plate).
#include <cmath>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

namespace vf::experiments {

using namespace vf::dem;

namespace {

// Runs one drop and returns the rebound height h1 (m).
double rebound_height(const ExperimentInput& in, int sphere_mat, int plate_mat, double radius, double h0) {
  Simulation sim(in.materials, in.settings);
  sim.set_logger(in.log);
  const double density = in.materials.material(sphere_mat).density;
  sim.add_body(solid_sphere(radius, density, sphere_mat, Vec3(0.0, 0.0, h0 + radius)));
  sim.add_wall(make_plate("plate", 4.0 * radius, 4.0 * radius, 0.0, 4, 4), plate_mat);
  sim.initialize();
  if (in.sink) in.sink->on_layout(sim, calibration_layout(sim, "sphere"));
  FrameClock frames(in.sink, in.sink_period);

  const double g = in.settings.gravity.norm();
  const double t_limit = 4.0 * std::sqrt(2.0 * h0 / g) + 0.1;
  bool touched = false, released = false;
  double apex = 0.0;
  while (sim.time() < t_limit) {
    sim.step();
    frames.tick(sim);
    const double z = sim.bodies().position[0].z() - radius;
    if (sim.wall_contact_count(0) > 0) {
      touched = true;
    } else if (touched) {
      released = true;
    }
    if (released) {
      apex = std::max(apex, z);
      if (sim.bodies().velocity[0].z() <= 0.0) return apex;
    }
  }
  throw ConfigError("drop_test: no rebound within " + std::to_string(t_limit) + " s (h0 = " + std::to_string(h0) + " m)");
}

}  // namespace

ExperimentResult run_drop_test(const ExperimentInput& in) {
  const YamlReader& p = in.params;
  p.only_keys({"sphere_material", "sphere_diameter", "plates", "heights"});
  const int sphere_mat = in.materials.id(p.text("sphere_material"));
  const double radius = 0.5 * p.positive("sphere_diameter");
  const YAML::Node plates = p.node()["plates"], heights = p.node()["heights"];
  if (!plates.IsSequence() || plates.size() == 0) p.fail("plates", "must list plate materials");
  if (!heights.IsSequence() || heights.size() == 0) p.fail("heights", "must list drop heights h0 in m");

  ExperimentResult r;
  r.experiment = "drop_test";
  for (const auto& plate : plates) {
    const std::string plate_name = plate.as<std::string>();
    const int plate_mat = in.materials.id(plate_name);
    for (const auto& h : heights) {
      const double h0 = h.as<double>();
      if (!(h0 > 0.0)) p.fail("heights", "drop heights must be > 0");
      const double h1 = rebound_height(in, sphere_mat, plate_mat, radius, h0);
      char label[128];
      std::snprintf(label, sizeof label, "%s on %s, h0 = %.3f m", p.text("sphere_material").c_str(),
                    plate_name.c_str(), h0);
      r.measurements.push_back({label, "restitution", in.materials.pair(sphere_mat, plate_mat).restitution,
                                std::sqrt(h1 / h0)});
    }
  }
  r.notes.push_back("e = sqrt(h1/h0); h1 is the rebound apex of the sphere's lowest point above the plate.");
  return r;
}

}  // namespace vf::experiments
