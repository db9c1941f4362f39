// The DEM engine: bodies made of spheres, triangle-mesh walls, the contact law of SPEC
// section 5, velocity Verlet integration, and the contact record stream.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "virtual_finishing/dem/bodies.hpp"
#include "virtual_finishing/dem/contact_law.hpp"
#include "virtual_finishing/dem/contact_records.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/neighbor_list.hpp"
#include "virtual_finishing/dem/row_split.hpp"
#include "virtual_finishing/dem/settings.hpp"
#include "virtual_finishing/dem/step_times.hpp"
#include "virtual_finishing/dem/wall_contacts.hpp"
#include "virtual_finishing/dem/wall_proximity.hpp"

namespace vf::dem {

// A body held at a fixed distance from a fixed point (a pendulum string).
struct DistanceConstraint {
  int body;
  Vec3 pivot;      // m, world
  double length;   // m
};

// The pair that sets the critical timestep.
struct TimestepLimit {
  double timestep = 0.0;      // s, 2 pi sqrt(m*/k_n) / 20
  std::string pair;           // e.g. "ceramic-polyurethane (sphere-wall)"
};

class Simulation {
 public:
  Simulation(MaterialTable materials, Settings settings);

  // Returns the body's id, its index in bodies() when added. A body of one sphere that is not
  // watched, constrained, fixed or carrying a surface may later trade places in memory with
  // others of its kind (settings.resort_steps; only in scenes of kMinParallelItems bodies or
  // more): body_index(id) says where it is, and the indices in contact states are this step's.
  // A body watched, constrained or given a surface before the first step stays at its id.
  int add_body(const BodySpec& spec);
  int body_index(int id) const { return index_of_id_[id]; }
  int body_id(int index) const { return id_of_index_[index]; }
  int add_wall(TriangleMesh mesh, int material, MeshMotion motion = {});
  // Makes `mesh` (in the body's principal frame, about its centre of mass) the surface that
  // other bodies' spheres touch; the reaction moves the body. Returns the wall id.
  int add_body_surface(int body, TriangleMesh mesh, int material);
  void add_constraint(DistanceConstraint c) {
    c.body = body_index(c.body);
    pinned_[c.body] = 1;
    constraints_.push_back(c);
  }
  void add_observer(ContactObserver* observer) { observers_.push_back(observer); }
  void watch_body(int id) {
    const int b = body_index(id);
    if (!body_watched_[b]) watched_bodies_.push_back(b);
    body_watched_[b] = 1;
    watching_ = true;
  }
  void watch_wall(int w) { walls_[w].watched = true; watching_ = true; }
  // Where initialize() reports the timestep it chose (nothing is printed without one).
  void set_logger(std::function<void(const std::string&)> log) { log_ = std::move(log); }

  // Call after the bodies and walls present at the start are added. Fixes the timestep: the
  // configured one, which must not exceed the critical one (ConfigError otherwise), or the
  // configured fraction of the critical one. Bodies and body surfaces added later join the
  // running simulation (they must not lower the critical timestep below the chosen one).
  void initialize();
  TimestepLimit critical_timestep() const;
  double timestep() const { return dt_; }
  // The limit found by initialize() (the pair that sets it, and its value).
  const TimestepLimit& timestep_limit() const { return limit_; }

  void step();
  void run_until(double t_end);
  void set_gravity(const Vec3& g) { settings_.gravity = g; }
  // Changes a machine wall's motion from now on (e.g. start the disc when the fill has settled);
  // the motion must leave the wall where it is at this moment.
  void set_wall_motion(int w, const MeshMotion& motion);

