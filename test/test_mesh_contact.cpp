// Sphere-wall contacts against triangle meshes: one contact per surface patch (no double
// counting over shared edges and vertices), two in a concave corner, drag by a rotating
// wall, and STL loading (binary and ASCII round trip, broken files refused).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <unistd.h>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;
namespace fs = std::filesystem;

namespace {

constexpr double kRadius = 0.005;    // m, 10 mm ceramic sphere
constexpr double kDensity = 2520.0;  // kg/m^3
constexpr double kG = 9.81;

double sphere_mass() { return kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius; }

// Ceramic media and one floor material with the given Young's modulus.
struct Table {
  MaterialTable t;
  int ceramic, floor;
};

Table make_table(double floor_E, double mu, double e) {
  Table m;
  m.ceramic = m.t.add({"ceramic", kDensity, 77e9, 0.19});
  m.floor = m.t.add({"floor", 1250, floor_E, 0.45});
  // These scenes hold one sphere, which never meets another: the ceramic-ceramic pair gets a
  // soft stiffness override so that its (unused) critical timestep does not set the step;
  // the sphere-wall pair, the one under test, does.
  m.t.set_pair(m.ceramic, m.ceramic, {0.41, 0.72, 0.0, 100.0});
  m.t.set_pair(m.ceramic, m.floor, {mu, e, 0.0, 0.0});
  return m;
}

// k_n of a 10 mm ceramic sphere on the floor material, f_k = 1e-3 (SPEC 5).
double wall_stiffness(double floor_E) {
  const double kl = 1e-3 * 2.0 * kRadius;
  return kl * 77e9 * kl * floor_E / (kl * 77e9 + kl * floor_E);
}

// 20 x 20 cells of 5 mm, 800 triangles, normal +z.
TriangleMesh floor_mesh() { return make_plate("floor", 0.05, 0.05, 0.0, 20, 20); }

// A sphere set down (just touching, at rest) on the meshed polyurethane-like floor at (x, y)
// settles; it must rest on exactly one contact that carries its weight.
void check_resting(const Vec3& xy, const char* where) {
  SCOPED_TRACE(where);
  Table m = make_table(0.1e9, 0.93, 0.76);
  Settings s;
  s.threads = 1;
  Simulation sim(m.t, s);
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(xy.x(), xy.y(), kRadius)));
  sim.add_wall(floor_mesh(), m.floor);
  sim.initialize();
  sim.run_until(0.4);  // ~30 damping times of the vertical oscillation
  const double w = sphere_mass() * kG;
  ASSERT_EQ(sim.wall_contact_count(0), 1);
  const WallContact& c = sim.wall_contact(0, 0);
  EXPECT_NEAR(c.normal_force / w, 1.0, 0.005);
  EXPECT_NEAR(c.normal.z(), 1.0, 1e-9);
  EXPECT_NEAR(c.overlap / (w / wall_stiffness(0.1e9)), 1.0, 0.005);  // static sink m g / k_n
  EXPECT_NEAR(sim.wall_load(0).z() / -w, 1.0, 0.005);
  // It stays where it was put (no sideways push from edges or vertices).
  EXPECT_LT((sim.bodies().position[0].head<2>() - xy.head<2>()).norm(), 1e-9);
  EXPECT_LT(sim.kinetic_energy(), 1e-6 * w * kRadius);
}

TEST(MeshContact, RestingOverFaceInteriorHasOneContactCarryingWeight) {
  // Cell (10, 10) spans [0, 5] mm x [0, 5] mm; (1.25, 3.75) mm is inside its upper-left triangle.
  check_resting(Vec3(0.00125, 0.00375, 0), "face interior");
}

TEST(MeshContact, RestingOverSharedEdgeHasOneContactCarryingWeight) {
  const TriangleMesh fm = floor_mesh();
  // Vertices of the plate: index j * 21 + i is at (-50 + 5 i, -50 + 5 j) mm.
  const Vec3 a = fm.vertices[10 * 21 + 10], b = fm.vertices[11 * 21 + 10];  // edge x = 0 between two cells
  check_resting(0.5 * (a + b), "cell edge");
  const Vec3 d = fm.vertices[11 * 21 + 11];  // diagonal edge a-d inside cell (10, 10)
  check_resting(0.5 * (a + d), "diagonal edge");
}

