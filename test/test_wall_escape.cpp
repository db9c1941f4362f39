// Media thrown over the top of a one-sided wall: behind it, no face pushes them back through
// (only one that a contact was pressed into does), and once they have fallen dem.loss_depth
// below the machine they are frozen and counted as lost instead of falling for ever.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/dem/mesh_body.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/simulation.hpp"
#include "virtual_finishing/dem/wall_contacts.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;    // m, 10 mm ceramic sphere
constexpr double kDensity = 2520.0;  // kg/m^3
constexpr double kG = 9.81;
constexpr double kWallHeight = 0.1;  // m; the wall spans z = 0 .. kWallHeight at x = 0

struct Table {
  MaterialTable t;
  int ceramic, wall;
};

Table make_table() {
  Table m;
  m.ceramic = m.t.add({"ceramic", kDensity, 77e9, 0.19});
  m.wall = m.t.add({"polyurethane", 1250, 0.1e9, 0.45});
  // The spheres here are not to meet each other: a soft ceramic-ceramic override keeps that pair's
  // critical timestep from setting the step (as in test_mesh_contact).
  m.t.set_pair(m.ceramic, m.ceramic, {0.41, 0.72, 0.0, 100.0});
  m.t.set_pair(m.ceramic, m.wall, {0.93, 0.76, 0.0, 0.0});
  return m;
}

// A vertical wall in the plane x = 0 whose front faces -x (the machine's inside is x < 0).
TriangleMesh wall_mesh() {
  const double h = 0.05;
  return make_mesh("wall", {{0, -h, 0}, {0, h, 0}, {0, h, kWallHeight}, {0, -h, kWallHeight}}, {{0, 2, 1}, {0, 3, 2}});
}

// The wall, and spheres released at these heights with their centres behind it (x > 0) by
// less than their radius, on one line; started, on one thread.
std::unique_ptr<Simulation> behind_the_wall(const Table& m, double loss_depth, const std::vector<double>& heights) {
  Settings s;
  s.threads = 1;
  s.loss_depth = loss_depth;
  auto sim = std::make_unique<Simulation>(m.t, s);
  for (double z : heights) sim->add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.4 * kRadius, 0.001, z)));
  sim->add_wall(wall_mesh(), m.wall);
  return sim;
}

}  // namespace

TEST(WallHits, ACentreBehindTheFaceIsPushedBackOnlyWhereAContactWasPressedIn) {
  const Table m = make_table();
  Wall wall;
  wall.mesh = wall_mesh();
  wall.material = m.wall;
  wall.build_lookup(kRadius);
  const std::vector<int> all = {0, 1};
  const MeshGrid::Range candidates{all.data(), all.data() + all.size()};
  const Vec3 behind(0.3 * kRadius, 0.001, 0.05);  // 0.3 r behind the plane, over a face's interior
  WallHit hits[Simulation::kMaxWallContacts];

  EXPECT_EQ(find_wall_hits(wall, WallPose{}, behind, kRadius, 0.97, candidates, HeldContacts{}, hits, 6), 0)
      << "a new contact from behind the wall";

  // Last step's contact there: its point in the middle of the overlap, 0.1 r behind the face.
  WallContact pressed{};
  pressed.mesh = 0;
  pressed.normal = Vec3(-1, 0, 0);
  pressed.point = Vec3(0.1 * kRadius, 0.001, 0.05);
  ASSERT_EQ(find_wall_hits(wall, WallPose{}, behind, kRadius, 0.97, candidates, HeldContacts{&pressed, 1, 0}, hits, 6), 1)
      << "a contact pressed past the plane";
  EXPECT_NEAR(hits[0].overlap, 1.3 * kRadius, 1e-12);
  EXPECT_NEAR(hits[0].normal.x(), -1.0, 1e-12);

  EXPECT_EQ(find_wall_hits(wall, WallPose{}, behind, kRadius, 0.97, candidates, HeldContacts{&pressed, 1, 1}, hits, 6), 0)
      << "a contact held with another wall";
  WallContact sideways = pressed;
  sideways.normal = Vec3(0, 0, 1);
  EXPECT_EQ(find_wall_hits(wall, WallPose{}, behind, kRadius, 0.97, candidates, HeldContacts{&sideways, 1, 0}, hits, 6), 0)
      << "a contact with this wall along another normal";
  WallContact elsewhere = pressed;
  elsewhere.point.y() += 2.5 * kRadius;
  EXPECT_EQ(find_wall_hits(wall, WallPose{}, behind, kRadius, 0.97, candidates, HeldContacts{&elsewhere, 1, 0}, hits, 6), 0)
      << "a contact with this wall elsewhere (over 2 r away)";

  // A body's surface is closed: a centre behind its face is inside the body and pushed out.
  Wall surface = wall;
  surface.body = 0;
  EXPECT_EQ(find_wall_hits(surface, WallPose{}, behind, kRadius, 0.97, candidates, HeldContacts{}, hits, 6), 1);

  // In front, a new contact is found as always.
  const Vec3 front(-0.3 * kRadius, 0.001, 0.05);
  ASSERT_EQ(find_wall_hits(wall, WallPose{}, front, kRadius, 0.97, candidates, HeldContacts{}, hits, 6), 1);
  EXPECT_NEAR(hits[0].overlap, 0.7 * kRadius, 1e-12);
}