  double time() const { return time_; }
  long steps() const { return steps_; }
  const Settings& settings() const { return settings_; }
  // The contact law's coefficients of sphere s on wall `wall` (recorders replay contacts with them).
  ContactCoefficients wall_coefficients(int s, int wall) const;
  const MaterialTable& materials() const { return materials_; }
  const BodyStore& bodies() const { return bodies_; }
  BodyStore& bodies() { return bodies_; }
  const SphereStore& spheres() const { return spheres_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const NeighborList& neighbors() const { return neighbors_; }

  // Active contacts of every sphere with every wall (slots per sphere).
  int wall_contact_count(int sphere) const { return wall_count_[sphere]; }
  const WallContact& wall_contact(int sphere, int k) const { return wall_slots_[sphere * kMaxWallContacts + k]; }
  // Total force (N) that the spheres exert on wall w this step.
  Vec3 wall_load(int w) const;
  // Number of sphere-sphere pairs in contact this step.
  int sphere_contact_count() const;
  // Largest sphere-sphere overlap this step as a share of the smaller body size L.
  double largest_sphere_overlap() const;
  // Largest overlap of any contact (pair or wall) as a share of L, over the steps since
  // reset_largest_overlap() or the start: how near the run came to dem.max_overlap_fraction.
  double largest_overlap_fraction() const { return largest_overlap_ratio_; }
  void reset_largest_overlap() { largest_overlap_ratio_ = 0.0; }

  // Bodies that fell, all of them, dem.loss_depth below the machine walls and were frozen there
  // (lost_bodies.cpp). Each is logged in a line holding kLeftTheMachine, which tools that pass on
  // only some of the log look for. The ids (body_id) in the order they were lost (a body lost
  // while the fill poured, in memory order at the run's first step): a frozen body stays where it
  // was lost, and the media markers leave lost media out (MediaState.lost).
  int lost_bodies() const { return static_cast<int>(lost_ids_.size()); }
  const std::vector<int>& lost_body_ids() const { return lost_ids_; }
  static constexpr const char* kLeftTheMachine = "left the machine";

  // Kinetic energy (J): translational + rotational.
  double kinetic_energy() const;
  // Elastic energy (J) stored in normal and tangential springs.
  double elastic_energy() const;

  // Computation time per part of the steps since initialize() or the last reset (for benchmarks).
  const StepTimes& step_times() const { return step_times_; }
  void reset_step_times() { step_times_ = StepTimes{}; }

  static constexpr int kMaxWallContacts = 6;

 private:
  // A machine wall (body -1) or the surface of a body.
  int add_wall(TriangleMesh mesh, int material, MeshMotion motion, int body);
  void choose_timestep(bool at_start);
  void join_running(int body);
  void update_sphere_positions();
  void place_spheres(int body);   // world positions of one body's spheres
  void rebuild_neighbors();
  // Lost bodies (lost_bodies.cpp): the machine walls' lowest point, and freezing those below it.
  void note_machine_wall(const TriangleMesh& mesh);
  void freeze_lost_bodies();
  bool constrained(int b) const;
  // Re-sorting the bodies in memory (body_order.cpp).
  bool resort_due() const;
  bool movable_in_memory(int b) const;
  void resort_bodies();
  void update_wall_proximity();
  void compute_forces();
  void sphere_sphere_forces();
  void sphere_wall_forces();
  // How far (m) behind a machine wall's face a pressed contact holds the centre of a sphere of
  // radius r on a body of size L: until the overlap is 0.1 r past the guard's
  // (max_overlap_fraction L), so that a sphere pressed that deep into a wall stops the run at the
  // step the guard sees it, instead of passing through; at least r, at most 2 r (an overlap of 3 r).
  double wall_hold_depth(double r, double size) const {
    return std::clamp(settings_.max_overlap_fraction * size - 0.9 * r, r, 2.0 * r);
  }
  // Per sphere, for the wall lists: its hold depth if it may be held more than r behind a
  // machine wall's face before the lists are next updated (its deepest machine-wall contact
  // within 3 travel of that; 0 for every other sphere).
  void wall_list_depths(std::vector<double>& depth) const;
  void gather_body_forces();
  void add_fluid_forces();
  void add_surface_reactions();
  int kick(double half_dt);  // returns first_unstable_body() after the kick
  void kick_body(int b, double half_dt);
  Vec3 kicked_momentum(int b, double half_dt) const;
  void kick_drift_body(int b, double half_dt, double dt);
  bool kick_drift_place(double half_dt, double dt);
  void apply_constraints_position();
  void apply_constraints_velocity();
  // Finite velocities within dem.max_speed.
  bool moving_sanely(int b) const {
    const double v2 = bodies_.velocity[b].squaredNorm();
    return std::isfinite(v2) && bodies_.angular_velocity[b].allFinite() && v2 <= settings_.max_speed * settings_.max_speed;
  }
  int first_unstable_body() const;  // the lowest such index that is not, or the body count
  // Stops the run (InstabilityError) when body `bad` (< body count) moves insanely or an overlap is too deep.
  void check_stability(int bad);
  // " between body .. and .." of the deepest contact, with its normal force and the largest other
  // forces on its sphere (what pressed it in); searched only on the error path.
  std::string deepest_contact_text() const;
  void notify_observers();
  bool watched_wall_contact(int s, int wall) const;
  ContactState pair_state(int k) const;
  ContactState wall_state(int s, const WallContact& c) const;
  ContactCoefficients pair_coefficients(int sa, int sb) const;

  MaterialTable materials_;
  Settings settings_;
  BodyStore bodies_;
  SphereStore spheres_;
  std::vector<Wall> walls_;
  std::vector<DistanceConstraint> constraints_;
  NeighborList neighbors_;
  std::vector<ContactObserver*> observers_;
  std::vector<unsigned char> body_watched_;
  // Bodies that stay at their id: constrained or carrying a surface (watched and fixed ones stay too).
  std::vector<unsigned char> pinned_;
  std::vector<int> index_of_id_, id_of_index_;
  std::vector<int> watched_bodies_;
  std::vector<double> body_length_;   // m, L of a body's surface in k = f_k E L
  // Bodies whose orientation does not act on the dynamics (a centred sphere without a surface):
  // it is integrated with a cheaper rotation that agrees with the exact one to rounding.
  std::vector<unsigned char> spin_only_;
  bool watching_ = false;
  bool rolling_ = false;              // some material pair resists rolling (MaterialTable)
  bool wet_friction_ = false;         // the process fluid lowers the friction below its level
  // The rolling resistance torque on sphere a's body from a contact with the body (or wall) of
  // angular velocity w_b, 1/I of that body inv_inertia_b, radius r_b (0: a wall), force F_n.
  Vec3 rolling_torque(int a, int material_b, const Vec3& n, const Vec3& w_a, const Vec3& w_b, double inv_inertia_b,
                      double r_a, double r_b, double normal_force) const;

  // What the sphere-pair loop and the wall loop read of a sphere, copied once per step into one
  // 64-byte-aligned record per neighbour-list row: a partner then costs one or two cache lines
  // instead of a line in each of seven arrays, and the wall loop, which visits the rows in
  // order, reads them front to back. Its body's velocities and centre are those of the first half
  // kick, as in BodyStore, so the forces are the same to the bit.
  struct alignas(64) SphereMotion {
    Vec3 position;          // m, sphere centre, world
    double radius;          // m
    Vec3 body_velocity;     // m/s
    double stiffness_length;  // m, L in k = f_k E L
    Vec3 body_angular_velocity;  // rad/s, world
    Vec3 body_position;     // m, the body's centre of mass
    int sphere;
    int body;
    bool watched;           // its body is watched: the pair's observation is kept
  };
  void copy_sphere_motion();
  // The record of sphere s from this step's sphere and body state.
  void fill_motion(SphereMotion& m, int s) const {
    const int b = spheres_.body[s];
    m.position = spheres_.position[s];
    m.radius = spheres_.radius[s];
    m.body_velocity = bodies_.velocity[b];
    m.stiffness_length = spheres_.stiffness_length[s];
    m.body_angular_velocity = bodies_.angular_velocity[b];
    m.body_position = bodies_.position[b];
    m.sphere = s;
    m.body = b;
    m.watched = body_watched_[b] != 0;
  }
  std::vector<SphereMotion> motion_;  // by neighbour-list row (spatial order)
  // motion_ holds this step's records: kick_drift_place writes them while each body's data is
  // in cache (the copy by rows reads seven arrays in scattered order), when the rows stay.
  bool motion_current_ = false;
  // A row's own side of its pairs (N, N m), summed by the force loop in row order so that the
  // gather reads it front to back; the gather writes the sphere's total to SphereStore.
  std::vector<Vec3> row_force_, row_torque_;

  // Per-pair results of the force loop, gathered onto spheres without atomics.
  struct PairReaction {
    Vec3 force;   // N, on the first sphere (the second gets -force)
    Vec3 torque;  // N m, (contact point - second body's centre) x force: the second body gets its negative
  };
  // Each thread's touching pairs' reactions one after the other, from the index of its first pair
  // on; the last element is the zero reaction. reaction_of_slot_ names a pair's element, by the
  // pair's reverse slot (gather order): the zero reaction while the pair does not touch.
  std::vector<PairReaction> pair_reaction_;
  std::vector<int> reaction_of_slot_;
  // Each thread's rows in the pair loop and the gather (weighted by pairs), and in the wall loop
  // (weighted by wall triangles): cut at every neighbour-list build, the wall split also when
  // the wall lists alone are rebuilt.
  RowSplit pair_split_, wall_split_;
  void balance_pair_split();
  void balance_wall_split();
  std::vector<WallPose> wall_poses_;  // this step's pose of every wall
  WallProximity wall_proximity_;
  bool wall_set_changed_ = true;      // walls added or their motion changed since the last prepare
  TimestepLimit limit_;
  // Wall contacts: kMaxWallContacts slots per sphere.
  std::vector<WallContact> wall_slots_;
  std::vector<int> wall_count_;
  std::vector<double> list_depth_;  // scratch of update_wall_proximity: wall_list_depths
  // Contacts of watched bodies or walls that ended this step, collected by each thread of the
  // force loops under the key 2 x sphere + (0: pair, 1: wall); sorted by it, observers hear of
  // them in sphere order whatever the schedule. And the active ones, told every step.
  using EndedContact = std::pair<long, ContactRecord>;
  std::vector<std::vector<EndedContact>> ended_by_thread_;
  std::vector<EndedContact> ended_;
  std::vector<ContactState> active_;
  std::vector<int> watched_pairs_;  // scratch of notify_observers
  // Worst overlap / diameter this step, for the stability check, and since the last reset.
  double worst_overlap_ratio_ = 0.0;
  double largest_overlap_ratio_ = 0.0;
  StepTimes step_times_;
  StepClock step_clock_;

  std::function<void(const std::string&)> log_;
  double dt_ = 0.0;
  double time_ = 0.0;
  long steps_ = 0;
  double max_radius_ = 0.0;
  double lowest_wall_z_ = std::numeric_limits<double>::infinity();  // m, of the machine walls' reference meshes
  std::vector<int> lost_ids_;
  bool initialized_ = false;
};

}  // namespace vf::dem