TEST(MeshContact, RestingOverSharedVertexHasOneContactCarryingWeight) {
  const TriangleMesh fm = floor_mesh();
  check_resting(fm.vertices[10 * 21 + 10], "vertex shared by 6 triangles");
  check_resting(fm.vertices[7 * 21 + 13], "another vertex");
}

// A sphere rolls across the meshed steel-stiff floor (static sink ~23 nm), crossing many edges
// and vertices: one contact at every step, F_n within 1 % of m g.
void check_rolling(const Vec3& start, const Vec3& dir, double distance, const char* what) {
  SCOPED_TRACE(what);
  Table m = make_table(210e9, 0.27, 0.95);
  Settings s;
  s.threads = 1;
  Simulation sim(m.t, s);
  const double w = sphere_mass() * kG;
  const double k = wall_stiffness(210e9);
  const double speed = 0.4;
  BodySpec b = solid_sphere(kRadius, kDensity, m.ceramic, start + Vec3(0, 0, kRadius - w / k));
  b.velocity = speed * dir;
  b.angular_velocity = Vec3::UnitZ().cross(b.velocity) / kRadius;  // rolling: contact point at rest
  sim.add_body(b);
  sim.add_wall(floor_mesh(), m.floor);
  sim.initialize();
  std::set<int> triangles;
  double worst = 0.0;
  const double t_end = distance / speed;
  while (sim.time() < t_end) {
    sim.step();
    ASSERT_EQ(sim.wall_contact_count(0), 1) << "at t = " << sim.time() << ", x = " << sim.bodies().position[0].transpose();
    const WallContact& c = sim.wall_contact(0, 0);
    triangles.insert(c.triangle);
    worst = std::max(worst, std::abs(c.normal_force / w - 1.0));
    ASSERT_LT(std::abs(c.normal_force / w - 1.0), 0.01) << "at t = " << sim.time();
  }
  EXPECT_LT(worst, 0.01);
  // It went the whole way, still rolling at its speed, and visited many triangles.
  const Vec3 travelled = sim.bodies().position[0] - b.position;
  EXPECT_NEAR(travelled.dot(dir), distance, 0.02 * distance);
  EXPECT_NEAR(sim.bodies().velocity[0].norm(), speed, 0.01 * speed);
  EXPECT_GE(static_cast<int>(triangles.size()), 12) << "triangles visited";
}

TEST(MeshContact, RollingAcrossEdgesAndVerticesKeepsOneContactAndWeight) {
  // Along the edge line y = 0 (through a vertex every 5 mm).
  check_rolling(Vec3(-0.04, 0.0, 0), Vec3(1, 0, 0), 0.08, "along the edges y = 0");
  // Along the diagonal edges x = y (through vertices).
  check_rolling(Vec3(-0.035, -0.035, 0), Vec3(1, 1, 0).normalized(), 0.09, "along the diagonals x = y");
  // Obliquely across faces, edges and near vertices.
  check_rolling(Vec3(-0.04, -0.013, 0), Vec3(1, 0.37, 0).normalized(), 0.08, "oblique");
}

