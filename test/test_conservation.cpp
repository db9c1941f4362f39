// Conservation laws: energy in elastic, frictionless collisions in a closed box of walls;
// linear and angular momentum in sphere-sphere impacts with friction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;
constexpr double kDensity = 2520.0;

// Counts the contacts that ended, sphere-sphere and sphere-wall.
struct CollisionCounter : ContactObserver {
  long pairs = 0, walls = 0;
  void on_contact_ended(const ContactRecord& r) override {
    if (r.last.body_b >= 0) ++pairs;
    else ++walls;
  }
};

// One face of a box: a square of half size h around `centre`, front side along `inward`.
TriangleMesh face(const std::string& name, const Vec3& centre, const Vec3& inward, double h) {
  const Vec3 n = inward.normalized();
  const Vec3 u = n.unitOrthogonal();
  const Vec3 v = n.cross(u);  // u x v = n
  std::vector<Vec3> p = {centre - h * u - h * v, centre + h * u - h * v, centre + h * u + h * v,
                         centre - h * u + h * v};
  TriangleMesh m = make_mesh(name, p, {{0, 1, 2}, {0, 2, 3}});
  EXPECT_GT(m.normals[0].dot(n), 0.999);
  return m;
}

void add_box(Simulation& sim, double half, int material) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {-1, 1}) {
      Vec3 c = Vec3::Zero();
      c[axis] = side * half;
      sim.add_wall(face("box" + std::to_string(axis) + (side < 0 ? "-" : "+"), c, -c, half), material);
    }
}

double total_energy(const Simulation& sim) { return sim.kinetic_energy() + sim.elastic_energy(); }

TEST(Conservation, EnergyOfElasticFrictionlessGasInClosedBox) {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  const int w = t.add({"steel", 7800, 210e9, 0.3});
  t.set_pair(c, c, {0.0, 1.0, 0.0, 0.0});
  t.set_pair(c, w, {0.0, 1.0, 0.0, 0.0});
  t.set_pair(w, w, {0.0, 1.0, 0.0, 0.0});
  Settings s;
  s.gravity = Vec3::Zero();
  s.timestep_fraction = 1.0;  // the default: the critical timestep itself
  s.threads = 1;
  Simulation sim(t, s);
  // 64 spheres on a 4 x 4 x 4 lattice in a 100 mm box, random velocities up to 1 m/s and spins;
  // in 0.3 s they collide about 250 times with each other and 300 times with the walls.
  std::mt19937 rng(20220517u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double half = 0.05;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        BodySpec b = solid_sphere(kRadius, kDensity, c, Vec3(-0.0375 + 0.025 * i, -0.0375 + 0.025 * j, -0.0375 + 0.025 * k));
        b.velocity = Vec3(u(rng), u(rng), u(rng));
        b.angular_velocity = 100.0 * Vec3(u(rng), u(rng), u(rng));
        sim.add_body(b);
      }
  add_box(sim, half, w);
  CollisionCounter counter;
  sim.add_observer(&counter);
  for (int b = 0; b < sim.bodies().size(); ++b) sim.watch_body(b);
  sim.initialize();
  const std::vector<Vec3> spin0 = sim.bodies().angular_velocity;
  const double e0 = total_energy(sim);
  ASSERT_GT(e0, 0.0);
  EXPECT_EQ(sim.elastic_energy(), 0.0);  // nothing touches at the start
  double worst = 0.0;
  while (sim.time() < 0.3) {
    sim.step();
    if (sim.steps() % 50 == 0) worst = std::max(worst, std::abs(total_energy(sim) / e0 - 1.0));
  }
  const double e1 = total_energy(sim);
  EXPECT_NEAR(e1 / e0, 1.0, 0.005);
  EXPECT_LT(worst, 0.005);
  // Many collisions of both kinds really happened.
  EXPECT_GT(counter.pairs, 200);
  EXPECT_GT(counter.walls, 200);
  // Nothing escaped the box.
  for (int b = 0; b < sim.bodies().size(); ++b)
    ASSERT_LT(sim.bodies().position[b].cwiseAbs().maxCoeff(), half) << "body " << b;
  // Frictionless: spins are untouched.
  for (int b = 0; b < sim.bodies().size(); ++b)
    EXPECT_LT((sim.bodies().angular_velocity[b] - spin0[b]).norm(), 1e-9 * spin0[b].norm()) << "body " << b;
}

struct Momenta {
  Vec3 linear = Vec3::Zero();
  Vec3 angular = Vec3::Zero();   // about the origin: sum of r x m v + I w
  Vec3 spin = Vec3::Zero();      // sum of I w only
  double linear_scale = 0.0;     // sum of |m v|
  double angular_scale = 0.0;    // sum of |r x m v| + |I w|
};

Momenta momenta(const Simulation& sim) {
  const BodyStore& b = sim.bodies();
  Momenta m;
  for (int i = 0; i < b.size(); ++i) {
    const Vec3 p = b.mass[i] * b.velocity[i];
    const Eigen::Matrix3d r = b.orientation[i].toRotationMatrix();
    const Vec3 L_spin = r * b.inertia[i].cwiseProduct(r.transpose() * b.angular_velocity[i]);
    const Vec3 L_orbit = b.position[i].cross(p);
    m.linear += p;
    m.angular += L_orbit + L_spin;
    m.spin += L_spin;
    m.linear_scale += p.norm();
    m.angular_scale += L_orbit.norm() + L_spin.norm();
  }
  return m;
}

