// The process fluid (dem.yaml `fluid:`): a ceramic sphere sinks at the textbook terminal speed
// in the Newton and in the Stokes regime, a body lighter than the fluid floats with the share
// Archimedes gives below the surface, and above the surface nothing changes.
#include <gtest/gtest.h>

#include <cmath>

#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;  // m
constexpr double kDensity = 2520.0;  // kg/m^3, the media's ceramic
constexpr double kG = 9.81;

struct Fall {
  double speed;  // m/s, downwards
  double z;      // m
  double t;      // s, the time reached (run_until ends on a whole step)
};

// A sphere of `density` released at rest at z0 in a pool of `fluid` (no walls); after t.
Fall fall(double density, const ProcessFluid& fluid, double z0, double t) {
  MaterialTable table;
  const int m = table.add({"ceramic", density, 77e9, 0.19});
  table.set_pair(m, m, {0.4, 0.7, 0.0, 0.0});
  Settings s;
  s.threads = 1;
  s.fluid = fluid;
  Simulation sim(table, s);
  sim.add_body(solid_sphere(kRadius, density, m, Vec3(0.0, 0.0, z0)));
  sim.initialize();
  sim.run_until(t);
  return {-sim.bodies().velocity[0].z(), sim.bodies().position[0].z(), sim.time()};
}

ProcessFluid pool(double density, double viscosity, double level) {
  ProcessFluid f;
  f.density = density;
  f.viscosity = viscosity;
  f.level = level;
  return f;
}

TEST(ProcessFluid, ASphereSinksAtTheNewtonTerminalSpeedInWater) {
  // Re ~ 7000: C_d = 0.44, so v_t = sqrt(2 (rho - rho_f) V g / (rho_f C_d A)) = 0.672 m/s.
  const double volume = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3), area = M_PI * kRadius * kRadius;
  const double expected = std::sqrt(2.0 * (kDensity - 1000.0) * volume * kG / (1000.0 * 0.44 * area));
  const Fall f = fall(kDensity, pool(1000.0, 1e-3, 10.0), 0.0, 1.0);
  EXPECT_NEAR(f.speed / expected, 1.0, 0.01);
}

TEST(ProcessFluid, ASphereSinksAtTheStokesTerminalSpeedInAViscousFluid) {
  // 10 Pa s: Re ~ 0.01, v_t = 2/9 (rho - rho_f) g r^2 / mu (the inertial correction is 0.6 %).
  const double expected = 2.0 / 9.0 * (kDensity - 1260.0) * kG * kRadius * kRadius / 10.0;
  const Fall f = fall(kDensity, pool(1260.0, 10.0, 10.0), 0.0, 0.1);
  EXPECT_NEAR(f.speed / expected, 1.0, 0.01);
}

TEST(ProcessFluid, ABodyLighterThanTheFluidFloatsWithArchimedesShareBelowTheSurface) {
  // Released 2 cm deep, it rises, overshoots and settles with rho / rho_f = 0.84 of its volume
  // below the level. (In a fluid as thin as water it bobs for seconds: nothing but the drag
  // damps it; at 1 Pa s that takes some 0.01 s.)
  const ProcessFluid f = pool(3000.0, 1.0, 0.0);
  const Fall rest = fall(kDensity, f, -0.02, 1.0);
  EXPECT_LT(std::abs(rest.speed), 1e-3);
  // A cap of height h = x r holds x^2 (3 - x) / 4 of the sphere: 0.84 for x = 1.49336, so the
  // centre floats 0.49336 r below the level.
  EXPECT_NEAR(rest.z, -0.49336 * kRadius, 0.01 * kRadius);
}

TEST(ProcessFluid, AboveTheLevelABodyFallsFreely) {
  const Fall dry = fall(kDensity, pool(1000.0, 1e-3, 0.0), 0.5, 0.2);  // 0.2 m down to z = 0.3
  EXPECT_NEAR(dry.speed, kG * dry.t, 1e-9);
  const Fall none = fall(kDensity, ProcessFluid(), -0.5, 0.2);  // the default has no fluid
  EXPECT_NEAR(none.speed, kG * none.t, 1e-9);
}

}  // namespace
