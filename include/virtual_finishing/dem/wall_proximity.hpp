// Wall neighbour lists: for every sphere, the triangles of each machine wall that it can touch
// before the lists are rebuilt, so that the wall force loop tests a few triangles of its own
// list instead of a grid cell's worth, and nothing at all for the spheres far from every wall
// (most of a bed).
//
// The lists are conservative, so using them never changes a result. They are built at each
// neighbour-list build from the spheres' positions then; until the next one no sphere is
// farther than `travel` (half the skin) from there. A rotating wall also moves: its lists are
// rebuilt as well when any point of it that a sphere can reach has turned by more than
// `travel` since they were built. A triangle is listed when it is within r + 2 travel of the
// sphere (in the wall's frame), so every triangle the sphere touches meanwhile is listed; for a
// sphere that may be held more than r behind a face meanwhile, up to a depth d (<= 2 r), within
// d + 2 travel. The
// surfaces of free bodies move with their bodies and have no lists: the force loop queries
// their grids every step, but only for the spheres marked near one. A sphere is marked when its
// centre is within R + r + 2 travel of the body's centre (R: the surface's radius about it), and
// the marks are renewed as well when a body has moved its centre by more than `travel`, so every
// sphere within R + r of a body's centre (the force loop's own test) is marked meanwhile.
#pragma once

#include <vector>

#include "virtual_finishing/dem/bodies.hpp"
#include "virtual_finishing/dem/mesh_grid.hpp"
#include "virtual_finishing/dem/wall_contacts.hpp"

namespace vf::dem {

class WallProximity {
 public:
  // Prepares the walls for spheres of radius up to r_max that move up to `travel` between builds.
  void prepare(const std::vector<Wall>& walls, double r_max, double travel);
  // Lists, for every sphere at `at` (the positions of the last neighbour-list build), the
  // triangles of every listed wall in its pose at `time`; `depth`: per sphere, how far (m, at
  // most 2 r) behind a machine wall's face it may be held until the next update, or 0 (r).
  // Also marks the spheres near the surfaces of free bodies, at the bodies' positions now.
  void update(const std::vector<Wall>& walls, double time, const SphereStore& spheres, const std::vector<Vec3>& at,
              const std::vector<double>& depth, const BodyStore& bodies);
  // True when a rotating wall has turned, or a free body moved, so far since the last update
  // that the lists must be rebuilt.
  bool outdated(const std::vector<Wall>& walls, double time, const BodyStore& bodies) const;

  // Whether wall w has lists (machine walls) or must be queried on its grid (body surfaces).
  bool listed(int w) const { return listed_[w] != 0; }
  // Whether sphere s has listed triangles of any wall.
  bool near_listed_wall(int s) const { return group_start_[s] != group_start_[s + 1]; }
  // Whether sphere s may touch the surface of a free body.
  bool near_body_surface(int s) const { return near_surface_[s] != 0; }
  // Whether sphere s may touch any wall: the others have nothing to do in the wall force loop.
  bool near_wall(int s) const { return near_listed_wall(s) || near_body_surface(s); }
  // The spheres near the surface of a free body, by index.
  const std::vector<int>& body_surface_spheres() const { return surface_spheres_; }
  // How many triangles of listed walls sphere s may touch.
  int listed_triangles(int s) const {
    return near_listed_wall(s) ? groups_[group_start_[s + 1] - 1].last - groups_[group_start_[s]].first : 0;
  }
  // For a body surface: the radius (m) about the body's centre that contains it.
  double surface_radius(int w) const { return surface_radius_[w]; }
  // The triangles of listed wall w that sphere s may touch.
  MeshGrid::Range triangles(int s, int w) const {
    for (int g = group_start_[s]; g < group_start_[s + 1]; ++g)
      if (groups_[g].wall == w) return {triangles_.data() + groups_[g].first, triangles_.data() + groups_[g].last};
    return {nullptr, nullptr};
  }

 private:
  struct Group { int wall, first, last; };   // a sphere's triangles of one wall: [first, last)

  double r_max_ = 0.0, travel_ = 0.0;
  std::vector<unsigned char> listed_;
  std::vector<MeshGrid> grid_;               // per listed wall, reach r_max + 2 travel
  std::vector<MeshGrid> deep_grid_;          // per listed wall, reach 2 r_max + 2 travel: spheres pressed in
  std::vector<double> reach_radius_;         // per rotating wall: largest distance from its axis a touching sphere can have
  std::vector<double> angle_at_update_;      // rad, per wall
  std::vector<double> surface_radius_;       // m, per body surface
  std::vector<Vec3> centre_at_update_;       // m, per body surface: its body's centre at the update
  std::vector<unsigned char> near_surface_;  // per sphere
  std::vector<int> surface_spheres_;
  std::vector<int> group_start_;             // CSR over spheres
  std::vector<Group> groups_;
  std::vector<int> triangles_;
  // Scratch of the build, reused: per sphere, and the walls' poses at the update.
  std::vector<std::vector<Group>> sphere_groups_;
  std::vector<std::vector<int>> sphere_triangles_;
  std::vector<int> tri_start_;
  std::vector<WallPose> poses_;
};

}  // namespace vf::dem