// Pressed behind the valley between two faces of one wall (a flat one and one rising at 10
// degrees, as the disc's rim rises from its flat centre in facets of about 8 degrees), just past
// the crease: the centre's foot lies off each face. The faces' planes still push it back, as one
// contact (their normals are within the merge angle).
TEST(WallHits, ACentrePressedBehindAValleyBetweenTwoFacesIsPushedBack) {
  const Table m = make_table();
  const double h = 0.05, rise = std::tan(10.0 * M_PI / 180.0);
  Wall wall;
  wall.mesh = make_mesh("valley", {{-h, -h, 0}, {0, -h, 0}, {0, h, 0}, {-h, h, 0}, {h, -h, h * rise}, {h, h, h * rise}},
                        {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}});
  wall.material = m.wall;
  wall.build_lookup(kRadius);
  const std::vector<int> all = {0, 1, 2, 3};
  const MeshGrid::Range candidates{all.data(), all.data() + all.size()};
  const Vec3 behind(0.1 * kRadius, 0.001, -1.2 * kRadius);  // 1.2 r below the flat face, 0.1 r past the crease
  WallContact pressed{};
  pressed.mesh = 0;
  pressed.normal = Vec3(0, 0, 1);
  pressed.point = Vec3(0.1 * kRadius, 0.001, -0.5 * kRadius);
  WallHit hits[Simulation::kMaxWallContacts];
  ASSERT_EQ(find_wall_hits(wall, WallPose{}, behind, kRadius, 0.97, candidates, HeldContacts{&pressed, 1, 0, 1.7 * kRadius},
                           hits, 6), 1);
  EXPECT_GT(hits[0].normal.z(), 0.98) << "pushed up, out of the valley";
  EXPECT_NEAR(hits[0].overlap, 2.2 * kRadius, 0.1 * kRadius);
}

// The other side of the rule: a sphere driven into the wall so hard that its centre passes the
// face's plane is still pushed back out (the wall is not tunnelled), because it was pressed in.
TEST(WallEscape, ASphereDrivenPastTheWallPlaneIsPushedBackOut) {
  const Table m = make_table();
  Settings s;
  s.threads = 1;
  s.timestep = 1e-5;               // fine steps: the centre passes the plane while the contact lasts
  s.max_overlap_fraction = 1.0;    // the overlap reaches beyond half the size L on purpose
  s.gravity = Vec3::Zero();
  Simulation sim(m.t, s);
  BodySpec ball = solid_sphere(kRadius, kDensity, m.ceramic, Vec3(-0.99 * kRadius, 0.001, 0.05));
  ball.velocity = Vec3(6.5, 0, 0);  // into the wall: k_n ~ 1 kN/m stops it about 1.5 r deep
  sim.add_body(ball);
  sim.add_wall(wall_mesh(), m.wall);
  sim.initialize();
  double deepest = -1.0;
  while (sim.time() < 0.02) {
    sim.step();
    deepest = std::max(deepest, sim.bodies().position[0].x());
  }
  EXPECT_GT(deepest, 0.1 * kRadius) << "the centre passed the plane";
  EXPECT_LT(sim.bodies().position[0].x(), -kRadius) << "back out in front, off the wall";
  EXPECT_LT(sim.bodies().velocity[0].x(), 0.0) << "rebounding";
}