TEST(MeshContact, ConcaveCornerOfOneMeshGivesTwoContacts) {
  // Floor z = 0 for x in [0, 50] mm and a vertical wall x = 0 (normal +x), one mesh sharing the edge.
  const double L = 0.05, H = 0.05;
  std::vector<Vec3> v = {{0, -L, 0}, {0, L, 0}, {0, L, H}, {0, -L, H}, {L, -L, 0}, {L, L, 0}};
  const TriangleMesh corner = make_mesh("corner", v, {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 1}});
  ASSERT_TRUE(corner.normals[0].isApprox(Vec3::UnitX()));
  ASSERT_TRUE(corner.normals[2].isApprox(Vec3::UnitZ()));
  // Frictionless, so that the split of the load between the two faces is determined.
  Table m = make_table(210e9, 0.0, 0.95);
  Settings s;
  s.threads = 1;
  s.gravity = Vec3(-3.0, 0.0, -kG);  // pressed into the corner
  s.timestep_fraction = 0.5;
  Simulation sim(m.t, s);
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(kRadius, 0.0, kRadius)));
  sim.add_wall(corner, m.floor);
  sim.initialize();
  sim.run_until(0.05);
  ASSERT_EQ(sim.wall_contact_count(0), 2);
  const double mass = sphere_mass();
  double fz = 0.0, fx = 0.0;
  for (int k = 0; k < 2; ++k) {
    const WallContact& c = sim.wall_contact(0, k);
    if (c.normal.isApprox(Vec3::UnitZ(), 1e-6)) fz = c.normal_force;
    else if (c.normal.isApprox(Vec3::UnitX(), 1e-6)) fx = c.normal_force;
    else ADD_FAILURE() << "unexpected normal " << c.normal.transpose();
  }
  EXPECT_NEAR(fz / (mass * kG), 1.0, 0.01);
  EXPECT_NEAR(fx / (mass * 3.0), 1.0, 0.01);
}

TEST(MeshContact, NewWallContactStartsWithoutTangentialHistory) {
  // Sphere 0 slides across the floor (its tangential spring sits at the Coulomb limit) while
  // sphere 1, with no horizontal velocity and no spin, lands straight down on the same floor
  // in the same steps. Nothing pushes sphere 1 sideways: its slip is exactly zero, so its
  // spring must stay exactly zero and it must not move horizontally at all (a new contact that
  // inherited any tangential spring, e.g. another contact's, would push it).
  Table m = make_table(210e9, 0.5, 0.5);
  Settings s;
  s.threads = 1;
  Simulation sim(m.t, s);
  const double k = wall_stiffness(210e9);
  for (int i = 0; i < 8; ++i) {  // sliders, lower indices, already in contact
    BodySpec slider = solid_sphere(kRadius, kDensity, m.ceramic,
                                   Vec3(-0.04 + 0.011 * i, -0.02, kRadius - sphere_mass() * kG / k));
    slider.velocity = Vec3(0.3, 0.2 - 0.05 * i, 0.0);
    slider.angular_velocity = Vec3(-40.0 * i, 30.0, 100.0);
    sim.add_body(slider);
  }
  std::vector<int> droppers;
  for (int i = 0; i < 8; ++i) {
    // Over face interiors (contact normal exactly +z; over an edge or vertex rounding of the
    // closest point would tilt it by ~1e-17).
    BodySpec d = solid_sphere(kRadius, kDensity, m.ceramic,
                              Vec3(-0.04 + 0.011 * i + 0.0013, 0.0212, kRadius + 1e-4 * (i + 1)));
    d.velocity = Vec3(0.0, 0.0, -0.05);
    droppers.push_back(sim.add_body(d));
  }
  sim.add_wall(floor_mesh(), m.floor);
  sim.initialize();
  std::vector<int> landed(droppers.size(), 0);
  double slider_spring = 0.0;  // m, the largest tangential spring of a slider's contact
  for (int step = 0; step < 4000; ++step) {
    sim.step();
    for (int b = 0; b < 8; ++b)
      if (sim.wall_contact_count(b) > 0) slider_spring = std::max(slider_spring, sim.wall_contact(b, 0).spring.norm());
    for (std::size_t i = 0; i < droppers.size(); ++i) {
      const int b = droppers[i];
      if (sim.wall_contact_count(b) > 0) {
        landed[i] = 1;
        ASSERT_EQ(sim.wall_contact(b, 0).spring.head<2>().norm(), 0.0) << "dropper " << i << " at step " << step;
      }
      ASSERT_EQ(sim.bodies().velocity[b].head<2>().norm(), 0.0) << "dropper " << i << " at step " << step;
      ASSERT_EQ(sim.bodies().angular_velocity[b].norm(), 0.0) << "dropper " << i << " at step " << step;
    }
  }
  for (std::size_t i = 0; i < droppers.size(); ++i) EXPECT_TRUE(landed[i]) << "dropper " << i;
  // The sliders really slid: their springs reached the Coulomb limit mu m g / k_t (k_t = k_n).
  EXPECT_GT(slider_spring, 0.9 * 0.5 * sphere_mass() * kG / k);
}

