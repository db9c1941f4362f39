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
// nor a square root (in a 30 kg RS 07/15 ZS bed sincos alone took an eighth of the bodies' drift: perf).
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

// A unit rotation of a unit quaternion is unit to rounding: the first-order correction
// (3 - |q|^2) / 2 keeps it there without the square root and division of normalized().
inline Quat renormalized(Quat q) {
  q.coeffs() *= 0.5 * (3.0 - q.squaredNorm());
  return q;
}

// q turned by the rotation vector w * dt.
inline Quat turned(const Quat& q, const Vec3& w, double dt) {
  return renormalized(small_rotation_quaternion(w, dt) * q);
}

inline bool isotropic(const Vec3& inertia) {
  return inertia.x() == inertia.y() && inertia.y() == inertia.z();
}

// v turned by the unit quaternion q: Eigen's formula (Quaternion::_transformVector) with the
// cross products of types.hpp, inlined instead of called.
inline Vec3 rotated(const Quat& q, const Vec3& v) {
  const Vec3 u = q.vec();
  Vec3 uv = cross(u, v);
  uv += uv;
  return v + q.w() * uv + cross(u, uv);
}

// World angular velocity of a body with world angular momentum L in orientation q.
inline Vec3 omega_from_momentum(const Quat& q, const Vec3& inv_inertia, const Vec3& L) {
  return rotated(q, inv_inertia.cwiseProduct(rotated(q.conjugate(), L)));
}

inline Vec3 momentum_from_omega(const Quat& q, const Vec3& inertia, const Vec3& w) {
  return rotated(q, inertia.cwiseProduct(rotated(q.conjugate(), w)));
}

// Kick and drift of a body with isotropic inertia, whose angular velocity is constant between
// kicks: small enough to be inlined into the loops over the media, nearly all of them such
// bodies (centred spheres), without the general body's calls and branches.
inline void kick_sphere_body(Vec3& velocity, Vec3& angular_velocity, const Vec3& force, const Vec3& torque,
                             double inv_mass, double inv_inertia, double h) {
  velocity += force * (inv_mass * h);
  angular_velocity += torque * (inv_inertia * h);
}

inline void drift_sphere_body(Vec3& position, Quat& orientation, const Vec3& velocity, const Vec3& angular_velocity,
                              double dt) {
  position += velocity * dt;
  orientation = turned(orientation, angular_velocity, dt);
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
  bodies_.angular_velocity[b] = omega_from_momentum(bodies_.orientation[b], bodies_.inv_inertia[b], kicked_momentum(b, h));
}

// World angular momentum of body b after a half kick over h by this step's torque.
inline Vec3 Simulation::kicked_momentum(int b, double h) const {
  return momentum_from_omega(bodies_.orientation[b], bodies_.inertia[b], bodies_.angular_velocity[b]) +
         bodies_.torque[b] * h;
}

// The half kick and the drift of body b in one pass: the body turns at the angular momentum
// the kick left, without a round trip through the angular velocity (reading back the angular
// velocity just stored stalled the drift on a store-to-load forward: perf, 30 kg of RS 07/15 ZS).
inline void Simulation::kick_drift_body(int b, double h, double dt) {
  Vec3& v = bodies_.velocity[b];
  Vec3& w = bodies_.angular_velocity[b];
  if (isotropic(bodies_.inertia[b])) {
    kick_sphere_body(v, w, bodies_.force[b], bodies_.torque[b], bodies_.inv_mass[b], bodies_.inv_inertia[b].x(), h);
    drift_sphere_body(bodies_.position[b], bodies_.orientation[b], v, w, dt);
    return;
  }
  v += bodies_.force[b] * (bodies_.inv_mass[b] * h);
  bodies_.position[b] += v * dt;
  const Quat q0 = bodies_.orientation[b];
  // Free rotation over the step: L is constant, the orientation turns at the angular velocity
  // of the mid-step orientation (two fixed-point passes make it second order).
  const Vec3 L = kicked_momentum(b, h);
  const Vec3& inv_inertia = bodies_.inv_inertia[b];
  Vec3 w_mid = omega_from_momentum(q0, inv_inertia, L);
  for (int pass = 0; pass < 2; ++pass) w_mid = omega_from_momentum(turned(q0, w_mid, 0.5 * dt), inv_inertia, L);
  const Quat q1 = turned(q0, w_mid, dt);
  bodies_.orientation[b] = q1;
  w = omega_from_momentum(q1, inv_inertia, L);
}

// The second half kick, which also finds the first body that moves too fast or not finitely
// while its velocities are at hand (a pass of its own over the bodies cost 1 % of the benchmark).
int Simulation::kick(double h) {
  const int nb = bodies_.size();
  int bad = nb;
#pragma omp parallel for schedule(static) reduction(min : bad) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b) {
    if (bodies_.inv_mass[b] != 0.0) {
      if (spin_only_[b])
        kick_sphere_body(bodies_.velocity[b], bodies_.angular_velocity[b], bodies_.force[b], bodies_.torque[b],
                         bodies_.inv_mass[b], bodies_.inv_inertia[b].x(), h);
      else
        kick_body(b, h);
    }
    if (!moving_sanely(b) && b < bad) bad = b;
  }
  return bad;
}

// The first half of a step in one pass over the bodies (each body's data is read once):
// half kick, drift, the world positions of the body's spheres, and whether one of them has
// moved so far that the neighbour list must be rebuilt.
bool Simulation::kick_drift_place(double h, double dt) {
  const int nb = bodies_.size();
  const bool check = neighbors_.built_for(spheres_.size());
  const bool records = check && motion_.size() == static_cast<std::size_t>(spheres_.size());
  int moved = check ? 0 : 1;
  const bool turn_spheres = settings_.sphere_orientation;
#pragma omp parallel for schedule(static) reduction(max : moved) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b) {
    // A centred sphere has its own path to the end, placing and checking its one sphere: going
    // through place_spheres and the loop over the body's spheres below cost 8 % of the benchmark
    // (four side-by-side pairs of runs, one thread each). Its orientation acts on nothing and
    // is turned only on request: turning it was a third of this loop (perf, benchmark case).
    if (spin_only_[b]) {
      if (bodies_.inv_mass[b] != 0.0) {
        kick_sphere_body(bodies_.velocity[b], bodies_.angular_velocity[b], bodies_.force[b], bodies_.torque[b],
                         bodies_.inv_mass[b], bodies_.inv_inertia[b].x(), h);
        bodies_.position[b] += bodies_.velocity[b] * dt;
        if (turn_spheres) bodies_.orientation[b] = turned(bodies_.orientation[b], bodies_.angular_velocity[b], dt);
      }
      const int s = bodies_.first_sphere[b];
      spheres_.position[s] = bodies_.position[b];
      if (check && neighbors_.moved_too_far(s, spheres_.position[s])) moved = 1;
      if (records) fill_motion(motion_[neighbors_.row_of(s)], s);
      continue;
    }
    if (bodies_.inv_mass[b] != 0.0) kick_drift_body(b, h, dt);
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
