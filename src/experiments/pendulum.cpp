// Double pendulum (SPEC section 6): two spheres hang on strings side by side; sphere 1 is
// raised to h0 and released onto sphere 2 at rest; e = (sqrt(h2) - sqrt(h1)) / sqrt(h0) from
// the heights both reach after the impact. Strings are distance constraints to fixed pivots.
// When sphere 1 is the lighter one it bounces back, and its sqrt(h1) counts with a minus sign.
#include <cmath>
#include <cstdio>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

namespace vf::experiments {

using namespace vf::dem;

namespace {

struct Swing {
  double h1, h2;        // m, rise of sphere 1 and 2 above their rest heights after the impact
  bool rebounded;       // sphere 1 moved backwards after the impact
};

Swing swing(const ExperimentInput& in, int mat1, int mat2, double radius, double length, double h0) {
  Simulation sim(in.materials, in.settings);
  sim.set_logger(in.log);
  const Vec3 pivot1(-radius, 0.0, length), pivot2(radius, 0.0, length);
  const double theta0 = std::acos(1.0 - h0 / length);
  const Vec3 start1 = pivot1 + length * Vec3(-std::sin(theta0), 0.0, -std::cos(theta0));
  sim.add_body(solid_sphere(radius, in.materials.material(mat1).density, mat1, start1));
  sim.add_body(solid_sphere(radius, in.materials.material(mat2).density, mat2, Vec3(radius, 0.0, 0.0)));
  sim.add_constraint({0, pivot1, length});
  sim.add_constraint({1, pivot2, length});
  sim.initialize();
  if (in.sink) in.sink->on_layout(sim, calibration_layout(sim, "sphere"));
  FrameClock frames(in.sink, in.sink_period);

  const double g = in.settings.gravity.norm();
  const double quarter_period = 0.5 * kPi * std::sqrt(length / g);
  bool hit = false, apart = false;
  double t_apart = 0.0, top1 = 0.0, top2 = 0.0;
  bool rebounded = false;
  while (true) {
    sim.step();
    frames.tick(sim);
    const bool touching = sim.sphere_contact_count() > 0;
    if (touching) hit = true;
    if (hit && !touching && !apart) {
      apart = true;
      t_apart = sim.time();
      rebounded = sim.bodies().velocity[0].x() < 0.0;
    }
    if (apart) {
      top1 = std::max(top1, sim.bodies().position[0].z());
      top2 = std::max(top2, sim.bodies().position[1].z());
      // Both apexes are reached a quarter period after the impact; stop before they meet again.
      if (sim.time() - t_apart > 1.5 * quarter_period) break;
    }
    if (sim.time() > 4.0 * quarter_period + 1.0) throw ConfigError("pendulum: the spheres never collided");
  }
  return {top1, top2, rebounded};
}

}  // namespace

ExperimentResult run_pendulum(const ExperimentInput& in) {
  const YamlReader& p = in.params;
  p.only_keys({"pairs", "sphere_diameter", "string_length", "h0"});
  const double radius = 0.5 * p.positive("sphere_diameter");
  const double length = p.positive("string_length");
  const double h0 = p.positive("h0");
  if (h0 >= length) p.fail("h0", "must be below the string length");
  const YAML::Node pairs = p.node()["pairs"];
  if (!pairs.IsSequence() || pairs.size() == 0) p.fail("pairs", "must list [material 1, material 2] pairs");

  ExperimentResult r;
  r.experiment = "pendulum";
  for (const auto& pr : pairs) {
    if (!pr.IsSequence() || pr.size() != 2) p.fail("pairs", "each entry must be [material 1, material 2]");
    const std::string n1 = pr[0].as<std::string>(), n2 = pr[1].as<std::string>();
    const int m1 = in.materials.id(n1), m2 = in.materials.id(n2);
    const Swing s = swing(in, m1, m2, radius, length, h0);
    const double sign = s.rebounded ? -1.0 : 1.0;
    const double e = (std::sqrt(s.h2) - sign * std::sqrt(s.h1)) / std::sqrt(h0);
    char label[128];
    std::snprintf(label, sizeof label, "%s onto %s, h0 = %.3f m", n1.c_str(), n2.c_str(), h0);
    r.measurements.push_back({label, "restitution", in.materials.pair(m1, m2).restitution, e});
  }
  r.notes.push_back("e = (sqrt(h2) - sqrt(h1)) / sqrt(h0); sqrt(h1) changes sign when sphere 1 rebounds.");
  return r;
}

}  // namespace vf::experiments
