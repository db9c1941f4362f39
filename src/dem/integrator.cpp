// Velocity Verlet for translation; for rotation, half kicks of the angular momentum and a
// drift that turns the orientation at the angular velocity of the mid-step orientation, so
// that torque-free asymmetric bodies keep their angular momentum and energy.
#include <cmath>

#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/simulation.hpp"

namespace vf::dem {

namespace {

// Rotation by the vector w * dt as a unit quaternion.
inline Quat rotation_quaternion(const Vec3& w, double dt) {
  const double angle = w.norm() * dt;
  if (angle < 1e-300) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, w / w.norm()));
}

// The same rotation from the series of cos(x) and sin(x)/x (x = |w| dt / 2) to x^8, which
// are exact to rounding for x < 0.01 (a step turns a body by far less) and need neither sincos
// nor a square root. Not bit-identical to the above, so used only where the orientation acts
// on nothing (Simulation::spin_only_).
inline Quat small_rotation_quaternion(const Vec3& w, double dt) {
  const double half_dt = 0.5 * dt;
  const double x2 = w.squaredNorm() * half_dt * half_dt;
  if (!(x2 < 1e-4)) return rotation_quaternion(w, dt);
  // Products with the reciprocals: seven chained divisions were most of a body's drift.
  const double c = 1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0) * (1.0 - x2 * (1.0 / 56.0))));
  const double sinc =
      1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0))));
  const Vec3 v = w * (sinc * half_dt);
  return Quat(c, v.x(), v.y(), v.z());
}

inline bool isotropic(const Vec3& inertia) {
  return inertia.x() == inertia.y() && inertia.y() == inertia.z();
}

// World angular velocity of a body with world angular momentum L in orientation q.
inline Vec3 omega_from_momentum(const Quat& q, const Vec3& inv_inertia, const Vec3& L) {
  return q * inv_inertia.cwiseProduct(q.conjugate() * L);
}

inline Vec3 momentum_from_omega(const Quat& q, const Vec3& inertia, const Vec3& w) {
  return q * inertia.cwiseProduct(q.conjugate() * w);
}

// Kick of a body with isotropic inertia, and drift of a spin-only body (a centred sphere, whose
// orientation acts on nothing): small enough to be inlined into the loops over the media, nearly
// all of them such bodies, without the general body's calls and branches. drift_body's isotropic
// case turns the orientation exactly (sincos); this series agrees with it to rounding.
inline void kick_sphere_body(Vec3& velocity, Vec3& angular_velocity, const Vec3& force, const Vec3& torque,
                             double inv_mass, double inv_inertia, double h) {
  velocity += force * (inv_mass * h);
  angular_velocity += torque * (inv_inertia * h);
}

inline void drift_sphere_body(Vec3& position, Quat& orientation, const Vec3& velocity, const Vec3& angular_velocity,
                              double dt) {
  position += velocity * dt;
  // A unit rotation of a unit quaternion is unit to rounding: the first-order correction
  // (3 - |q|^2) / 2 keeps it there without the square root and division of normalized().
  Quat q = small_rotation_quaternion(angular_velocity, dt) * orientation;
  q.coeffs() *= 0.5 * (3.0 - q.squaredNorm());
  orientation = q;
}

}  // namespace

// The half kick of body b: momentum from this step's force and torque over h.
inline void Simulation::kick_body(int b, double h) {
  if (isotropic(bodies_.inertia[b])) {
    kick_sphere_body(bodies_.velocity[b], bodies_.angular_velocity[b], bodies_.force[b], bodies_.torque[b],
                     bodies_.inv_mass[b], bodies_.inv_inertia[b].x(), h);
    return;
  }
  bodies_.velocity[b] += bodies_.force[b] * (bodies_.inv_mass[b] * h);
  const Quat& q = bodies_.orientation[b];
  const Vec3 L = momentum_from_omega(q, bodies_.inertia[b], bodies_.angular_velocity[b]) + bodies_.torque[b] * h;
  bodies_.angular_velocity[b] = omega_from_momentum(q, bodies_.inv_inertia[b], L);
}

