// Statics of a settled pile (the floor carries exactly the weight) and the kinematics of a
// ball on a rotating disc (carried round, rolls without slipping, orbits at 2/7 of the disc
// speed: the classic turntable result for a solid sphere).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;
constexpr double kDensity = 2520.0;
constexpr double kG = 9.81;

double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius; }

// A vertical side wall through `centre` facing `inward`, `half` wide and `height` high (from z = 0).
TriangleMesh side_wall(const std::string& name, const Vec3& centre, const Vec3& inward, double half, double height) {
  const Vec3 n = inward.normalized();
  const Vec3 u = Vec3::UnitZ().cross(n);  // horizontal, u x z = n... checked below
  std::vector<Vec3> p = {centre - half * u, centre + half * u, centre + half * u + height * Vec3::UnitZ(),
                         centre - half * u + height * Vec3::UnitZ()};
  TriangleMesh m = make_mesh(name, p, {{0, 1, 2}, {0, 2, 3}});
  if (m.normals[0].dot(n) < 0) m = make_mesh(name, p, {{0, 2, 1}, {0, 3, 2}});
  EXPECT_GT(m.normals[0].dot(n), 0.999);
  return m;
}

TEST(Pile, SettledPileOnFrictionlessSideWallsLoadsFloorWithItsWeight) {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  const int fl = t.add({"floor", 7800, 210e9, 0.3});
  const int sw = t.add({"side", 7800, 210e9, 0.3});
  t.set_pair(c, c, {0.41, 0.72, 0.0, 0.0});  // SPEC 4, media-media
  t.set_pair(c, fl, {0.5, 0.5, 0.0, 0.0});   // floor with friction
  t.set_pair(c, sw, {0.0, 0.5, 0.0, 0.0});   // side walls frictionless: they carry no weight
  for (int a : {fl, sw})
    for (int b : {fl, sw}) t.set_pair(a, b, {0.5, 0.5, 0.0, 0.0});
  Settings s;
  s.threads = 1;
  Simulation sim(t, s);

  // 123 spheres in a 52 mm square box, stacked body-centred: layers of 5 x 5 (pitch 10.4 mm)
  // and 4 x 4 in their hollows, 6 layers, each set down 0.15 mm above its resting height, with
  // a little horizontal jitter. The outer spheres lean on the side walls.
  const double half = 0.026, pitch = 0.0104, gap = 0.00015;
  const double rise = std::sqrt(4.0 * kRadius * kRadius - 0.5 * pitch * pitch) + gap;
  std::mt19937 rng(42u);
  std::uniform_real_distribution<double> jitter(-0.00005, 0.00005);
  for (int k = 0; k < 6; ++k) {
    const int m = k % 2 == 0 ? 5 : 4;
    const double offset = k % 2 == 0 ? 0.5 : 1.0;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const double x = -half + pitch * (i + offset) + jitter(rng);
        const double y = -half + pitch * (j + offset) + jitter(rng);
        sim.add_body(solid_sphere(kRadius, kDensity, c, Vec3(x, y, kRadius + gap + rise * k)));
      }
  }
  const int floor = sim.add_wall(make_plate("floor", half + 0.005, half + 0.005, 0.0, 6, 6), fl);
  for (const Vec3& nrm : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)})
    sim.add_wall(side_wall("side", -half * nrm, nrm, half + 0.005, 0.08), sw);
  sim.initialize();

  const int n = sim.bodies().size();
  const double weight = n * sphere_mass() * kG;
  // Settle (about 0.1 s): until the kinetic energy is a tiny fraction of the weight x radius.
  // (Not zero: a corner sphere held by one frictional contact and two frictionless walls can go
  // on twisting about that contact's normal, which nothing in the contact law resists.)
  const double ke_settled = 1e-5 * weight * kRadius;
  while (sim.time() < 0.4) {
    sim.run_until(sim.time() + 0.01);
    if (sim.time() > 0.1 && sim.kinetic_energy() < ke_settled) break;
  }
  ASSERT_LT(sim.kinetic_energy(), ke_settled) << "the pile did not settle by t = " << sim.time();
  for (int b = 0; b < n; ++b) ASSERT_LT(sim.bodies().velocity[b].norm(), 1e-3) << "body " << b;
  // The pile is in contact, not levitating or exploding.
  EXPECT_GT(sim.sphere_contact_count(), n);
  for (int b = 0; b < n; ++b) ASSERT_GT(sim.bodies().position[b].z(), 0.0) << "body " << b;

  const Vec3 load = sim.wall_load(floor);
  EXPECT_NEAR(-load.z() / weight, 1.0, 0.005);
  // Horizontal floor friction is in balance with nothing but itself: it is small.
  EXPECT_LT(load.head<2>().norm(), 0.01 * weight);
  // The side walls carry no vertical load (frictionless, vertical).
  for (int w = 1; w <= 4; ++w) EXPECT_LT(std::abs(sim.wall_load(w).z()), 1e-9 * weight) << "wall " << w;
}

// A ball on a large horizontal disc rotating about z at 60 min^-1.
struct Turntable {
  static constexpr double kRpm = 60.0;
  static constexpr double kOrbitRadius = 0.05;
  double omega = kRpm * 2.0 * kPi / 60.0;