TEST(MeshContact, TangentialHistorySurvivesCrossingTriangles) {
  // A heavy, non-rotating sphere slides steadily across the meshed floor: gravity is tilted so
  // that its pull along the floor equals mu F_n (tan theta = mu). The spring needs ~20 steps
  // to reach the Coulomb limit, so a contact that lost its history when it moved onto the next
  // triangle would show F_t far below mu F_n (and a new start time).
  const double mu = 0.3, k = 5.0e4;
  Table m = make_table(210e9, mu, 0.5);
  m.t.set_pair(m.ceramic, m.floor, {mu, 0.5, 0.0, k});
  Settings s;
  s.threads = 1;
  s.timestep = 5e-5;
  const double theta = std::atan(mu);
  s.gravity = kG * Vec3(std::sin(theta) * std::cos(0.4), std::sin(theta) * std::sin(0.4), -std::cos(theta));
  Simulation sim(m.t, s);
  BodySpec b = solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.0011, 0.0007, 0.0));
  b.mass = 1.0;
  b.inertia = Vec3::Constant(1e3);
  const double fn = kG * std::cos(theta);
  b.position.z() = kRadius - fn / k;
  const double speed = 0.05;  // m/s, 2.5 um per step
  b.velocity = speed * Vec3(std::cos(0.4), std::sin(0.4), 0.0);
  sim.add_body(b);
  sim.add_wall(floor_mesh(), m.floor);
  sim.initialize();
  std::set<int> triangles;
  double start = -1.0, speed_settled = 0.0;
  for (int step = 0; step < 6000; ++step) {
    sim.step();
    ASSERT_EQ(sim.wall_contact_count(0), 1) << "step " << step;
    const WallContact& c = sim.wall_contact(0, 0);
    triangles.insert(c.triangle);
    if (step == 0) start = c.start_time;
    ASSERT_EQ(c.start_time, start) << "the contact was replaced at step " << step;
    if (step < 50) continue;
    if (step == 50) speed_settled = sim.bodies().velocity[0].norm();
    const Vec3 ft = c.force - c.normal_force * c.normal;
    ASSERT_NEAR(ft.norm() / (mu * c.normal_force), 1.0, 1e-6) << "step " << step << ", triangle " << c.triangle;
  }
  EXPECT_GE(static_cast<int>(triangles.size()), 6);
  // Steady sliding once the spring has reached the limit: the speed is kept.
  EXPECT_NEAR(speed_settled, speed, 0.1 * speed);
  EXPECT_NEAR(sim.bodies().velocity[0].norm() / speed_settled, 1.0, 1e-6);
}

// A sphere launched sliding without spin (v0 along x) onto a floor: friction slows it and spins
// it up until it rolls at 5/7 v0, taking m v0^2 / 7 of its energy (solid sphere, I = 2/5 m r^2).
// The contact's friction work (integral of |F_t| |slip| dt), the Preston-like machining term
// of issue 5's library, must be that energy: only while it slips does F_t do work on the slip.
double expected_friction_work(double v0) { return sphere_mass() * v0 * v0 / 7.0; }

TEST(SlidingWork, WallContactOfASphereThatStartsRollingIsTheEnergyFrictionTook) {
  const double mu = 0.3, k = 5.0e4, v0 = 0.5;
  Table m = make_table(210e9, mu, 0.5);
  m.t.set_pair(m.ceramic, m.floor, {mu, 0.5, 0.0, k});
  Settings s;
  s.threads = 1;
  Simulation sim(m.t, s);
  BodySpec b = solid_sphere(kRadius, kDensity, m.ceramic, Vec3(-0.03, 0.0012, kRadius - sphere_mass() * kG / k));
  b.velocity = Vec3(v0, 0.0, 0.0);
  sim.add_body(b);
  sim.add_wall(floor_mesh(), m.floor);
  sim.initialize();
  // Slipping ends after 2 v0 / (7 mu g) = 0.049 s; run on rolling to 0.1 s.
  sim.run_until(0.1);
  ASSERT_EQ(sim.wall_contact_count(0), 1);
  EXPECT_NEAR(sim.bodies().velocity[0].x() / v0, 5.0 / 7.0, 0.01);
  const WallContact& c = sim.wall_contact(0, 0);
  EXPECT_NEAR(c.work_sliding / expected_friction_work(v0), 1.0, 0.02);
  // Rolling on adds (almost) nothing: the contact point is at rest.
  const double rolled = c.work_sliding;
  sim.run_until(0.2);
  EXPECT_LT(sim.wall_contact(0, 0).work_sliding - rolled, 0.005 * rolled);
}