namespace {

// The force sensor's case at f_k = 1e-3: a load that presses a sphere into the soft disc by more
// than its size. The turning plate carries it across its triangles (from a corner where six
// meet) and the wall lists are rebuilt while it is that deep (a thin skin: without the deep
// lists its face would be out of reach). It is held out of the plate where the spring balances
// the load, and the run goes on; with the overlap guard below that depth the run stops instead
// of the sphere passing through.
std::unique_ptr<Simulation> pressed_into_a_turning_plate(double max_overlap_fraction, double static_overlap) {
  Table m = make_table();
  m.t.set_pair(m.ceramic, m.wall, {0.93, 0.1, 0.0, 0.0});  // well damped: it settles near the static depth
  Settings s;
  s.threads = 1;
  s.timestep = 5e-5;
  s.skin = 0.05;
  s.max_overlap_fraction = max_overlap_fraction;
  // k_n of SPEC 5: the ceramic's and the wall's f_k E L (L the diameter) in series.
  const double L = 2 * kRadius;
  const double k_ceramic = s.stiffness_factor * 77e9 * L, k_wall = s.stiffness_factor * 0.1e9 * L;
  const double k = k_ceramic * k_wall / (k_ceramic + k_wall);
  const double mass = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3) * kDensity;
  s.gravity = Vec3(0, 0, -k * static_overlap / mass);
  auto sim = std::make_unique<Simulation>(m.t, s);
  sim->add_body(solid_sphere(kRadius, kDensity, m.ceramic, Vec3(0.03, 0, kRadius)));  // touching, at rest
  MeshMotion turning;
  turning.kind = MeshMotion::Kind::Rotation;
  turning.speed_rpm = 60;
  turning.start_time = 0.05;  // once the sphere has settled
  sim->add_wall(make_plate("disc", 0.05, 0.05, 0.0, 10, 10), m.wall, turning);
  sim->initialize();
  return sim;
}

}  // namespace

TEST(WallEscape, ASpherePressedDeeperThanItsSizeIntoATurningPlateIsHeldOut) {
  const double static_overlap = 2.2 * kRadius;  // 1.1 L: the centre 1.2 r behind the face
  const auto sim = pressed_into_a_turning_plate(1.4, static_overlap);
  sim->run_until(0.55);                          // half a turn: across about ten triangles
  const Vec3 p = sim->bodies().position[0];
  EXPECT_NEAR(p.z(), kRadius - static_overlap, 0.02 * static_overlap) << "held where the spring balances the load";
  EXPECT_NEAR(std::atan2(p.y(), p.x()), 0.99 * M_PI, 0.05) << "carried round by the plate";
  EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.03, 1e-3);
  EXPECT_EQ(sim->wall_contact_count(0), 1);
  // The deepest it went: past its size (the settling overshoots the static depth a little).
  EXPECT_GT(sim->largest_overlap_fraction(), 1.1);
  EXPECT_LT(sim->largest_overlap_fraction(), 1.3);
}

TEST(WallEscape, AGuardBelowThatDepthStopsTheRunInsteadOfLettingItThrough) {
  const auto sim = pressed_into_a_turning_plate(1.0, 2.2 * kRadius);
  try {
    sim->run_until(0.55);
    FAIL() << "no InstabilityError; the sphere is at z = " << sim->bodies().position[0].z() << " m";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("max_overlap_fraction = 1"), std::string::npos) << e.what();
    EXPECT_LT(sim->time(), 0.05) << "while it sank, before the plate turned";
  }
}

