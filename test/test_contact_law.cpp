// Unit tests of the contact law of SPEC section 5 (LinearSpringDashpot, damping from
// restitution) and the restitution it produces in head-on impacts run by the engine.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "virtual_finishing/dem/contact_law.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;      // m, RS 11 G sphere (10 mm)
constexpr double kDensity = 2520.0;    // kg/m^3, ceramic (SPEC 2)

// k_n = 1e4 N/m, c_n = 2 N s/m, mu = 0.4.
const ContactCoefficients kCoef{1.0e4, 2.0, 0.4};

TEST(LinearSpringDashpot, NormalForceIsSpringPlusDashpotWhileLoading) {
  Vec3 spring = Vec3::Zero();
  const ContactForce f = LinearSpringDashpot::apply(kCoef, 1e-4, 0.05, Vec3::UnitZ(), Vec3::Zero(), 1e-5, spring);
  EXPECT_DOUBLE_EQ(f.normal, 1.0e4 * 1e-4 + 2.0 * 0.05);
  EXPECT_TRUE(f.force.isApprox(Vec3(0, 0, f.normal)));
  EXPECT_FALSE(f.slipping);
}

TEST(LinearSpringDashpot, NeverAttractiveWhileSeparatingFast) {
  // k s = 1 N, c ds/dt = -20 N: the sum is clamped to 0, never pulling the bodies together.
  Vec3 spring = Vec3::Zero();
  const ContactForce f = LinearSpringDashpot::apply(kCoef, 1e-4, -10.0, Vec3::UnitZ(), Vec3::Zero(), 1e-5, spring);
  EXPECT_EQ(f.normal, 0.0);
  EXPECT_GE(f.force.dot(Vec3::UnitZ()), 0.0);
  EXPECT_EQ(f.force.norm(), 0.0);

  // With a loaded tangential spring the tangential force must vanish too (mu * 0 = 0).
  Vec3 loaded(1e-5, 0.0, 0.0);
  const ContactForce g = LinearSpringDashpot::apply(kCoef, 1e-4, -10.0, Vec3::UnitZ(), Vec3::Zero(), 1e-5, loaded);
  EXPECT_EQ(g.normal, 0.0);
  EXPECT_EQ(g.tangential.norm(), 0.0);
  EXPECT_GE(g.force.z(), 0.0);
}

TEST(LinearSpringDashpot, TangentialSpringBelowCoulombLimitSticks) {
  // F_n = 1 N, limit 0.4 N; spring 2e-5 m gives 0.2 N.
  Vec3 spring(2e-5, 0.0, 0.0);
  const ContactForce f = LinearSpringDashpot::apply(kCoef, 1e-4, 0.0, Vec3::UnitZ(), Vec3::Zero(), 1e-5, spring);
  EXPECT_FALSE(f.slipping);
  EXPECT_NEAR(f.tangential.x(), -0.2, 1e-12);
  EXPECT_NEAR(spring.x(), 2e-5, 1e-18);
  // The spring grows by slip velocity x dt.
  const Vec3 slip(0.0, 0.5, 0.0);
  const ContactForce g = LinearSpringDashpot::apply(kCoef, 1e-4, 0.0, Vec3::UnitZ(), slip, 1e-5, spring);
  EXPECT_FALSE(g.slipping);
  EXPECT_NEAR(spring.y(), 0.5e-5, 1e-18);
  EXPECT_TRUE(g.tangential.isApprox(-1.0e4 * spring, 1e-12));
}

TEST(LinearSpringDashpot, CoulombTruncationLimitsForceAndSpring) {
  // F_n = k s = 1 N, limit mu F_n = 0.4 N; the spring (1e-3 m) would give 10 N.
  const Vec3 dir = Vec3(3.0, -4.0, 0.0).normalized();
  Vec3 spring = 1e-3 * dir;
  const ContactForce f = LinearSpringDashpot::apply(kCoef, 1e-4, 0.0, Vec3::UnitZ(), Vec3::Zero(), 1e-5, spring);
  EXPECT_TRUE(f.slipping);
  EXPECT_NEAR(f.normal, 1.0, 1e-12);
  EXPECT_NEAR(f.tangential.norm(), 0.4 * f.normal, 1e-12);
  EXPECT_LE(f.tangential.norm(), kCoef.mu * f.normal * (1.0 + 1e-12));
  // Opposes the displacement, and the spring is truncated to the limit: k |s_t| = mu F_n.
  EXPECT_NEAR(f.tangential.normalized().dot(-dir), 1.0, 1e-12);
  EXPECT_NEAR(kCoef.k_n * spring.norm(), 0.4, 1e-12);
  EXPECT_NEAR(spring.normalized().dot(dir), 1.0, 1e-12);

  // Many slipping steps in a row never exceed the limit either.
  for (int i = 0; i < 100; ++i) {
    const ContactForce g =
        LinearSpringDashpot::apply(kCoef, 1e-4, 0.0, Vec3::UnitZ(), Vec3(1.0, 2.0, 0.0), 1e-4, spring);
    ASSERT_LE(g.tangential.norm(), kCoef.mu * g.normal * (1.0 + 1e-12));
  }
}