  Simulation make(const Vec3& velocity, const Vec3& spin) const {
    MaterialTable t;
    const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
    const int d = t.add({"disc", 7800, 210e9, 0.3});
    // One ball: the ceramic pair never acts, so its stiffness does not limit the step.
    t.set_pair(c, c, {0.41, 0.72, 0.0, 100.0});
    // Stiff-ish disc (k_n = 5e4 N/m: static sink 0.26 um), high friction for a short slip phase.
    t.set_pair(c, d, {0.9, 0.5, 0.0, 5.0e4});
    t.set_pair(d, d, {0.5, 0.5, 0.0, 0.0});
    Settings s;
    s.threads = 1;
    Simulation sim(t, s);
    BodySpec b = solid_sphere(kRadius, kDensity, c, Vec3(kOrbitRadius, 0.0, kRadius - sphere_mass() * kG / 5.0e4));
    b.velocity = velocity;
    b.angular_velocity = spin;
    sim.add_body(b);
    MeshMotion motion;
    motion.kind = MeshMotion::Kind::Rotation;
    motion.axis = Vec3::UnitZ();
    motion.speed_rpm = kRpm;
    sim.add_wall(make_plate("disc", 0.15, 0.15, 0.0, 30, 30), d, motion);
    sim.initialize();
    return sim;
  }
};

// Unwrapped angle of a horizontal vector, continued from `previous`.
double unwrap(double previous, const Vec3& v) {
  double a = std::atan2(v.y(), v.x());
  while (a - previous > kPi) a -= 2.0 * kPi;
  while (a - previous < -kPi) a += 2.0 * kPi;
  return a;
}

TEST(Turntable, BallSetDownAtRestIsCarriedRoundAndRollsAtTwoSeventhsOfDiscSpeed) {
  const Turntable tt;
  Simulation sim = tt.make(Vec3::Zero(), Vec3::Zero());
  // Slip phase: friction accelerates the ball until it rolls (~ Omega r / (3.5 mu g) = 10 ms).
  sim.run_until(0.1);
  ASSERT_EQ(sim.wall_contact_count(0), 1);
  double azimuth = unwrap(0.0, sim.bodies().position[0]);
  double heading = unwrap(kPi / 2, sim.bodies().velocity[0]);
  const double azimuth0 = azimuth, heading0 = heading, t0 = sim.time();
  double worst_slip = 0.0;
  while (sim.time() < 1.1) {
    sim.step();
    ASSERT_EQ(sim.wall_contact_count(0), 1) << "t = " << sim.time();
    const Vec3 x = sim.bodies().position[0];
    azimuth = unwrap(azimuth, x);
    heading = unwrap(heading, sim.bodies().velocity[0]);
    const double surface_speed = tt.omega * x.head<2>().norm();
    worst_slip = std::max(worst_slip, sim.wall_contact(0, 0).slip_velocity.norm() / surface_speed);
  }
  const double elapsed = sim.time() - t0;
  // Carried round in the disc's sense (counter-clockwise about +z).
  EXPECT_GT(azimuth - azimuth0, 0.2 * tt.omega * elapsed);
  // Rolling without slipping after the transient.
  EXPECT_LT(worst_slip, 0.02);
  // The velocity turns at 2/7 of the disc's angular speed (rolling solid sphere on a turntable).
  EXPECT_NEAR((heading - heading0) / elapsed / tt.omega, 2.0 / 7.0, 0.05 * 2.0 / 7.0);
  // It stays on the disc near where it was set down (the orbit is a circle, not a spiral).
  EXPECT_NEAR(sim.bodies().position[0].head<2>().norm(), Turntable::kOrbitRadius, 0.2 * Turntable::kOrbitRadius);
}

TEST(Turntable, RollingBallOrbitsTheAxisAtTwoSeventhsOfDiscSpeed) {
  // Start exactly on the rolling orbit about the axis: v = 2/7 Omega z x x, spin (5/7) (Omega / a) x.
  const Turntable tt;
  const Vec3 x0(Turntable::kOrbitRadius, 0.0, 0.0);
  const Vec3 v0 = 2.0 / 7.0 * tt.omega * Vec3::UnitZ().cross(x0);
  const Vec3 w0 = 5.0 / 7.0 * tt.omega / kRadius * x0;
  Simulation sim = tt.make(v0, w0);
  double azimuth = 0.0, worst_slip = 0.0, worst_radius = 0.0;
  while (sim.time() < 1.0) {
    sim.step();
    ASSERT_EQ(sim.wall_contact_count(0), 1);
    azimuth = unwrap(azimuth, sim.bodies().position[0]);
    worst_slip = std::max(worst_slip, sim.wall_contact(0, 0).slip_velocity.norm() / (tt.omega * Turntable::kOrbitRadius));
    worst_radius = std::max(worst_radius,
                            std::abs(sim.bodies().position[0].head<2>().norm() / Turntable::kOrbitRadius - 1.0));
  }
  EXPECT_LT(worst_slip, 0.02);
  EXPECT_LT(worst_radius, 0.01);
  EXPECT_NEAR(azimuth / (sim.time() * tt.omega), 2.0 / 7.0, 0.05 * 2.0 / 7.0);
}

}  // namespace