// A floor for pair contacts: a fixed ceramic sphere of `radius` whose top is at z = 0.
void add_ball_floor(Simulation& sim, int material, double radius) {
  BodySpec floor = solid_sphere(radius, kDensity, material, Vec3(0.0, 0.0, -radius));
  floor.fixed = true;
  sim.add_body(floor);
}

// The same on a pair contact (a fixed sphere of 2 m radius as the floor), read as an observer
// reads it: pair observations are kept for watched bodies only.
struct LastState : ContactObserver {
  ContactState last;
  int active = 0;
  void on_step(double, const std::vector<ContactState>& a) override {
    active = static_cast<int>(a.size());
    if (!a.empty()) last = a.front();
  }
};

TEST(SlidingWork, PairContactOfASphereThatStartsRollingIsTheEnergyFrictionTook) {
  const double mu = 0.3, k = 5.0e4, v0 = 0.5, big = 2.0;
  Table m = make_table(210e9, mu, 0.5);
  m.t.set_pair(m.ceramic, m.ceramic, {mu, 0.5, 0.0, k});
  Settings s;
  s.threads = 1;
  Simulation sim(m.t, s);
  add_ball_floor(sim, m.ceramic, big);
  // It slips over 21 mm, from x = -10.5 mm across the top: the slope (at most 5 mrad) speeds it up
  // as much as it slowed it. It starts resting on the big sphere, moving along its surface: a
  // drop would bounce, and each new contact starts its own work.
  const double angle = std::asin(-0.0105 / big);
  const Vec3 outward(std::sin(angle), 0.0, std::cos(angle));
  BodySpec b = solid_sphere(kRadius, kDensity, m.ceramic,
                            Vec3(0.0, 0.0, -big) + (big + kRadius - sphere_mass() * kG / k) * outward);
  b.velocity = v0 * Vec3(std::cos(angle), 0.0, -std::sin(angle));
  sim.add_body(b);
  sim.initialize();
  sim.watch_body(1);
  LastState seen;
  sim.add_observer(&seen);
  sim.run_until(0.1);
  ASSERT_EQ(seen.active, 1);
  EXPECT_NEAR(seen.last.work_sliding / expected_friction_work(v0), 1.0, 0.03);
}

// The process fluid's wet friction (dem.yaml fluid.wet_friction): a sphere launched sliding
// decelerates at mu g while it slips, with the lowered mu below the level and the dry one above.
// The fluid is made so thin that its buoyancy and drag do not count.
double slipping_friction(double level, bool on_pair) {
  const double mu = 0.3, k = 5.0e4, v0 = 0.5, big = 50.0, t = 0.02;  // slips for 2 v0 / (7 mu g) > 0.049 s
  Table m = make_table(210e9, mu, 0.5);
  m.t.set_pair(on_pair ? m.ceramic : m.floor, m.ceramic, {mu, 0.5, 0.0, k});
  Settings s;
  s.threads = 1;
  s.fluid.density = 1e-6;
  s.fluid.viscosity = 1e-6;  // the lowest dem.yaml takes: drag 1e-6 of the friction
  s.fluid.level = level;
  s.fluid.wet_friction = 0.5;
  Simulation sim(m.t, s);
  if (on_pair) {
    add_ball_floor(sim, m.ceramic, big);
  } else {
    sim.add_wall(floor_mesh(), m.floor);
  }
  // On the big sphere it starts at the top, where it rests on the surface (slope 0.2 mrad at most).
  const double x0 = on_pair ? 0.0 : -0.01;
  BodySpec b = solid_sphere(kRadius, kDensity, m.ceramic, Vec3(x0, 0.0012, kRadius - sphere_mass() * kG / k));
  b.velocity = Vec3(v0, 0.0, 0.0);
  const int ball = sim.add_body(b);
  sim.initialize();
  sim.run_until(t);
  return (v0 - sim.bodies().velocity[ball].x()) / (kG * sim.time());
}

