#include "virtual_finishing/dem/bodies.hpp"

namespace vf::dem {

BodySpec solid_sphere(double radius, double density, int material, const Vec3& position) {
  BodySpec b;
  b.spheres.push_back({Vec3::Zero(), radius});
  b.material = material;
  b.mass = density * 4.0 / 3.0 * kPi * radius * radius * radius;
  b.inertia = Vec3::Constant(0.4 * b.mass * radius * radius);
  b.stiffness_length = 2.0 * radius;
  b.position = position;
  return b;
}

bool orientation_acts_on_nothing(const std::vector<SphereSpec>& spheres, const Vec3& principal_moments) {
  const Vec3& m = principal_moments;
  return spheres.size() == 1 && spheres.front().offset.isZero(0.0) && m.x() == m.y() && m.y() == m.z();
}

}  // namespace vf::dem