TEST(LinearSpringDashpot, SpringRotatedIntoTangentPlaneKeepsItsLength) {
  // The spring of the last step, 1e-5 m long, has a component along the new normal.
  const Vec3 n = Vec3(0.3, 0.1, 1.0).normalized();
  const Vec3 old(1e-5 / std::sqrt(2.0), 0.0, 1e-5 / std::sqrt(2.0));
  Vec3 spring = old;
  const ContactForce f = LinearSpringDashpot::apply(kCoef, 1e-4, 0.0, n, Vec3::Zero(), 1e-5, spring);
  EXPECT_NEAR(spring.dot(n), 0.0, 1e-18);
  EXPECT_NEAR(spring.norm(), old.norm(), 1e-18);
  // It keeps the direction of the tangential part of the old spring.
  const Vec3 tangential_part = old - old.dot(n) * n;
  EXPECT_NEAR(spring.normalized().dot(tangential_part.normalized()), 1.0, 1e-12);
  // The force it gives lies in the tangent plane.
  EXPECT_NEAR(f.tangential.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(f.tangential.norm(), kCoef.k_n * old.norm(), 1e-12);
}

// The force loops' cross product (types.hpp) replaces Eigen's for speed only: runs must stay
// the same to the bit, so it must round exactly as Eigen's does, also at extreme magnitudes.
TEST(CrossProduct, SameBitsAsEigens) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-12.0, 6.0);
  auto random_vector = [&] {
    return Vec3(unit(rng) * std::pow(10.0, exponent(rng)), unit(rng) * std::pow(10.0, exponent(rng)),
                unit(rng) * std::pow(10.0, exponent(rng)));
  };
  for (int trial = 0; trial < 10000; ++trial) {
    const Vec3 a = random_vector(), b = random_vector(), c = random_vector();
    const Vec3 eigen = a.cross(b), ours = cross(a, b);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(ours[k], eigen[k]) << "a = " << a.transpose() << ", b = " << b.transpose();
    // As the loops use it: on a difference, inside a sum.
    const Vec3 eigen_sum = c + a.cross(b - c), our_sum = c + cross(a, b - c);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(our_sum[k], eigen_sum[k]);
  }
}

TEST(DampingRatio, MatchesFormulaFromRestitution) {
  for (double e : {0.05, 0.3, 0.72, 0.76, 0.95, 0.999}) {
    const double l = std::log(e);
    EXPECT_NEAR(damping_ratio_from_restitution(e), -l / std::sqrt(kPi * kPi + l * l), 1e-15) << "e = " << e;
    // A free linear spring-dashpot oscillator with this zeta rebounds with exactly e.
    const double z = damping_ratio_from_restitution(e);
    EXPECT_NEAR(std::exp(-z * kPi / std::sqrt(1.0 - z * z)), e, 1e-12) << "e = " << e;
  }
  EXPECT_EQ(damping_ratio_from_restitution(1.0), 0.0);
  // Spot values: e = 0.72 -> 0.104, e = 0.95 -> 0.0163.
  EXPECT_NEAR(damping_ratio_from_restitution(0.72), 0.1040, 2e-4);
  EXPECT_NEAR(damping_ratio_from_restitution(0.95), 0.01633, 1e-4);
}

TEST(DampingRatio, MaterialTableAndCoefficientsUseIt) {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  t.set_pair(c, c, {0.41, 0.72, 0.0, 0.0});
  EXPECT_NEAR(t.pair(c, c).damping_ratio, damping_ratio_from_restitution(0.72), 1e-15);
  const ContactCoefficients k = make_coefficients(3.0e5, 1e-3, 0.1, 0.41);
  EXPECT_NEAR(k.c_n, 2.0 * 0.1 * std::sqrt(1e-3 * 3.0e5), 1e-12);
  EXPECT_EQ(k.k_n, 3.0e5);
  EXPECT_EQ(k.mu, 0.41);
}

