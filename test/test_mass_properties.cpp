// Mass properties of closed meshes: the workpieces and the sensor get their mass, centre of
// mass and inertia from their surface meshes.
#include <gtest/gtest.h>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/mass_properties.hpp"

using namespace vf::dem;

namespace {

TriangleMesh box(double ax, double ay, double az, const Vec3& shift) {
  std::vector<Vec3> v;
  for (int k = 0; k < 8; ++k)
    v.push_back(shift + Vec3((k & 1 ? 0.5 : -0.5) * ax, (k & 2 ? 0.5 : -0.5) * ay, (k & 4 ? 0.5 : -0.5) * az));
  // Outward, right-handed faces of the box with corners indexed by bits (x, y, z).
  std::vector<std::array<int, 3>> t = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                       {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return make_mesh("box", v, t);
}

}  // namespace

TEST(MassProperties, BoxMatchesTheClosedForm) {
  const double rho = 3610.0, a = 0.03, b = 0.02, c = 0.01;
  const MassProperties p = mesh_mass_properties(box(a, b, c, Vec3(0.1, -0.2, 0.3)), rho);
  const double m = rho * a * b * c;
  EXPECT_NEAR(p.volume, a * b * c, 1e-15);
  EXPECT_NEAR(p.mass, m, 1e-12);
  EXPECT_NEAR((p.center - Vec3(0.1, -0.2, 0.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.inertia(0, 0), m * (b * b + c * c) / 12.0, 1e-12 * m);
  EXPECT_NEAR(p.inertia(1, 1), m * (a * a + c * c) / 12.0, 1e-12 * m);
  EXPECT_NEAR(p.inertia(2, 2), m * (a * a + b * b) / 12.0, 1e-12 * m);
  EXPECT_NEAR(p.inertia(0, 1), 0.0, 1e-15);
  // Principal moments ascending; the smallest belongs to the longest (x) axis.
  EXPECT_NEAR(p.principal_moments(0), m * (b * b + c * c) / 12.0, 1e-12 * m);
  const Vec3 x_axis = p.principal_to_shape * Vec3::UnitX();
  EXPECT_NEAR(std::abs(x_axis.x()), 1.0, 1e-9);
}

TEST(MassProperties, InsideOutMeshIsRefused) {
  TriangleMesh m = box(0.01, 0.01, 0.01, Vec3::Zero());
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_THROW(mesh_mass_properties(m, 1000.0), ConfigError);
}

TEST(MassProperties, CommittedSensorAndWorkpiecesWeighWhatTheStudySays) {
  const std::string dir = std::string(VF_SOURCE_DIR) + "/meshes/";
  const MassProperties sensor = mesh_mass_properties(load_stl(dir + "force_sensor.stl", {}), 3610.0);
  EXPECT_NEAR(sensor.mass, 0.562, 0.562 * 0.002);   // SPEC 7: 562 g (the contact body adds 0.05 %)
  for (const char* w : {"workpiece_a.stl", "workpiece_b.stl"}) {
    const MassProperties p = mesh_mass_properties(load_stl(dir + w, {}), 5930.0);
    EXPECT_NEAR(p.mass, 0.105, 0.105 * 1e-4) << w;  // SPEC 8: 105 g
    EXPECT_GT(p.principal_moments.minCoeff(), 0.0) << w;
  }
}