MaterialTable frictional_ceramic() {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  t.set_pair(c, c, {0.41, 0.72, 0.0, 0.0});  // SPEC 4, media-media
  return t;
}

Settings free_space() {
  Settings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  return s;
}

TEST(Conservation, MomentaInObliqueImpactWithFriction) {
  Simulation sim(frictional_ceramic(), free_space());
  // Sphere 0 flies at sphere 1 (at rest, spinning) with an impact parameter of 0.6 diameters,
  // away from the origin so that r x m v matters.
  BodySpec a = solid_sphere(kRadius, kDensity, 0, Vec3(0.02, 0.03, -0.01));
  a.velocity = Vec3(1.0, 0.0, 0.1);
  a.angular_velocity = Vec3(0.0, 0.0, 50.0);
  BodySpec b = solid_sphere(kRadius, kDensity, 0, Vec3(0.0325, 0.03 + 0.006, -0.01 + 0.00125));
  b.angular_velocity = Vec3(-30.0, 20.0, 0.0);
  sim.add_body(a);
  sim.add_body(b);
  CollisionCounter counter;
  sim.add_observer(&counter);
  sim.watch_body(0);
  sim.initialize();
  const Momenta m0 = momenta(sim);
  const double ke0 = sim.kinetic_energy();
  while (sim.time() < 0.02) sim.step();
  const Momenta m1 = momenta(sim);
  ASSERT_EQ(counter.pairs, 1);
  EXPECT_EQ(sim.sphere_contact_count(), 0);
  EXPECT_LT((m1.linear - m0.linear).norm(), 1e-12 * m0.linear_scale);
  EXPECT_LT((m1.angular - m0.angular).norm(), 1e-12 * m0.angular_scale);
  // Friction worked: spin angular momentum was exchanged with orbital, and energy was lost.
  EXPECT_GT((m1.spin - m0.spin).norm(), 0.01 * m0.angular_scale);
  EXPECT_LT(sim.kinetic_energy(), ke0);
  // The struck sphere moves off along the line of centres plus a frictional part.
  EXPECT_GT(sim.bodies().velocity[1].norm(), 0.1);
}

TEST(Conservation, MomentaInFrictionalClusterCollapse) {
  Simulation sim(frictional_ceramic(), free_space());
  // 27 spheres on a 3 x 3 x 3 lattice (spacing 12 mm), thrown together with random spins.
  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 centre(0.05, -0.02, 0.03);
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        const Vec3 x = centre + 0.012 * Vec3(i, j, k);
        BodySpec b = solid_sphere(kRadius, kDensity, 0, x);
        b.velocity = -20.0 * (x - centre) + 0.3 * Vec3(u(rng), u(rng), u(rng)) + Vec3(0.1, 0.0, -0.05);
        b.angular_velocity = 80.0 * Vec3(u(rng), u(rng), u(rng));
        sim.add_body(b);
      }
  CollisionCounter counter;
  sim.add_observer(&counter);
  for (int b = 0; b < sim.bodies().size(); ++b) sim.watch_body(b);
  sim.initialize();
  const std::vector<Vec3> spin0 = sim.bodies().angular_velocity;
  const Momenta m0 = momenta(sim);
  const double ke0 = sim.kinetic_energy();
  double worst_p = 0.0, worst_l = 0.0;
  while (sim.time() < 0.03) {
    sim.step();
    const Momenta m = momenta(sim);
    worst_p = std::max(worst_p, (m.linear - m0.linear).norm() / m0.linear_scale);
    worst_l = std::max(worst_l, (m.angular - m0.angular).norm() / m0.angular_scale);
  }
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_LT(worst_l, 1e-12);
  EXPECT_GT(counter.pairs, 30);
  // Friction torques really exchanged spin and orbital angular momentum.
  double spin_change = 0.0, spin_scale = 0.0;
  for (int b = 0; b < sim.bodies().size(); ++b) {
    spin_change += sim.bodies().inertia[b].x() * (sim.bodies().angular_velocity[b] - spin0[b]).norm();
    spin_scale += sim.bodies().inertia[b].x() * spin0[b].norm();
  }
  EXPECT_GT(spin_change, 0.1 * spin_scale);
  EXPECT_LT(sim.kinetic_energy(), 0.9 * ke0);
}

}  // namespace

// A free sphere spinning about a tilted axis, its orientation turned on request
// (dem.sphere_orientation): it follows the exact rotation exp(w t / 2) to rounding over many
// steps (integrated with the cheaper rotation of spin-only bodies), and stays a unit quaternion.
TEST(Conservation, SpinningSphereOrientationFollowsTheExactRotation) {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  Settings s;
  s.gravity = Vec3::Zero();
  s.timestep = 1e-5;
  s.threads = 1;
  s.sphere_orientation = true;
  Simulation sim(t, s);
  BodySpec spec = solid_sphere(kRadius, kDensity, c, Vec3::Zero());
  const Vec3 w = Vec3(30.0, -55.0, 80.0);   // rad/s
  spec.angular_velocity = w;
  sim.add_body(spec);
  sim.initialize();
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) sim.step();
  const double angle = w.norm() * steps * sim.timestep();
  const Quat exact(Eigen::AngleAxisd(angle, w.normalized()));
  const Quat q = sim.bodies().orientation[0];
  EXPECT_NEAR(std::abs(q.dot(exact)), 1.0, 1e-12) << "after " << angle << " rad";
  EXPECT_NEAR(q.norm(), 1.0, 1e-14);
  EXPECT_LT(q.angularDistance(exact), 1e-9);
}
