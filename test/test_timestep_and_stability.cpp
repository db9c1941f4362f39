// The critical timestep of SPEC section 5, refusal of a too-large configured timestep, and
// the run-time stability checks (overlap, speed, NaN) with messages that name the body.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>
#include <string>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;     // m
constexpr double kDensity = 2520.0;   // kg/m^3, ceramic
constexpr double kE = 77e9;           // Pa, ceramic
constexpr double kE_pu = 0.1e9;       // Pa, polyurethane

double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * std::pow(kRadius, 3); }
double hand_timestep(double m_eff, double k) { return 2.0 * kPi * std::sqrt(m_eff / k) / 20.0; }

// Ceramic-ceramic: k_i = f_k E L (L = diameter), in series; m* = m/2.
double ceramic_pair_timestep(double fk = 1e-3) {
  const double ki = fk * kE * 2.0 * kRadius;
  return hand_timestep(0.5 * sphere_mass(), ki * ki / (ki + ki));
}

// Ceramic sphere on a polyurethane wall: the wall contributes f_k E_wall L_particle; m* = m.
double ceramic_pu_wall_timestep(double fk = 1e-3) {
  const double kc = fk * kE * 2.0 * kRadius, kw = fk * kE_pu * 2.0 * kRadius;
  return hand_timestep(sphere_mass(), kc * kw / (kc + kw));
}

struct Table {
  MaterialTable t;
  int ceramic, pu;
};

// `cc_stiffness` > 0 overrides the ceramic-ceramic k_n (to take that pair out of the minimum).
Table make_table(double cc_stiffness = 0.0) {
  Table m;
  m.ceramic = m.t.add({"ceramic", kDensity, kE, 0.19});
  m.pu = m.t.add({"polyurethane", 1250, kE_pu, 0.45});
  m.t.set_pair(m.ceramic, m.ceramic, {0.41, 0.72, 0.0, cc_stiffness});
  m.t.set_pair(m.ceramic, m.pu, {0.93, 0.76, 0.0, 0.0});
  m.t.set_pair(m.pu, m.pu, {0.9, 0.7, 0.0, 0.0});
  return m;
}

Settings quiet(double timestep = 0.0) {
  Settings s;
  s.threads = 1;
  s.gravity = Vec3::Zero();
  s.timestep = timestep;
  return s;
}

void add_two_spheres(Simulation& sim, int material, double gap = 0.001) {
  sim.add_body(solid_sphere(kRadius, kDensity, material, Vec3(0, 0, 0)));
  sim.add_body(solid_sphere(kRadius, kDensity, material, Vec3(2 * kRadius + gap, 0, 0)));
}

// All numbers printed in a message.
std::vector<double> numbers_in(const std::string& text) {
  static const std::regex number(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  std::vector<double> out;
  for (std::sregex_iterator it(text.begin(), text.end(), number), end; it != end; ++it) out.push_back(std::stod(it->str()));
  return out;
}

bool mentions_number(const std::string& text, double value, double rel = 1e-5) {
  for (double x : numbers_in(text))
    if (std::abs(x - value) <= rel * std::abs(value)) return true;
  return false;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The first match of `pattern` in `text` (empty when there is none); `text` must outlive it.
std::smatch match(const std::string& text, const std::string& pattern) {
  std::smatch m;
  std::regex_search(text, m, std::regex(pattern));
  return m;
}

TEST(CriticalTimestep, CeramicPairMatchesHandComputation) {
  Table m = make_table();
  Simulation sim(m.t, quiet());
  add_two_spheres(sim, m.ceramic);
  sim.initialize();
  const double expected = ceramic_pair_timestep();
  EXPECT_NEAR(sim.timestep_limit().timestep / expected, 1.0, 1e-12);
  EXPECT_NEAR(sim.critical_timestep().timestep / expected, 1.0, 1e-12);
  EXPECT_TRUE(contains(sim.timestep_limit().pair, "ceramic-ceramic")) << sim.timestep_limit().pair;
  // timestep = 0 and timestep_fraction = 1 (defaults): the critical step itself.
  EXPECT_NEAR(sim.timestep() / expected, 1.0, 1e-12);
  // About 1.3e-5 s for 10 mm spheres at f_k = 1e-3.
  EXPECT_NEAR(expected, 1.30e-5, 0.01e-5);
}

TEST(CriticalTimestep, CeramicPolyurethaneWallPairMatchesHandComputation) {
  // Soft override of the ceramic pair so that the sphere-wall pair sets the limit.
  Table m = make_table(10.0);
  Simulation sim(m.t, quiet());
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0, 0.02)));
  sim.add_wall(make_plate("disc", 0.1, 0.1, 0.0), m.pu);
  sim.initialize();
  const double expected = ceramic_pu_wall_timestep();
  EXPECT_NEAR(sim.timestep_limit().timestep / expected, 1.0, 1e-12);
  EXPECT_TRUE(contains(sim.timestep_limit().pair, "ceramic-polyurethane")) << sim.timestep_limit().pair;
  EXPECT_TRUE(contains(sim.timestep_limit().pair, "wall")) << sim.timestep_limit().pair;
  // k_n = 998.7 N/m (SPEC 5: about 1.1e3 N/m), m* = m: dt = 3.61e-4 s.
  EXPECT_NEAR(expected, 3.61e-4, 0.01e-4);
}

