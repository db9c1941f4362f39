// Sphere-wall contacts: narrow phase against triangle meshes with one contact per touched
// surface patch (no double counting over shared edges and vertices), and their history.
#pragma once

#include <algorithm>
#include <vector>

#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/dem/mesh_grid.hpp"

namespace vf::dem {

// A triangle as the narrow phase reads it: corners, normal and the inward normals of its edges
// side by side (no index indirection), so that a candidate the sphere cannot reach is rejected
// after a few dot products, before the closest point is computed.
struct PackedTriangle {
  Vec3 a, b, c;
  Vec3 normal;                 // unit
  Vec3 in_ab, in_bc, in_ca;    // unit, in the triangle's plane, normal to each edge, pointing inwards

  // A lower bound of the squared distance from p, `height` over the plane, to the triangle: the
  // foot of p is at least as far from it as from the edge line it lies farthest outside. A
  // sphere on a wall has the touched triangle's coplanar neighbours close to their plane but out
  // of reach: this rejects them with three dot products instead of a closest point (in the wall
  // lists' builds, 8.2 % of a reduced-machine run before, 5.4 % after, same lists).
  double distance2_lower_bound(const Vec3& p, double height) const {
    const double outside = std::min({(p - a).dot(in_ab), (p - b).dot(in_bc), (p - c).dot(in_ca), 0.0});
    return height * height + outside * outside;
  }
};

// A wall as the engine uses it: geometry in its reference frame, grid, material, motion.
// A wall either follows a prescribed motion (body = -1: bowl, disc, plates) or is the surface
// of a free body (workpiece, sensor) and moves with it; then `motion` is unused.
struct Wall {
  TriangleMesh mesh;
  MeshGrid grid;                        // body surfaces only (machine walls: WallProximity)
  std::vector<PackedTriangle> packed;   // per triangle of mesh
  int material = 0;
  MeshMotion motion;
  int body = -1;                 // the free body whose surface this is, or -1
  bool watched = false;          // contacts with it go to the observers
  bool lost = false;             // the surface of a body that left the machine: touched by nothing

  // A body surface moves with its body and is searched on its own grid; a machine wall is
  // searched through the wall lists (WallProximity).
  bool is_body_surface() const { return body >= 0; }

  // Builds the packed triangles and, for a body surface, the grid for spheres of radius up to r_max.
  void build_lookup(double r_max);
};

// One contact of a sphere with a wall, with the history that survives from step to step.
// No member initialisers on purpose: the force loop keeps scratch arrays of these per sphere
// and step, which must cost nothing to declare; value-initialise (WallContact{}) for zeros.
struct WallContact {
  int mesh;
  int triangle;
  Vec3 normal;          // unit, world, from the wall to the sphere centre
  Vec3 point;           // m, world, middle of the overlap
  double overlap;       // m
  Vec3 spring;          // m, accumulated tangential displacement
  Vec3 force;           // N, on the sphere
  double normal_force;  // N
  double overlap_rate;  // m/s
  Vec3 slip_velocity;   // m/s
  double start_time;    // s
  double work_loading;  // J
  double work_total;    // J
  double work_sliding;  // J
  Vec3 rolling_torque = Vec3::Zero();  // N m, rolling resistance on the sphere's body (set only when the run
                                       //   has rolling friction)
  double peak_force;    // N
};

// Where a wall is at one instant: world = rotation * reference + translation, and the
// velocity of its surface (rigid motion about `center`).
struct WallPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // reference frame -> world
  Vec3 translation = Vec3::Zero();                         // m
  Vec3 center = Vec3::Zero();                              // m, world, the point moving at `velocity`
  Vec3 velocity = Vec3::Zero();                            // m/s
  Vec3 omega = Vec3::Zero();                               // rad/s
  bool moved = false;                                      // not the identity

  static WallPose of_motion(const MeshMotion& motion, double t);
  static WallPose of_body(const Vec3& position, const Quat& orientation, const Vec3& velocity, const Vec3& omega);
  Vec3 to_reference(const Vec3& p) const { return moved ? Vec3(rotation.transpose() * (p - translation)) : p; }
  Vec3 to_world(const Vec3& p) const { return moved ? Vec3(rotation * p + translation) : p; }
  Vec3 surface_velocity(const Vec3& p) const { return velocity + cross(omega, p - center); }
};

// Candidate contact geometry found by the narrow phase (in world coordinates).
struct WallHit {
  int triangle;
  Vec3 point;      // closest point on the triangle
  Vec3 normal;     // from the point towards the sphere centre
  double overlap;  // m
};

// The contacts a sphere held at the last step (with any wall), and the wall being searched.
struct HeldContacts {
  const WallContact* contacts = nullptr;
  int count = 0;
  int mesh = -1;       // the wall (index in the simulation's walls) being searched
  double depth = 0.0;  // m: how far behind a machine wall's face a contact pressed there holds the
                       //   centre (at least r; Simulation::wall_hold_depth)
  // Some contact with that wall lay within `reach` of this point, its normal within 45 degrees
  // of this one (world).
  bool pressed_here(const Vec3& point, const Vec3& normal, double reach) const;
};

// Finds the contacts of a sphere (centre c, radius r, world) with one wall in its pose among the
// candidate triangles (those near c, from the wall's grid or the sphere's wall list), one per
// surface patch: hits are taken deepest first, and a hit is dropped when its normal is within
// the merge angle of an accepted one or its point does not stand out of an accepted contact's
// tangent plane (a ghost contact at an edge or vertex of a flat or gently curved surface).
// A centre behind a face's plane is pushed back by a body's surface (closer than r), and by a
// machine wall (closer than held.depth, its foot on the face or off it by less than its depth)
// only where one of `held` lay near the face's closest point with about the face's normal
// (pressed_here): a new contact with a machine wall needs a centre in front.
// Writes at most `max_hits` hits and returns their number.
int find_wall_hits(const Wall& wall, const WallPose& pose, const Vec3& c, double r, double cos_merge,
                   MeshGrid::Range candidates, const HeldContacts& held, WallHit* hits, int max_hits);

}  // namespace vf::dem