// Two equal spheres meet head-on (no gravity, no friction); returns the measured restitution.
double head_on_restitution(double e) {
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  t.set_pair(c, c, {0.0, e, 0.0, 0.0});
  Settings s;
  s.gravity = Vec3::Zero();
  s.timestep_fraction = 0.25;
  s.threads = 1;
  Simulation sim(t, s);
  const double v0 = 0.5;
  BodySpec a = solid_sphere(kRadius, kDensity, c, Vec3(-kRadius - 1e-4, 0, 0));
  a.velocity = Vec3(v0, 0, 0);
  BodySpec b = solid_sphere(kRadius, kDensity, c, Vec3(kRadius + 1e-4, 0, 0));
  b.velocity = Vec3(-v0, 0, 0);
  sim.add_body(a);
  sim.add_body(b);
  sim.initialize();
  bool touched = false;
  for (int i = 0; i < 200000; ++i) {
    sim.step();
    const int n = sim.sphere_contact_count();
    if (n > 0) touched = true;
    if (touched && n == 0) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(sim.sphere_contact_count(), 0);
  for (int i = 0; i < 10; ++i) sim.step();  // free flight: nothing changes any more
  const Vec3 va = sim.bodies().velocity[0], vb = sim.bodies().velocity[1];
  EXPECT_LT(va.x(), 0.0);  // rebounded
  EXPECT_GT(vb.x(), 0.0);
  EXPECT_NEAR(va.x() + vb.x(), 0.0, 1e-14);  // equal masses: momentum stays zero
  EXPECT_NEAR(va.tail<2>().norm() + vb.tail<2>().norm(), 0.0, 1e-14);
  return (vb.x() - va.x()) / (2.0 * v0);
}

TEST(Restitution, HeadOnSphereSphereMatchesConfigured) {
  for (double e : {0.72, 0.95}) {
    const double measured = head_on_restitution(e);
    EXPECT_NEAR(measured / e, 1.0, 0.025) << "configured e = " << e << ", measured " << measured;
    // The clamp to a non-attractive force can only shorten the unloading, so e never drops.
    EXPECT_GT(measured, e * (1.0 - 1e-3)) << "configured e = " << e;
  }
  // At e = 0.72 the dashpot would pull at the end of the unloading; the clamp cuts that off
  // and the rebound is measurably livelier (about +2 %).
  EXPECT_GT(head_on_restitution(0.72) / 0.72, 1.005);
}

TEST(Restitution, ElasticHeadOnIsPerfectlyElastic) {
  EXPECT_NEAR(head_on_restitution(1.0), 1.0, 1e-3);
}

TEST(Restitution, HeadOnSphereWallUsesWallAsInfiniteMass) {
  // A sphere hits a polyurethane plate normally; m* = m for the wall (SPEC 5).
  const double e = 0.76;
  MaterialTable t;
  const int c = t.add({"ceramic", kDensity, 77e9, 0.19});
  const int pu = t.add({"polyurethane", 1250, 0.1e9, 0.45});
  t.set_pair(c, c, {0.41, 0.72, 0.0, 0.0});
  t.set_pair(c, pu, {0.0, e, 0.0, 0.0});
  Settings s;
  s.gravity = Vec3::Zero();
  s.timestep_fraction = 0.25;
  s.threads = 1;
  Simulation sim(t, s);
  BodySpec a = solid_sphere(kRadius, kDensity, c, Vec3(0, 0, kRadius + 1e-4));
  a.velocity = Vec3(0, 0, -0.5);
  sim.add_body(a);
  sim.add_wall(make_plate("plate", 0.05, 0.05, 0.0, 4, 4), pu);
  sim.initialize();
  bool touched = false;
  for (int i = 0; i < 200000; ++i) {
    sim.step();
    const int n = sim.wall_contact_count(0);
    if (n > 0) touched = true;
    if (touched && n == 0) break;
  }
  ASSERT_TRUE(touched);
  const double measured = sim.bodies().velocity[0].z() / 0.5;
  EXPECT_NEAR(measured / e, 1.0, 0.025) << "measured " << measured;
  EXPECT_GT(measured, e * (1.0 - 1e-3));
}

}  // namespace
