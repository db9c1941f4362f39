// The contact law of SPEC section 5 as a small value type applied inside the force loops:
// linear spring-dashpot in the normal direction (never attractive) and a linear tangential
// spring on the accumulated displacement, Coulomb-limited by truncation on slip.
#pragma once

#include <algorithm>
#include <cmath>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

// Parameters of one contact, assembled from the two bodies and their material pair.
struct ContactCoefficients {
  double k_n;   // normal stiffness, N/m (k_t = k_n)
  double c_n;   // normal damping, N s/m
  double mu;    // Coulomb friction coefficient, -
};

// Series stiffness of two springs k1, k2 (N/m).
inline double series_stiffness(double k1, double k2) { return k1 * k2 / (k1 + k2); }

// Effective mass m1 m2 / (m1 + m2); an inverse mass of 0 stands for an immovable body.
inline double effective_mass(double inv_m1, double inv_m2) { return 1.0 / (inv_m1 + inv_m2); }

inline ContactCoefficients make_coefficients(double k_n, double m_eff, double zeta, double mu) {
  return {k_n, 2.0 * zeta * std::sqrt(m_eff * k_n), mu};
}

// What one evaluation of the law returns: the force on body A (normal points from B to A).
struct ContactForce {
  Vec3 force;         // N, total force on A
  double normal;      // N, F_n >= 0
  Vec3 tangential;    // N, F_t on A
  bool slipping;      // the Coulomb limit was reached
};

struct LinearSpringDashpot {
  // overlap s_n (m, > 0), overlap rate ds_n/dt (m/s, > 0 when approaching), unit normal n
  // (from B to A), tangential relative velocity of A w.r.t. B at the contact (m/s), and the
  // tangential spring `spring` (m) that is rotated into the tangent plane and updated.
  static ContactForce apply(const ContactCoefficients& c, double overlap, double overlap_rate,
                            const Vec3& n, const Vec3& slip_velocity, double dt, Vec3& spring) {
    ContactForce out;
    out.normal = std::max(0.0, c.k_n * overlap + c.c_n * overlap_rate);

    // Keep the spring in the current tangent plane without changing its length.
    const double old_len2 = spring.squaredNorm();
    spring -= spring.dot(n) * n;
    const double new_len2 = spring.squaredNorm();
    if (new_len2 > 0.0) spring *= std::sqrt(old_len2 / new_len2);
    spring += slip_velocity * dt;

    Vec3 ft = -c.k_n * spring;
    const double limit = c.mu * out.normal;
    const double ft2 = ft.squaredNorm();
    out.slipping = ft2 > limit * limit;
    if (out.slipping) {
      ft *= limit / std::sqrt(ft2);
      spring = -ft / c.k_n;
    }
    out.tangential = ft;
    out.force = out.normal * n + ft;
    return out;
  }
};

// Rolling resistance as a constant directional torque (CDT, e.g. Ai et al. 2011, model A): on
// body A, -mu_r R* F_n along the rolling of A relative to B (w_rel = w_A - w_B without its
// twist about the normal n, which rolling resistance does not oppose); body B gets the opposite.
// A constant torque overshoots when the relative rolling has nearly stopped and then flips it
// every step: it is capped at what stops the rolling within the step, `inv_inertia_sum` being
// 1/I_A + 1/I_B (the largest principal 1/I of each; 0 for a wall).
struct RollingResistance {
  static Vec3 torque(double mu_r, double r_eff, double normal_force, const Vec3& n, const Vec3& w_ab,
                     double inv_inertia_sum, double dt) {
    const Vec3 w_rel = w_ab - w_ab.dot(n) * n;
    const double w = w_rel.norm();
    if (!(w > 0.0) || !(mu_r > 0.0)) return Vec3::Zero();
    const double limit = inv_inertia_sum > 0.0 ? w / (inv_inertia_sum * dt) : mu_r * r_eff * normal_force;
    return w_rel * (-std::min(mu_r * r_eff * normal_force, limit) / w);
  }
};

}  // namespace vf::dem