inline void Simulation::drift_body(int b, double dt) {
  bodies_.position[b] += bodies_.velocity[b] * dt;
  const Quat q0 = bodies_.orientation[b];
  const Vec3 w0 = bodies_.angular_velocity[b];
  if (isotropic(bodies_.inertia[b])) {
    bodies_.orientation[b] = (rotation_quaternion(w0, dt) * q0).normalized();
    return;
  }
  // Free rotation over the step: L is constant, the orientation turns at the angular velocity
  // of the mid-step orientation (two fixed-point passes make it second order).
  const Vec3 L = momentum_from_omega(q0, bodies_.inertia[b], w0);
  Vec3 w_mid = w0;
  for (int pass = 0; pass < 2; ++pass) {
    const Quat q_mid = (rotation_quaternion(w_mid, 0.5 * dt) * q0).normalized();
    w_mid = omega_from_momentum(q_mid, bodies_.inv_inertia[b], L);
  }
  const Quat q1 = (rotation_quaternion(w_mid, dt) * q0).normalized();
  bodies_.orientation[b] = q1;
  bodies_.angular_velocity[b] = omega_from_momentum(q1, bodies_.inv_inertia[b], L);
}

void Simulation::kick(double h) {
  const int nb = bodies_.size();
#pragma omp parallel for schedule(static) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b) {
    if (bodies_.inv_mass[b] == 0.0) continue;
    if (spin_only_[b])
      kick_sphere_body(bodies_.velocity[b], bodies_.angular_velocity[b], bodies_.force[b], bodies_.torque[b],
                       bodies_.inv_mass[b], bodies_.inv_inertia[b].x(), h);
    else
      kick_body(b, h);
  }
}

// The first half of a step in one pass over the bodies (each body's data is read once):
// half kick, drift, the world positions of the body's spheres, and whether one of them has
// moved so far that the neighbour list must be rebuilt.
bool Simulation::kick_drift_place(double h, double dt) {
  const int nb = bodies_.size();
  const bool check = neighbors_.built_for(spheres_.size());
  const bool records = check && motion_.size() == static_cast<std::size_t>(spheres_.size());
  int moved = check ? 0 : 1;
#pragma omp parallel for schedule(static) reduction(max : moved) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b) {
    // A centred sphere has its own path to the end, placing and checking its one sphere: going
    // through place_spheres and the loop over the body's spheres below cost 8 % of the benchmark
    // (four side-by-side pairs of runs, one thread each).
    if (spin_only_[b]) {
      if (bodies_.inv_mass[b] != 0.0) {
        kick_sphere_body(bodies_.velocity[b], bodies_.angular_velocity[b], bodies_.force[b], bodies_.torque[b],
                         bodies_.inv_mass[b], bodies_.inv_inertia[b].x(), h);
        drift_sphere_body(bodies_.position[b], bodies_.orientation[b], bodies_.velocity[b],
                          bodies_.angular_velocity[b], dt);
      }
      const int s = bodies_.first_sphere[b];
      spheres_.position[s] = bodies_.position[b];
      if (check && neighbors_.moved_too_far(s, spheres_.position[s])) moved = 1;
      if (records) fill_motion(motion_[neighbors_.row_of(s)], s);
      continue;
    }
    if (bodies_.inv_mass[b] != 0.0) {
      kick_body(b, h);
      drift_body(b, dt);
    }
    place_spheres(b);
    if (check)
      for (int s = bodies_.first_sphere[b], s1 = s + bodies_.sphere_count[b]; s < s1; ++s) {
        if (neighbors_.moved_too_far(s, spheres_.position[s])) moved = 1;
        if (records) fill_motion(motion_[neighbors_.row_of(s)], s);
      }
  }
  // A rebuild reorders the rows: the force loop then copies the records anew.
  motion_current_ = records && moved == 0;
  return moved != 0;
}

void Simulation::place_spheres(int b) {
  const int s0 = bodies_.first_sphere[b], s1 = s0 + bodies_.sphere_count[b];
  for (int s = s0; s < s1; ++s)
    // A sphere body's only sphere sits at its centre: no rotation needed (the result is the same).
    spheres_.position[s] = spheres_.offset[s].isZero(0.0) ? bodies_.position[b]
                                                         : Vec3(bodies_.position[b] + bodies_.orientation[b] * spheres_.offset[s]);
}

void Simulation::apply_constraints_position() {
  for (const DistanceConstraint& c : constraints_) {
    const Vec3 d = bodies_.position[c.body] - c.pivot;
    bodies_.position[c.body] = c.pivot + d * (c.length / d.norm());
  }
}

void Simulation::apply_constraints_velocity() {
  for (const DistanceConstraint& c : constraints_) {
    const Vec3 u = (bodies_.position[c.body] - c.pivot).normalized();
    bodies_.velocity[c.body] -= bodies_.velocity[c.body].dot(u) * u;
  }
}

}  // namespace vf::dem