TEST(CriticalTimestep, IsTheMinimumOverPairsAndScalesWithStiffnessFactor) {
  Table m = make_table();
  double limit_at_default_fk = 0.0;  // f_k = 1e-3
  {
    Simulation sim(m.t, quiet());
    add_two_spheres(sim, m.ceramic);
    sim.add_wall(make_plate("disc", 0.1, 0.1, -0.02), m.pu);
    sim.initialize();
    const double expected = std::min(ceramic_pair_timestep(), ceramic_pu_wall_timestep());
    EXPECT_NEAR(sim.timestep() / expected, 1.0, 1e-12);
    EXPECT_TRUE(contains(sim.timestep_limit().pair, "ceramic-ceramic"));
    limit_at_default_fk = sim.timestep_limit().timestep;
  }
  {
    Settings s = quiet();
    s.stiffness_factor = 1e-2;
    s.timestep_fraction = 0.25;
    Simulation sim(m.t, s);
    add_two_spheres(sim, m.ceramic);
    sim.initialize();
    EXPECT_NEAR(sim.timestep_limit().timestep / ceramic_pair_timestep(1e-2), 1.0, 1e-12);
    // Ten times the stiffness: sqrt(10) times shorter.
    EXPECT_NEAR(sim.timestep_limit().timestep * std::sqrt(10.0) / limit_at_default_fk, 1.0, 1e-12);
    EXPECT_NEAR(sim.timestep() / (0.25 * ceramic_pair_timestep(1e-2)), 1.0, 1e-12);
  }
}

TEST(CriticalTimestep, ConfiguredTimestepAboveLimitIsRefused) {
  Table m = make_table();
  const double limit = ceramic_pair_timestep();
  Simulation sim(m.t, quiet(1.01 * limit));
  add_two_spheres(sim, m.ceramic);
  try {
    sim.initialize();
    FAIL() << "a timestep above the critical one was accepted";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(contains(msg, "dem.timestep")) << msg;
    EXPECT_TRUE(mentions_number(msg, limit)) << msg << " (limit " << limit << ")";
    EXPECT_TRUE(mentions_number(msg, 1.01 * limit)) << msg;
    EXPECT_TRUE(contains(msg, "ceramic-ceramic")) << msg;
  }
}

TEST(CriticalTimestep, ConfiguredTimestepBelowLimitIsUsed) {
  Table m = make_table();
  const double dt = 0.99 * ceramic_pair_timestep();
  Simulation sim(m.t, quiet(dt));
  add_two_spheres(sim, m.ceramic);
  sim.initialize();
  EXPECT_EQ(sim.timestep(), dt);
  sim.step();
  EXPECT_EQ(sim.time(), dt);
}

// Runs until an InstabilityError; returns its message ("" if none within `steps`).
std::string run_until_unstable(Simulation& sim, int steps) {
  try {
    for (int i = 0; i < steps; ++i) sim.step();
  } catch (const InstabilityError& e) {
    return e.what();
  }
  return "";
}

TEST(Stability, OverlapBeyondLimitStopsTheRunNamingTheBody) {
  Table m = make_table();
  Simulation sim(m.t, quiet(0.99 * ceramic_pair_timestep()));
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.05, 0, 0)));  // a bystander
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0, 0)));
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.4 * 2 * kRadius, 0, 0)));  // 60 % overlap
  sim.initialize();
  const std::string msg = run_until_unstable(sim, 10);
  ASSERT_FALSE(msg.empty()) << "no InstabilityError";
  EXPECT_TRUE(contains(msg, "body 1")) << msg;
  EXPECT_TRUE(contains(msg, "body 2")) << msg;
  EXPECT_FALSE(contains(msg, "body 0")) << msg;
  EXPECT_TRUE(contains(msg, "max_overlap_fraction")) << msg;
  EXPECT_TRUE(contains(msg, "timestep")) << msg;
}

