// Rigid bodies and the spheres they are made of, stored as structure-of-arrays.
// A body is a clump of one or more spheres; loops over contacts run over spheres and
// gather onto bodies, so a sphere body is simply a clump of one.
#pragma once

#include <cstdint>
#include <vector>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

// One sphere of a body, in the body's principal frame.
struct SphereSpec {
  Vec3 offset = Vec3::Zero();   // m, centre relative to the body's centre of mass
  double radius = 0.0;          // m
  // A collision sphere of a body whose surface is a mesh: it touches walls and other such
  // spheres only, never media (they touch the mesh instead).
  bool walls_only = false;
};

// Everything needed to add a body; mass properties come from the true solid, not the spheres.
struct BodySpec {
  std::vector<SphereSpec> spheres;
  int material = 0;
  double mass = 0.0;                       // kg
  Vec3 inertia = Vec3::Zero();             // kg m^2, principal moments (body frame)
  double stiffness_length = 0.0;           // m, L in k = f_k E L (0: sphere diameter)
  Vec3 position = Vec3::Zero();            // m, centre of mass in world
  Quat orientation = Quat::Identity();     // body (principal) frame -> world
  Vec3 velocity = Vec3::Zero();            // m/s
  Vec3 angular_velocity = Vec3::Zero();    // rad/s, world frame
  bool fixed = false;                      // immovable (infinite mass), e.g. a glued tray
};

// Solid sphere body of one material: mass and inertia from the density.
BodySpec solid_sphere(double radius, double density, int material, const Vec3& position);

// A body of these spheres and principal moments whose orientation acts on nothing: one centred
// sphere with isotropic inertia.
bool orientation_acts_on_nothing(const std::vector<SphereSpec>& spheres, const Vec3& principal_moments);

struct BodyStore {
  std::vector<Vec3> position;          // m, centre of mass, world
  std::vector<Vec3> velocity;          // m/s
  std::vector<Quat> orientation;       // principal frame -> world
  std::vector<Vec3> angular_velocity;  // rad/s, world frame
  std::vector<Vec3> force;             // N, total this step (contacts + gravity)
  std::vector<Vec3> torque;            // N m, about the centre of mass, world frame
  std::vector<double> mass;            // kg
  std::vector<double> inv_mass;        // 1/kg, 0 for fixed bodies
  std::vector<Vec3> inertia;           // kg m^2, principal moments
  std::vector<Vec3> inv_inertia;       // 1/(kg m^2), 0 for fixed bodies
  std::vector<int> material;
  std::vector<int> first_sphere;       // spheres of body b: [first_sphere[b], +sphere_count[b])
  std::vector<int> sphere_count;

  int size() const { return static_cast<int>(position.size()); }
  bool is_fixed(int b) const { return inv_mass[b] == 0.0; }
};

struct SphereStore {
  std::vector<int> body;               // owning body
  std::vector<Vec3> offset;            // m, in the body frame
  std::vector<double> radius;          // m
  std::vector<int> material;
  std::vector<double> stiffness_length;  // m, L in k = f_k E L
  // 0: a medium's; 1: SphereSpec::walls_only; kLost: a sphere of a body lost from the machine
  // (lost_bodies.cpp), which pairs with no sphere. Spheres pair only with spheres of their kind.
  std::vector<unsigned char> walls_only;
  static constexpr unsigned char kLost = 2;
  std::vector<Vec3> position;          // m, world, refreshed after every drift
  std::vector<Vec3> force;             // N, contact force on this sphere this step
  std::vector<Vec3> torque;            // N m, about its body's centre of mass

  int size() const { return static_cast<int>(body.size()); }
};

}  // namespace vf::dem