TEST(WallEscape, ASphereBehindTheWallFallsFreelyAndIsFrozenBelowTheMachine) {
  const double z0 = 0.05;
  const auto sim = behind_the_wall(make_table(), 0.05, {z0});
  std::vector<std::string> log;
  sim->set_logger([&](const std::string& line) { log.push_back(line); });
  sim->initialize();

  // Alongside the wall, behind it: free fall, untouched (overlap 1.4 r before the fix stopped the run).
  sim->run_until(0.08);
  const double t = sim->time();
  EXPECT_EQ(sim->wall_contact_count(0), 0);
  EXPECT_NEAR(sim->bodies().position[0].z(), z0 - 0.5 * kG * t * t, 1e-9);
  EXPECT_EQ(sim->bodies().position[0].x(), 0.4 * kRadius);
  EXPECT_EQ(sim->lost_bodies(), 0);

  // All of it 0.05 m below the wall's foot (z = 0): frozen where it fell to.
  sim->run_until(0.2);
  ASSERT_EQ(sim->lost_bodies(), 1);
  const Vec3 frozen = sim->bodies().position[0];
  EXPECT_LT(frozen.z() + kRadius, -0.05);
  EXPECT_GT(frozen.z() + kRadius, -0.05 - 0.5 * kRadius);  // caught within a neighbour-list skin of the level
  EXPECT_EQ(sim->bodies().velocity[0].norm(), 0.0);
  sim->run_until(0.3);
  EXPECT_EQ(sim->bodies().position[0], frozen);
  EXPECT_EQ(sim->lost_bodies(), 1);
  bool logged = false;
  for (const std::string& line : log) logged |= line.find("left the machine") != std::string::npos &&
                                                line.find("dem.loss_depth") != std::string::npos;
  EXPECT_TRUE(logged) << "the log names the body lost and the key";
}

TEST(WallEscape, MediaLostAfterOthersDoNotPileUpOnThem) {
  // The second comes down on the same line 0.08 s after the first.
  const auto sim = behind_the_wall(make_table(), 0.05, {0.05, 0.2});
  sim->initialize();
  sim->run_until(0.4);
  ASSERT_EQ(sim->lost_bodies(), 2);
  // Had the second met the first, it would rest on it, 2 r higher, above the level, in the run.
  EXPECT_LT(std::abs(sim->bodies().position[1].z() - sim->bodies().position[0].z()), 0.5 * kRadius);
}

// Nor does a workpiece: its collision spheres meet machine walls and each other, not a lost
// medium. The force sensor's cube comes down with one corner's collision sphere over the lost
// sphere, and falls on as it fell.
TEST(WallEscape, AWorkpieceLostAfterAMediumDoesNotLandOnIt) {
  Table m = make_table();
  const int steel = m.t.add({"steel", 3610, 200e9, 0.3});
  m.t.set_pair(steel, m.ceramic, {0.3, 0.5, 0.0, 100.0});
  m.t.set_pair(steel, m.wall, {0.3, 0.5, 0.0, 100.0});
  const auto sim = behind_the_wall(m, 0.05, {});
  const Vec3 medium(0.2, 0.0, 0.05);  // away from the wall: it falls from the start
  sim->add_body(solid_sphere(kRadius, kDensity, m.ceramic, medium));
  const TriangleMesh cube = load_stl(std::string(VF_SOURCE_DIR) + "/meshes/force_sensor.stl", {});
  const double inset = 0.5 * 0.053795 - 0.002;  // the corner collision spheres' centres, from the cube's
  const double z0 = 0.3;
  const int piece = add_mesh_body(*sim, make_mesh_body(cube, steel, 3610.0, 0.002, Vec3(0.2 + inset, inset, z0)));
  sim->initialize();
  const int b = sim->body_index(piece);
  const double top = sim->bodies().position[b].z();  // its centre of mass, a little off the cube's centre
  sim->run_until(0.2);
  ASSERT_EQ(sim->lost_body_ids(), std::vector<int>{0});
  // Until its lowest corner is well below the lost sphere's top (frozen at about -0.05 m):
  while (sim->bodies().position[b].z() - inset > -0.1 && sim->time() < 1.0) sim->step();
  const double t = sim->time();
  ASSERT_LT(t, 1.0) << "it came to rest";
  EXPECT_NEAR(sim->bodies().position[b].z(), top - 0.5 * kG * t * t, 1e-9) << "free fall";
  EXPECT_EQ(sim->bodies().angular_velocity[b].norm(), 0.0);
  sim->run_until(t + 0.1);
  EXPECT_EQ(sim->lost_body_ids(), (std::vector<int>{0, piece}));
}

TEST(WallEscape, WithoutALossDepthABodyFallsOn) {
  const double z0 = 0.05;
  const auto sim = behind_the_wall(make_table(), 0.0, {z0});
  sim->initialize();
  sim->run_until(0.3);
  const double t = sim->time();
  EXPECT_EQ(sim->lost_bodies(), 0);
  EXPECT_NEAR(sim->bodies().position[0].z(), z0 - 0.5 * kG * t * t, 1e-9);
}