TEST(WetFriction, ContactsBelowTheFluidLevelSlideWithTheLoweredFriction) {
  for (bool on_pair : {false, true}) {
    SCOPED_TRACE(on_pair ? "pair contact" : "wall contact");
    EXPECT_NEAR(slipping_friction(1.0, on_pair), 0.15, 0.003);   // under the surface: 0.5 x 0.3
    EXPECT_NEAR(slipping_friction(-1.0, on_pair), 0.30, 0.006);  // above it: dry
  }
}

// Rolling resistance (materials.yaml rolling_friction, constant directional torque mu_r R* F_n):
// a sphere rolling on a floor decelerates at 5/7 mu_r g (the torque mu_r r m g against I = 2/5
// m r^2 spinning and m translating together), stops, and then stays at rest.
struct Roll {
  double speed_at_0_4_s, speed_at_1_5_s, spin_at_1_5_s;
};

Roll roll_to_rest(double mu_r, bool on_pair) {
  const double k = 5.0e4, v0 = 0.3, big = 50.0;
  Table m = make_table(210e9, 0.3, 0.5);
  PairParams rolling{0.3, 0.5, 0.0, k};
  rolling.rolling_friction = mu_r;
  m.t.set_pair(on_pair ? m.ceramic : m.floor, m.ceramic, rolling);
  Settings s;
  s.threads = 1;
  Simulation sim(m.t, s);
  // On the fixed sphere of 50 m radius the first 0.4 s (92 mm) run across the top, where the
  // slope (at most 1 mrad) slows it as much as it speeds it up.
  const double x0 = -0.046;
  if (on_pair) {
    add_ball_floor(sim, m.ceramic, big);
  } else {
    sim.add_wall(make_plate("floor", 0.3, 0.05, 0.0, 30, 5), m.floor);
  }
  BodySpec b = solid_sphere(kRadius, kDensity, m.ceramic, Vec3(x0, 0.0012, kRadius - sphere_mass() * kG / k));
  b.velocity = Vec3(v0, 0.0, 0.0);
  b.angular_velocity = Vec3(0.0, v0 / kRadius, 0.0);  // rolling
  const int ball = sim.add_body(b);
  sim.initialize();
  sim.run_until(0.4);
  Roll r{};
  r.speed_at_0_4_s = sim.bodies().velocity[ball].x();
  sim.run_until(1.5);
  r.speed_at_1_5_s = sim.bodies().velocity[ball].norm();
  r.spin_at_1_5_s = sim.bodies().angular_velocity[ball].norm();
  return r;
}

TEST(RollingResistance, ARollingSphereDeceleratesAtFiveSeventhsMuRGAndStops) {
  const double mu_r = 0.05, v0 = 0.3;
  for (bool on_pair : {false, true}) {
    SCOPED_TRACE(on_pair ? "on a fixed sphere of 50 m radius (pair contact)" : "on a meshed floor (wall contact)");
    const Roll r = roll_to_rest(mu_r, on_pair);
    EXPECT_NEAR(r.speed_at_0_4_s, v0 - 5.0 / 7.0 * mu_r * kG * 0.4, 0.02 * v0);
    // Stopped after v0 / (5/7 mu_r g) = 0.86 s, and at rest since: the capped torque does not
    // set it rocking.
    EXPECT_LT(r.speed_at_1_5_s, 1e-4 * v0);
    EXPECT_LT(r.spin_at_1_5_s * kRadius, 1e-4 * v0);
  }
  // Without it (the study's model) it rolls on (at 1.5 s it has rolled off the plate).
  EXPECT_NEAR(roll_to_rest(0.0, false).speed_at_0_4_s, v0, 0.01 * v0);
}

