#include "virtual_finishing/experiments/machine_setup.hpp"

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/fingerprint.hpp"
#include "virtual_finishing/dem/random.hpp"

namespace vf::experiments {

using namespace vf::dem;

namespace {

WorkpieceDrop parse_drop(const YamlReader& w, const YamlReader& pieces, const std::string& meshes_dir) {
  w.only_keys({"type", "position", "rpy_deg", "collision_radius"});
  WorkpieceDrop d;
  d.type = w.text("type");
  const char* section = d.type == "A" ? "variant_a" : d.type == "B" ? "variant_b" : d.type == "sensor" ? "force_sensor" : nullptr;
  if (!section) w.fail("type", "'" + d.type + "' is not a workpiece (A, B, sensor)");
  const YamlReader spec = d.type == "sensor" ? pieces.child("force_sensor") : pieces.child("workpiece").child(section);
  d.mesh_file = meshes_dir + "/" + spec.text("mesh_file");
  d.material = (d.type == "sensor" ? pieces.child("force_sensor") : pieces.child("workpiece")).text("material");
  d.position = w.vec3("position");
  const Vec3 rpy = w.vec3("rpy_deg", Vec3::Zero()) * (kPi / 180.0);
  d.orientation = Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                  Eigen::AngleAxisd(rpy.x(), Vec3::UnitX());
  d.collision_radius = w.in_range("collision_radius", 1e-4, 0.01, 0.002);
  return d;
}

// The largest distance of a clump's surface from its centre of mass (m).
double bounding_radius(const MediaShape& shape) {
  double r = 0.0;
  for (const SphereSpec& s : shape.spheres) r = std::max(r, s.offset.norm() + s.radius);
  return r;
}

}  // namespace

MachineSetup parse_machine_setup(const YamlReader& p) {
  p.only_keys({"machine", "meshes_dir", "media_file", "media", "media_mass", "disc_speed_rpm", "workpieces_file",
               "workpieces", "settle_time", "spin_up_time", "duration", "fill_cache", "seed", "layer_clearance",
               "pour_layers", "profile_bins", "profile_window", "progress_period"});
  MachineSetup s;
  const std::string machine_file = resolve_path(p.file(), p.text("machine"));
  const std::string meshes_dir = resolve_path(p.file(), p.text("meshes_dir"));
  const YamlReader machine = YamlReader::open(machine_file);
  const YamlReader bowl = machine.child("bowl"), disc = machine.child("disc");
  s.bowl.mesh_file = meshes_dir + "/" + bowl.text("mesh_file");
  s.bowl.material = "polyurethane";
  s.bowl_radius = 0.5 * bowl.positive("inner_diameter");
  s.wall_height = bowl.positive("wall_height");
  s.disc.mesh_file = meshes_dir + "/" + disc.text("mesh_file");
  s.disc.material = "polyurethane";
  s.disc.motion.axis = Vec3::UnitZ();

  s.media_file = resolve_path(p.file(), p.text("media_file"));
  s.media = p.text("media");
  s.media_mass = p.in_range("media_mass", 1e-3, 100.0, 30.0);
  s.disc_speed_rpm = p.in_range("disc_speed_rpm", 0.0, 400.0, 140.0);
  if (p.has("workpieces")) {
    const YamlReader pieces = YamlReader::open(resolve_path(p.file(), p.text("workpieces_file")));
    const YamlReader list = p.child("workpieces");
    for (std::size_t i = 0; i < list.size(); ++i) s.workpieces.push_back(parse_drop(list.item(i), pieces, meshes_dir));
  }
  s.settle_time = p.in_range("settle_time", 0.0, 100.0, 0.5);
  s.spin_up_time = p.in_range("spin_up_time", 0.0, 100.0, 1.0);
  s.duration = p.in_range("duration", 0.0, 1000.0, 1.0);
  s.fill_cache = p.text("fill_cache", "").empty() ? "" : resolve_path(p.file(), p.text("fill_cache"));
  s.seed = static_cast<unsigned long>(p.in_range("seed", 0, 4e9, 1));
  s.layer_clearance = p.in_range("layer_clearance", 0.0, 0.1, 0.002);
  s.pour_layers = p.whole("pour_layers", 1, 50, 1);
  s.profile_bins = p.whole("profile_bins", 1, 200, 10);
  s.profile_window = p.in_range("profile_window", 0.0, 1000.0, 0.5);
  s.progress_period = p.in_range("progress_period", 1e-3, 1000.0, 1.0);
  return s;
}

std::string fill_cache_key(const MachineSetup& s, const MediaShape& shape, int media_material,
                           const MaterialTable& materials, const Settings& settings, long count) {
  std::ostringstream physics;
  physics.precision(17);
  auto vec = [&](const Vec3& v) { physics << v.x() << ' ' << v.y() << ' ' << v.z() << ' '; };
  physics << "clump ";
  for (const SphereSpec& c : shape.spheres) {
    vec(c.offset);
    physics << c.radius << ' ';
  }
  physics << "volume " << shape.mass.volume << " moments ";
  vec(shape.mass.principal_moments);
  const Material& m = materials.material(media_material);
  physics << "material " << m.density << ' ' << m.youngs_modulus << ' ' << m.poisson_ratio << ' ';
  auto pair = [&](const std::string& name, int other) {
    const Material& o = materials.material(other);
    const PairParams& p = materials.pair(media_material, other);
    physics << name << ' ' << o.youngs_modulus << ' ' << o.poisson_ratio << ' ' << p.friction << ' ' << p.restitution
            << ' ' << p.stiffness << ' ' << p.rolling_friction << ' ';
  };
  pair("media", media_material);
  pair("bowl", materials.id(s.bowl.material));
  pair("disc", materials.id(s.disc.material));
  physics << "engine " << settings.stiffness_factor << ' ' << settings.timestep << ' ' << settings.timestep_fraction
          << ' ' << settings.mesh_merge_angle_deg << ' ';
  vec(settings.gravity);
  // Turned spheres end the pour at other orientations (the dynamics are the same); the flag is
  // written only when set, so that the keys of fills poured without it stay as they were, and
  // only for media of one centred sphere: a clump turns whatever the flag says.
  if (settings.sphere_orientation && orientation_acts_on_nothing(shape.spheres, shape.mass.principal_moments))
    physics << "turned spheres ";
  // Re-sorting the bodies in memory changes the pour by round-off: a fill poured without it (an
  // earlier engine) is poured again, as is one of spheres poured while a re-sort on the step
  // after a layer joined misplaced the bed's pair history (before the thirty-sixth session).
  if (settings.resort_steps > 0) {
    physics << "resort " << settings.resort_steps << ' ';
    if (shape.spheres.size() == 1) physics << "after joins ";
  }
  // Bodies lost over the wall are frozen instead of falling on (the thirty-eighth session).
  physics << "loss " << settings.loss_depth << ' ';
  physics << "fluid " << settings.fluid.density << ' ' << settings.fluid.viscosity << ' ' << settings.fluid.level << ' '
          << settings.fluid.wet_friction << ' ';
  physics << "pour " << s.settle_time << ' ' << s.layer_clearance << ' ' << s.bowl_radius << ' ' << s.wall_height << ' ';
  for (const WallConfig* w : {&s.bowl, &s.disc}) {
    physics << "mesh " << w->transform.scale << ' ' << w->transform.flip_normals << ' ';
    vec(w->transform.translation);
  }
  std::uint64_t h = fnv1a(physics.str());
  h = fnv1a(std::to_string(file_fingerprint(s.bowl.mesh_file)) + " " + std::to_string(file_fingerprint(s.disc.mesh_file)), h);

  std::ostringstream k;
  k << shape.params.name << " x" << count << " in " << std::filesystem::path(s.bowl.mesh_file).filename().string() << "+"
    << std::filesystem::path(s.disc.mesh_file).filename().string() << " seed " << s.seed;
  if (s.pour_layers != 1) k << " poured " << s.pour_layers << " layers at a time";
  k << " physics " << hex_text(h);
  return k.str();
}

std::string fill_file_name(const std::string& key) {
  std::string name;
  for (char c : key) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name + ".fill";
}

void pour_fill(Simulation& sim, const MediaShape& shape, int material, double density, int count, const MachineSetup& s,
               FrameSink* sink, double sink_period, const std::function<void(const std::string&)>& log) {
  // Layers on a square lattice of the clump's bounding diameter, inside the bowl.
  const double rb = bounding_radius(shape);
  const double spacing = 2.0 * rb + s.layer_clearance;
  const double reach = s.bowl_radius - rb - s.layer_clearance;
  std::vector<Eigen::Vector2d> sites;
  const int n = static_cast<int>(reach / spacing);
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i)
      if (std::hypot(i * spacing, j * spacing) <= reach) sites.emplace_back(i * spacing, j * spacing);
  const double g = sim.settings().gravity.norm();
  Random rng(s.seed);
  int added = 0;
  double next_frame = sim.time();
  while (added < count) {
    double top = 0.0;
    for (int b = 0; b < sim.bodies().size(); ++b) top = std::max(top, sim.bodies().position[b].z());
    const double z0 = std::max(top + spacing, s.disc.transform.translation.z() + 0.05 + rb);
    if (z0 + rb > s.wall_height)
      throw ConfigError("machine: the bed reaches the top of the bowl wall (" + std::to_string(s.wall_height) +
                        " m) before " + std::to_string(count) + " media bodies are in; reduce media_mass");
    // Near the top of the wall a batch holds fewer layers.
    int layers = 0;
    for (double z = z0; layers < s.pour_layers && added < count && z + rb <= s.wall_height; ++layers, z += spacing)
      for (std::size_t k = 0; k < sites.size() && added < count; ++k, ++added) {
        const Vec3 jitter(0.1 * s.layer_clearance * rng.uniform(-1, 1), 0.1 * s.layer_clearance * rng.uniform(-1, 1),
                          0.0);
        sim.add_body(make_media_body(shape, material, density, Vec3(sites[k].x(), sites[k].y(), z) + jitter,
                                     rng.orientation()));
      }
    sim.initialize();  // the first batch starts the run; later ones join it
    if (log) {
      char line[160];
      std::snprintf(line, sizeof line, "pouring: %d of %d bodies in, %d layer(s) from z = %.3f m, t = %.3f s", added,
                    count, layers, z0, sim.time());
      log(line);
    }
    // A batch of k layers, stacked one spacing apart, has fallen clear of the next batch's place
    // after dropping k + 1 spacings from rest (two for a single layer).
    const double t_next = sim.time() + std::sqrt(2.0 * (layers + 1) * spacing / g);
    while (sim.time() < t_next) {
      sim.step();
      if (sink && sim.time() >= next_frame) {
        sink->write(sim);
        next_frame += sink_period;
      }
    }
  }
}

}  // namespace vf::experiments
