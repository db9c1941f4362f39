// Bowl fill: media spheres dropped into the bowl from a jittered lattice while the disc turns;
// records how the bed forms and starts to circulate (the README's default experiment).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "virtual_finishing/dem/random.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

namespace vf::experiments {

using namespace vf::dem;

namespace {

struct FillRegion {
  double radius;    // m, lattice sites inside this radius from the axis
  double z_min;     // m, height of the first layer
  double spacing;   // m, lattice constant
  double jitter;    // m, largest random displacement of a site
  double speed;     // m/s, largest random initial speed component
};

std::vector<Vec3> lattice_sites(const FillRegion& f, int count, Random& rng) {
  std::vector<Vec3> sites;
  const int n = static_cast<int>(std::floor(f.radius / f.spacing));
  for (int layer = 0; static_cast<int>(sites.size()) < count; ++layer)
    for (int j = -n; j <= n && static_cast<int>(sites.size()) < count; ++j)
      for (int i = -n; i <= n && static_cast<int>(sites.size()) < count; ++i) {
        const Vec3 p(i * f.spacing, j * f.spacing, f.z_min + layer * f.spacing);
        if (p.head<2>().norm() > f.radius) continue;
        sites.push_back(p + f.jitter * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
      }
  return sites;
}

struct BedState {
  double kinetic_energy, mean_speed, mean_tangential_speed, mean_vertical_speed, com_height, max_height;
  double sphere_contacts_per_body;
  int escaped;   // bodies outside the bowl (below the disc or beyond the wall radius)
};

BedState measure(const Simulation& sim, double bowl_radius) {
  const BodyStore& b = sim.bodies();
  BedState s{sim.kinetic_energy(), 0, 0, 0, 0, -1e300, 0, 0};
  for (int i = 0; i < b.size(); ++i) {
    const Vec3& x = b.position[i];
    const Vec3& v = b.velocity[i];
    const Vec3 tangent = Vec3(-x.y(), x.x(), 0.0).normalized();
    s.mean_speed += v.norm();
    s.mean_tangential_speed += v.dot(tangent);
    s.mean_vertical_speed += v.z();
    s.com_height += x.z();
    s.max_height = std::max(s.max_height, x.z());
    if (x.z() < -0.01 || x.head<2>().norm() > bowl_radius) ++s.escaped;
  }
  const double n = b.size();
  s.mean_speed /= n;
  s.mean_tangential_speed /= n;
  s.mean_vertical_speed /= n;
  s.com_height /= n;
  s.sphere_contacts_per_body = 2.0 * sim.sphere_contact_count() / n;
  return s;
}

}  // namespace

ExperimentResult run_bowl_fill(const ExperimentInput& in) {
  const YamlReader& p = in.params;
  p.only_keys({"walls", "media_material", "media_diameter", "count", "seed", "fill", "duration", "bowl_radius"});
  Simulation sim(in.materials, in.settings);
  sim.set_logger(in.log);
  const YamlReader walls = p.child("walls");
  for (std::size_t i = 0; i < walls.size(); ++i) add_wall(sim, parse_wall(walls.item(i)));

  const int mat = in.materials.id(p.text("media_material"));
  const double radius = 0.5 * p.positive("media_diameter");
  const int count = static_cast<int>(p.in_range("count", 1, 1e6, 300));
  const YamlReader f = p.child("fill");
  f.only_keys({"radius", "z_min", "spacing", "jitter", "speed"});
  const FillRegion fill{f.positive("radius"), f.number("z_min"), f.positive("spacing"),
                        f.in_range("jitter", 0.0, 1.0, 0.0), f.in_range("speed", 0.0, 10.0, 0.0)};
  if (fill.spacing < 2.0 * (radius + fill.jitter)) f.fail("spacing", "must exceed the media diameter plus twice the jitter");
  const double duration = p.positive("duration");
  const double bowl_radius = p.positive("bowl_radius", 0.2);
  Random rng(static_cast<std::uint64_t>(p.number("seed", 1)));
  for (const Vec3& x : lattice_sites(fill, count, rng)) {
    BodySpec b = solid_sphere(radius, in.materials.material(mat).density, mat, x);
    b.velocity = fill.speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    sim.add_body(b);
  }
  sim.initialize();
  if (in.sink) {
    RunLayout layout = calibration_layout(sim, p.text("media_material"));
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const WallConfig w = parse_wall(walls.item(i));
      const std::string stem = std::filesystem::path(w.mesh_file).stem().string();
      layout.walls[i] = {w.motion.kind == MeshMotion::Kind::Rotation ? stem : "world", static_cast<int>(i), w.mesh_file};
    }
    in.sink->on_layout(sim, layout);
  }

  ExperimentResult r;
  r.experiment = "bowl_fill";
  char line[256];
  std::snprintf(line, sizeof line, "timestep %.4g s (critical %.4g s, set by %s); %d media spheres, %.3f kg",
                sim.timestep(), sim.timestep_limit().timestep, sim.timestep_limit().pair.c_str(), count,
                count * sim.bodies().mass[0]);
  r.notes.push_back(line);

  std::ofstream series;
  if (!in.output_dir.empty()) {
    series.open(in.output_dir + "/timeseries.csv");
    series << "time_s,kinetic_energy_J,mean_speed_m_s,mean_tangential_speed_m_s,mean_vertical_speed_m_s,"
              "com_height_m,max_height_m,sphere_contacts_per_body,escaped\n";
  }
  BedState s{};
  double next_frame = 0.0;
  while (sim.time() + 0.5 * sim.timestep() < duration) {
    sim.step();
    if (sim.time() + 0.5 * sim.timestep() >= next_frame) {
      next_frame += in.sink_period;
      s = measure(sim, bowl_radius);
      if (series.is_open())
        series << sim.time() << ',' << s.kinetic_energy << ',' << s.mean_speed << ',' << s.mean_tangential_speed << ','
               << s.mean_vertical_speed << ',' << s.com_height << ',' << s.max_height << ','
               << s.sphere_contacts_per_body << ',' << s.escaped << '\n';
      if (in.sink) in.sink->write(sim);
    }
  }
  s = measure(sim, bowl_radius);
  if (series.is_open()) r.files.push_back(in.output_dir + "/timeseries.csv");
  if (!in.output_dir.empty()) {
    const std::string state = in.output_dir + "/final_state.csv";
    std::ofstream out(state);
    out << "body,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s\n";
    for (int id = 0; id < sim.bodies().size(); ++id) {
      const int b = sim.body_index(id);
      const Vec3& x = sim.bodies().position[b];
      const Vec3& v = sim.bodies().velocity[b];
      out << id << ',' << x.x() << ',' << x.y() << ',' << x.z() << ',' << v.x() << ',' << v.y() << ',' << v.z() << '\n';
    }
    r.files.push_back(state);
  }
  std::snprintf(line, sizeof line,
                "after %.2f s: mean speed %.3f m/s, mean tangential speed %.3f m/s (disc sense +), "
                "centre of mass at z = %.1f mm, highest sphere z = %.1f mm, %.2f sphere contacts per sphere, "
                "%d spheres outside the bowl",
                sim.time(), s.mean_speed, s.mean_tangential_speed, 1e3 * s.com_height, 1e3 * s.max_height,
                s.sphere_contacts_per_body, s.escaped);
  r.notes.push_back(line);
  std::snprintf(line, sizeof line, "%ld steps, %d neighbour-list rebuilds", sim.steps(), sim.neighbors().rebuild_count());
  r.notes.push_back(line);
  return r;
}

}  // namespace vf::experiments