// A sphere set on a flat plate that rotates about z at `rpm`; returns its velocity after t.
Vec3 dragged_velocity(double rpm, double t, double start_time = 0.0) {
  Table m = make_table(210e9, 0.5, 0.5);
  m.t.set_pair(m.ceramic, m.floor, {0.5, 0.5, 0.0, 2.0e4});  // stiffness override, sink 0.6 um
  Settings s;
  s.threads = 1;
  Simulation sim(m.t, s);
  const double k = 2.0e4;
  sim.add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.03, 0.0, kRadius - sphere_mass() * kG / k)));
  MeshMotion motion;
  motion.kind = MeshMotion::Kind::Rotation;
  motion.speed_rpm = rpm;
  motion.start_time = start_time;
  sim.add_wall(make_plate("disc", 0.1, 0.1, 0.0, 10, 10), m.floor, motion);
  sim.initialize();
  sim.run_until(t);
  EXPECT_EQ(sim.wall_contact_count(0), 1);
  return sim.bodies().velocity[0];
}

TEST(MeshContact, RotatingWallDragsSphere) {
  // At 60 min^-1 the surface under the sphere (r = 30 mm) moves at 0.19 m/s in +y.
  const double surface = 2.0 * kPi * 0.03;
  // Set down on a moving surface, a ball slips until it rolls at 2/7 of the surface speed (after
  // 2 V / (7 mu g) = 11 ms at mu = 0.5); on a turntable it then circles at 2/7 of the disc's
  // rate, so by 0.05 s its speed is still 2/7 V and its heading has turned by under 0.1 rad.
  const Vec3 v = dragged_velocity(60.0, 0.05);
  EXPECT_NEAR(v.norm() / (2.0 / 7.0 * surface), 1.0, 0.05);
  EXPECT_GT(v.y(), 0.99 * v.norm());
  // Opposite sense, opposite drag.
  const Vec3 w = dragged_velocity(-60.0, 0.05);
  EXPECT_NEAR(w.norm() / (2.0 / 7.0 * surface), 1.0, 0.05);
  EXPECT_LT(w.y(), -0.99 * w.norm());
  // At rest (or before its start time) the plate does not move the sphere.
  EXPECT_LT(dragged_velocity(0.0, 0.05).norm(), 1e-6);
  EXPECT_LT(dragged_velocity(60.0, 0.05, 1.0).norm(), 1e-6);
}

// ---- STL ----

class StlFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vf_test_stl_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// A tetrahedron in mm, outward normals, coordinates exact in float.
const std::vector<Vec3> kTetra = {{0, 0, 0}, {20, 0, 0}, {0, 10, 0}, {0, 0, 5}};
const std::vector<std::array<int, 3>> kTetraTris = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

