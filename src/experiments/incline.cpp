// Inclined plane (SPEC section 6): three samples glued to an upper tray rest on three glued to
// a lower tray (or on a plate); the plane is tilted slowly until the upper tray slides, and
// mu = tan(alpha) at the onset. Tilting the plane is done by turning gravity about the x axis,
// which for rigid trays is the same experiment seen from the plane.
#include <cmath>
#include <cstdio>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

namespace vf::experiments {

using namespace vf::dem;

namespace {

struct InclineSetup {
  int sample_mat;
  double radius;         // m
  double spacing;        // m, side of the triangle of samples
  double tray_mass;      // kg, without samples and load
  double tilt_rate;      // rad/s
  double onset_speed;    // m/s, sliding speed that marks the onset
};

// Three sample offsets on an equilateral triangle of side `spacing`, centred on the origin.
std::vector<Vec3> triangle_offsets(double spacing) {
  const double rc = spacing / std::sqrt(3.0);
  std::vector<Vec3> o;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * kPi * k / 3.0 + 0.5 * kPi;
    o.emplace_back(rc * std::cos(a), rc * std::sin(a), 0.0);
  }
  return o;
}

// The tray with its samples as one rigid body; samples count as solid spheres, the tray and
// the load as mass shared between the sample positions.
BodySpec upper_tray(const InclineSetup& s, const MaterialTable& mats, double load) {
  BodySpec b;
  b.material = s.sample_mat;
  const double m_sample = mats.material(s.sample_mat).density * 4.0 / 3.0 * kPi * std::pow(s.radius, 3);
  b.mass = 3.0 * m_sample + s.tray_mass + load;
  b.stiffness_length = 2.0 * s.radius;
  Vec3 inertia = Vec3::Constant(3.0 * 0.4 * (b.mass / 3.0) * s.radius * s.radius);
  for (const Vec3& o : triangle_offsets(s.spacing)) {
    b.spheres.push_back({o, s.radius});
    inertia += (b.mass / 3.0) * Vec3(o.y() * o.y() + o.z() * o.z(), o.x() * o.x() + o.z() * o.z(),
                                     o.x() * o.x() + o.y() * o.y());
  }
  b.inertia = inertia;
  return b;
}

// Tilts until the tray slides; returns the tilt angle at the onset (rad).
double onset_angle(const ExperimentInput& in, const InclineSetup& s, int counter_mat, bool counter_is_tray,
                   double load) {
  Simulation sim(in.materials, in.settings);
  sim.set_logger(in.log);
  BodySpec tray = upper_tray(s, in.materials, load);
  const double g = in.settings.gravity.norm();
  const PairParams& pp = in.materials.pair(s.sample_mat, counter_mat);
  const double fk = in.settings.stiffness_factor, L = 2.0 * s.radius;
  const double e_s = in.materials.material(s.sample_mat).youngs_modulus;
  const double e_c = in.materials.material(counter_mat).youngs_modulus;
  const double k = pp.stiffness > 0.0 ? pp.stiffness : series_stiffness(fk * e_s * L, fk * e_c * L);
  // Start at the static overlap so the tray does not bounce.
  const double sink = tray.mass * g / 3.0 / k;
  if (counter_is_tray) {
    BodySpec lower;
    lower.fixed = true;
    lower.material = counter_mat;
    lower.stiffness_length = L;
    for (const Vec3& o : triangle_offsets(s.spacing)) lower.spheres.push_back({o, s.radius});
    lower.position = Vec3(0.0, 0.0, -(2.0 * s.radius - sink));
    tray.position = Vec3::Zero();
    sim.add_body(tray);
    sim.add_body(lower);
  } else {
    tray.position = Vec3::Zero();
    sim.add_body(tray);
    sim.add_wall(make_plate("plate", 10.0 * s.spacing, 10.0 * s.spacing, -(s.radius - sink), 4, 4), counter_mat);
  }
  sim.set_gravity(Vec3(0.0, 0.0, -g));
  sim.initialize();
  if (in.sink) in.sink->on_layout(sim, calibration_layout(sim, "sample"));
  FrameClock frames(in.sink, in.sink_period);

  const double alpha_max = 80.0 * kPi / 180.0;
  while (true) {
    const double alpha = s.tilt_rate * sim.time();
    if (alpha > alpha_max) throw ConfigError("incline: no sliding up to 80 deg");
    sim.set_gravity(Vec3(0.0, g * std::sin(alpha), -g * std::cos(alpha)));
    sim.step();
    frames.tick(sim);
    if (sim.bodies().velocity[0].y() > s.onset_speed) return alpha;
  }
}

}  // namespace

ExperimentResult run_incline(const ExperimentInput& in) {
  const YamlReader& p = in.params;
  p.only_keys({"sample_material", "sample_diameter", "sample_spacing", "tray_mass", "counterparts", "loads",
               "tilt_rate_deg_s", "onset_speed"});
  InclineSetup s;
  s.sample_mat = in.materials.id(p.text("sample_material"));
  s.radius = 0.5 * p.positive("sample_diameter");
  s.spacing = p.positive("sample_spacing");
  if (s.spacing <= 2.0 * s.radius) p.fail("sample_spacing", "must exceed the sample diameter");
  s.tray_mass = p.in_range("tray_mass", 0.0, 100.0, 0.02);
  s.tilt_rate = p.positive("tilt_rate_deg_s") * kPi / 180.0;
  s.onset_speed = p.positive("onset_speed", 1e-3);
  const YAML::Node counterparts = p.node()["counterparts"], loads = p.node()["loads"];
  if (!counterparts.IsSequence() || counterparts.size() == 0) p.fail("counterparts", "must list materials");
  if (!loads.IsSequence() || loads.size() == 0) p.fail("loads", "must list added masses in kg");

  ExperimentResult r;
  r.experiment = "incline";
  for (const auto& cp : counterparts) {
    // A counterpart of the sample material is a lower tray of samples; others are plates.
    const std::string name = cp.as<std::string>();
    const int mat = in.materials.id(name);
    const bool tray = mat == s.sample_mat;
    for (const auto& l : loads) {
      const double load = l.as<double>();
      if (load < 0.0) p.fail("loads", "added masses must be >= 0");
      const double alpha = onset_angle(in, s, mat, tray, load);
      char label[128];
      std::snprintf(label, sizeof label, "%s on %s %s, load %.3f kg", p.text("sample_material").c_str(),
                    name.c_str(), tray ? "samples" : "plate", load);
      r.measurements.push_back({label, "friction", in.materials.pair(s.sample_mat, mat).friction, std::tan(alpha)});
    }
  }
  r.notes.push_back("mu = tan(alpha) at the tilt where the upper tray starts sliding (speed above onset_speed).");
  return r;
}

}  // namespace vf::experiments