// The sensor's case in miniature: a sphere pressed into the soft disc by another body on top. The
// message names the wall, the force there and what pressed it in, so that the load is plain.
TEST(Stability, OverlapWithAWallNamesItsForceAndWhatPressedTheSphereIn) {
  Table m = make_table();
  Settings s = quiet(0.99 * ceramic_pair_timestep());
  s.max_overlap_fraction = 0.3;
  Simulation sim(m.t, s);
  sim.add_wall(make_plate("disc", 0.1, 0.1, 0.0), m.pu);
  const double z = kRadius - 0.4 * 2 * kRadius;   // 40 % of the size in the disc, the centre above it
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0, z)));
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0, z + 2 * kRadius - 1e-4)));  // on top
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.05, 0, kRadius)));  // a bystander on the disc
  sim.initialize();
  const std::string msg = run_until_unstable(sim, 10);
  ASSERT_FALSE(msg.empty()) << "no InstabilityError";
  EXPECT_TRUE(contains(msg, "between body 0 ")) << msg;
  // k_n = 998.7 N/m at 4 mm; the sphere on top presses with 0.1 mm of a ceramic pair's 3.85e5 N/m.
  const std::smatch wall = match(msg, "and wall disc \\(F_n = ([0-9.e+-]+) N\\)");
  ASSERT_FALSE(wall.empty()) << msg;
  EXPECT_NEAR(std::stod(wall[1]), 4.0, 0.4) << msg;
  const std::smatch top = match(msg, "the largest other forces on it: body 1 ([0-9.e+-]+) N");
  ASSERT_FALSE(top.empty()) << msg;
  EXPECT_NEAR(std::stod(top[1]), 38.5, 4.0) << msg;
  EXPECT_FALSE(contains(msg, "body 2")) << msg;
}

TEST(Stability, ExplodingOverlapExceedsMaxSpeedNamingTheBody) {
  // A timestep just under the limit with two spheres placed 40 % overlapping: the stored
  // energy throws them apart at ~40 m/s, above a max_speed of 10 m/s.
  Table m = make_table();
  Settings s = quiet(0.99 * ceramic_pair_timestep());
  s.max_speed = 10.0;
  Simulation sim(m.t, s);
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.05, 0, 0)));
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0, 0)));
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.6 * 2 * kRadius, 0, 0)));
  sim.initialize();
  const std::string msg = run_until_unstable(sim, 100);
  ASSERT_FALSE(msg.empty()) << "no InstabilityError";
  EXPECT_TRUE(contains(msg, "body 1")) << msg;
  EXPECT_TRUE(contains(msg, "dem.max_speed")) << msg;
  EXPECT_TRUE(contains(msg, "timestep")) << msg;
  EXPECT_TRUE(mentions_number(msg, sim.timestep())) << msg;

  // With the default max_speed (50 m/s) the same scene only separates, it is not an error.
  Simulation calm(m.t, quiet(0.99 * ceramic_pair_timestep()));
  calm.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0, 0)));
  calm.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.6 * 2 * kRadius, 0, 0)));
  calm.initialize();
  EXPECT_EQ(run_until_unstable(calm, 200), "");
  EXPECT_GT(calm.bodies().velocity[1].x(), 10.0);
}

TEST(Stability, FastBodyStopsTheRun) {
  Table m = make_table();
  Simulation sim(m.t, quiet());
  add_two_spheres(sim, m.ceramic, 0.05);
  BodySpec fast = solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0.05, 0));
  fast.velocity = Vec3(0, 0, 51.0);
  sim.add_body(fast);
  sim.initialize();
  const std::string msg = run_until_unstable(sim, 5);
  EXPECT_TRUE(contains(msg, "body 2")) << msg;
  EXPECT_TRUE(contains(msg, "dem.max_speed")) << msg;
  EXPECT_EQ(sim.steps(), 1);
}

TEST(Stability, NaNVelocityIsCaught) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Table m = make_table();
  {
    Simulation sim(m.t, quiet());
    add_two_spheres(sim, m.ceramic);
    BodySpec b = solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0.05, 0));
    b.velocity = Vec3(nan, 0, 0);
    sim.add_body(b);
    sim.initialize();
    const std::string msg = run_until_unstable(sim, 5);
    EXPECT_TRUE(contains(msg, "body 2")) << msg;
    EXPECT_EQ(sim.steps(), 1);
  }
  {
    // Appearing in the middle of a run, in the angular velocity of a body in contact.
    Settings s = quiet();
    s.gravity = Vec3(0, 0, -9.81);
    Simulation sim(m.t, s);
    sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.03, 0, kRadius)));
    sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0, 0, kRadius)));
    sim.add_wall(make_plate("disc", 0.1, 0.1, 0.0, 4, 4), m.pu);
    sim.initialize();
    EXPECT_EQ(run_until_unstable(sim, 100), "");
    sim.bodies().angular_velocity[1] = Vec3(0, nan, 0);
    const long before = sim.steps();
    const std::string msg = run_until_unstable(sim, 5);
    EXPECT_TRUE(contains(msg, "body 1")) << msg;
    EXPECT_EQ(sim.steps(), before + 1);
  }
}

}  // namespace