void write_binary_stl(const std::string& file, const std::vector<std::array<Vec3, 3>>& tris, uint32_t claimed = 0) {
  std::ofstream out(file, std::ios::binary);
  char header[80] = {};
  std::strncpy(header, "binary test mesh", sizeof(header));
  out.write(header, 80);
  const uint32_t n = claimed ? claimed : static_cast<uint32_t>(tris.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    const Vec3 nrm = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    float f[12];
    for (int k = 0; k < 3; ++k) f[k] = static_cast<float>(nrm[k]);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) f[3 + 3 * v + k] = static_cast<float>(t[v][k]);
    out.write(reinterpret_cast<const char*>(f), sizeof(f));
    const uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

void write_ascii_stl(const std::string& file, const std::vector<std::array<Vec3, 3>>& tris) {
  std::ofstream out(file);
  out << "solid tetra\n";
  for (const auto& t : tris) {
    const Vec3 nrm = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    out << "  facet normal " << nrm.x() << " " << nrm.y() << " " << nrm.z() << "\n    outer loop\n";
    for (int v = 0; v < 3; ++v) out << "      vertex " << t[v].x() << " " << t[v].y() << " " << t[v].z() << "\n";
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid tetra\n";
}

std::vector<std::array<Vec3, 3>> tetra_triangles() {
  std::vector<std::array<Vec3, 3>> tris;
  for (const auto& t : kTetraTris) tris.push_back({kTetra[t[0]], kTetra[t[1]], kTetra[t[2]]});
  return tris;
}

void expect_tetra(const TriangleMesh& m, double scale, const Vec3& shift) {
  const auto tris = tetra_triangles();
  ASSERT_EQ(m.size(), static_cast<int>(tris.size()));
  // Shared corners are joined: 4 vertices, not 12.
  EXPECT_EQ(m.vertices.size(), 4u);
  for (int t = 0; t < m.size(); ++t) {
    for (int k = 0; k < 3; ++k)
      EXPECT_LT((m.vertex(t, k) - (scale * tris[t][k] + shift)).norm(), 1e-12) << "triangle " << t << " vertex " << k;
    const Vec3 expected = (tris[t][1] - tris[t][0]).cross(tris[t][2] - tris[t][0]).normalized();
    EXPECT_LT((m.normals[t] - expected).norm(), 1e-12) << "triangle " << t;
    // Outward: away from the tetrahedron's centroid.
    const Vec3 centroid = scale * Vec3(5, 2.5, 1.25) + shift;
    EXPECT_GT(m.normals[t].dot(m.vertex(t, 0) - centroid), 0.0);
  }
}

TEST_F(StlFiles, BinaryAndAsciiRoundTripGiveTheSameTriangles) {
  write_binary_stl(path("tetra_bin.stl"), tetra_triangles());
  write_ascii_stl(path("tetra_ascii.stl"), tetra_triangles());
  MeshTransform mm;
  mm.scale = 0.001;
  mm.translation = Vec3(0.1, -0.2, 0.3);
  int dropped = -1;
  const TriangleMesh bin = load_stl(path("tetra_bin.stl"), mm, &dropped);
  EXPECT_EQ(dropped, 0);
  const TriangleMesh ascii = load_stl(path("tetra_ascii.stl"), mm, &dropped);
  EXPECT_EQ(dropped, 0);
  expect_tetra(bin, 0.001, mm.translation);
  expect_tetra(ascii, 0.001, mm.translation);
  EXPECT_EQ(bin.triangles, ascii.triangles);
  EXPECT_EQ(bin.name, "tetra_bin");

  // flip_normals turns every triangle inside out.
  mm.flip_normals = true;
  const TriangleMesh flipped = load_stl(path("tetra_bin.stl"), mm);
  ASSERT_EQ(flipped.size(), bin.size());
  for (int t = 0; t < bin.size(); ++t) EXPECT_LT((flipped.normals[t] + bin.normals[t]).norm(), 1e-12);
}

TEST_F(StlFiles, DegenerateTrianglesAreDroppedAndCounted) {
  auto tris = tetra_triangles();
  tris.push_back({Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)});  // zero area
  write_binary_stl(path("with_degenerate.stl"), tris);
  int dropped = -1;
  const TriangleMesh m = load_stl(path("with_degenerate.stl"), MeshTransform(), &dropped);
  EXPECT_EQ(dropped, 1);
  EXPECT_EQ(m.size(), 4);
}

void expect_refused(const std::string& file) {
  try {
    load_stl(file, MeshTransform());
    ADD_FAILURE() << file << " was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << "message: " << e.what();
  }
}

TEST_F(StlFiles, BrokenFilesThrowConfigErrorNamingTheFile) {
  {
    std::ofstream(path("empty.stl"), std::ios::binary);
  }
  expect_refused(path("empty.stl"));

  {
    std::ofstream out(path("garbage.stl"), std::ios::binary);
    uint32_t x = 12345u;
    for (int i = 0; i < 333; ++i) {
      x = x * 1664525u + 1013904223u;
      const char c = static_cast<char>(x >> 24);
      out.write(&c, 1);
    }
  }
  expect_refused(path("garbage.stl"));

  // A binary header that promises 50 triangles but holds 1.
  write_binary_stl(path("truncated.stl"), {tetra_triangles()[0]}, 50);
  expect_refused(path("truncated.stl"));

  // Only degenerate triangles: nothing usable.
  write_binary_stl(path("flat.stl"), {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}});
  expect_refused(path("flat.stl"));

  expect_refused(path("does_not_exist.stl"));
}

}  // namespace
