// The contact record stream: what observers (ROS nodes, the sensor, the predictor) see.
#pragma once

#include <vector>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

// The state of one contact in the current step: between spheres of two bodies (mesh = -1),
// or between a sphere and a triangle of a wall (mesh >= 0; body_b = -1 for a machine wall, or
// the body whose surface the wall is). Bodies and spheres are named by this step's indices:
// media may be re-sorted in memory between steps (Simulation::body_id gives a body's id, and a
// pair's members may change order), watched bodies and body surfaces keep theirs.
struct ContactState {
  int body_a = -1, sphere_a = -1;
  int body_b = -1, sphere_b = -1;
  int mesh = -1, triangle = -1;
  Vec3 point = Vec3::Zero();           // m, world, middle of the overlap
  Vec3 normal = Vec3::Zero();          // unit, world, from B (or the wall) towards A
  double overlap = 0.0;                // s_n, m
  double overlap_rate = 0.0;           // ds_n/dt, m/s, > 0 while loading
  double normal_force = 0.0;           // F_n, N, >= 0
  Vec3 tangential_force = Vec3::Zero();  // F_t on A, N, world
  Vec3 slip_velocity = Vec3::Zero();   // tangential velocity of A relative to B at the point, m/s
  double start_time = 0.0;             // s
  double work_loading = 0.0;           // J, integral of F_n ds_n over ds_n > 0 so far
  double work_total = 0.0;             // J, integral of F_n ds_n over the contact so far
  double work_sliding = 0.0;           // J, integral of |F_t| |slip velocity| dt so far: the friction
                                       //   work (Preston-like machining, SPEC 9's I_c leaves it out)
  double peak_normal_force = 0.0;      // N, largest F_n so far
};

// A contact that has ended: its last state and the end time.
struct ContactRecord {
  ContactState last;
  double end_time = 0.0;               // s
  double duration() const { return end_time - last.start_time; }
};

// Observers receive, after every step, the active contacts that involve a watched body or
// mesh, and the records of those that ended in that step.
class ContactObserver {
 public:
  virtual ~ContactObserver() = default;
  virtual void on_step(double /*time*/, const std::vector<ContactState>& /*active*/) {}
  virtual void on_contact_ended(const ContactRecord& /*record*/) {}
};

}  // namespace vf::dem
