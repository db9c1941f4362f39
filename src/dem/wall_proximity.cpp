#include "virtual_finishing/dem/wall_proximity.hpp"

#include <algorithm>
#include <cmath>

#include "virtual_finishing/dem/closest_point.hpp"
#include "virtual_finishing/dem/parallel.hpp"

namespace vf::dem {

void WallProximity::prepare(const std::vector<Wall>& walls, double r_max, double travel) {
  r_max_ = r_max;
  travel_ = travel;
  const double reach = r_max + 2.0 * travel;
  const int nw = static_cast<int>(walls.size());
  listed_.assign(nw, 0);
  grid_.assign(nw, MeshGrid());
  deep_grid_.assign(nw, MeshGrid());
  reach_radius_.assign(nw, 0.0);
  angle_at_update_.assign(nw, 0.0);
  surface_radius_.assign(nw, 0.0);
  for (int w = 0; w < nw; ++w) {
    const Wall& wall = walls[w];
    if (wall.is_body_surface()) {
      // The mesh of a body surface is given about the body's centre of mass.
      surface_radius_[w] = farthest_vertex_distance(wall.mesh) * (1.0 + 1e-9);
      continue;
    }
    if (wall.mesh.size() == 0) continue;
    listed_[w] = 1;
    grid_[w] = MeshGrid(wall.mesh, reach, reach);
    deep_grid_[w] = MeshGrid(wall.mesh, reach + r_max, reach + r_max);
    if (wall.motion.kind == MeshMotion::Kind::Rotation) {
      double rho = 0.0;
      for (const Vec3& v : wall.mesh.vertices) {
        const Vec3 d = v - wall.motion.axis_point;
        rho = std::max(rho, (d - d.dot(wall.motion.axis) * wall.motion.axis).norm());
      }
      reach_radius_[w] = rho + reach + r_max;  // a sphere may be held up to 2 r behind a face
    }
  }
}

void WallProximity::update(const std::vector<Wall>& walls, double time, const SphereStore& spheres,
                           const std::vector<Vec3>& at, const std::vector<double>& depth, const BodyStore& bodies) {
  const int n = static_cast<int>(at.size());
  const int nw = static_cast<int>(walls.size());
  poses_.resize(nw);
  centre_at_update_.resize(nw);
  for (int w = 0; w < nw; ++w)
    if (listed_[w]) {
      poses_[w] = WallPose::of_motion(walls[w].motion, time);
      angle_at_update_[w] = walls[w].motion.angle(time);
    } else if (walls[w].is_body_surface()) {
      centre_at_update_[w] = bodies.position[walls[w].body];
    }
  sphere_groups_.resize(n);
  sphere_triangles_.resize(n);
  near_surface_.resize(n);
#pragma omp parallel for schedule(dynamic, 256) if (n >= kMinParallelItems)
  for (int s = 0; s < n; ++s) {
    std::vector<Group>& groups = sphere_groups_[s];
    std::vector<int>& tris = sphere_triangles_[s];
    groups.clear();
    tris.clear();
    near_surface_[s] = 0;
    // Grown a little so that rounding never drops a triangle that the sphere touches.
    const double r = spheres.radius[s];
    const double surface_limit = (r + 2.0 * travel_) * (1.0 + 1e-9);
    const bool deep = depth[s] > r;
    const double limit = deep ? (depth[s] + 2.0 * travel_) * (1.0 + 1e-9) : surface_limit;
    for (int w = 0; w < nw; ++w) {
      if (walls[w].is_body_surface()) {
        const double reach = surface_radius_[w] + surface_limit;
        if ((at[s] - centre_at_update_[w]).squaredNorm() < reach * reach) near_surface_[s] = 1;
        continue;
      }
      if (!listed_[w]) continue;
      const Vec3 p = poses_[w].to_reference(at[s]);
      const MeshGrid::Range range = (deep ? deep_grid_[w] : grid_[w]).candidates(p);
      const int first = static_cast<int>(tris.size());
      for (const int* it = range.begin; it != range.end; ++it) {
        const PackedTriangle& t = walls[w].packed[*it];
        const double height = (p - t.a).dot(t.normal);
        if (std::abs(height) >= limit || t.distance2_lower_bound(p, height) >= limit * limit * (1.0 + 1e-6)) continue;
        if ((closest_point_on_triangle(p, t.a, t.b, t.c).point - p).squaredNorm() < limit * limit) tris.push_back(*it);
      }
      if (static_cast<int>(tris.size()) > first) groups.push_back({w, first, static_cast<int>(tris.size())});
    }
  }
  group_start_.assign(n + 1, 0);
  for (int s = 0; s < n; ++s) group_start_[s + 1] = group_start_[s] + static_cast<int>(sphere_groups_[s].size());
  groups_.resize(group_start_[n]);
  tri_start_.assign(n + 1, 0);
  for (int s = 0; s < n; ++s) tri_start_[s + 1] = tri_start_[s] + static_cast<int>(sphere_triangles_[s].size());
  triangles_.resize(tri_start_[n]);
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (int s = 0; s < n; ++s) {
    int g = group_start_[s];
    for (Group x : sphere_groups_[s]) {
      x.first += tri_start_[s];
      x.last += tri_start_[s];
      groups_[g++] = x;
    }
    std::copy(sphere_triangles_[s].begin(), sphere_triangles_[s].end(), triangles_.begin() + tri_start_[s]);
  }
  surface_spheres_.clear();
  for (int s = 0; s < n; ++s)
    if (near_surface_[s]) surface_spheres_.push_back(s);
}

bool WallProximity::outdated(const std::vector<Wall>& walls, double time, const BodyStore& bodies) const {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (listed_[w] && reach_radius_[w] > 0.0 &&
        reach_radius_[w] * std::abs(walls[w].motion.angle(time) - angle_at_update_[w]) > travel_)
      return true;
    if (walls[w].is_body_surface() &&
        (bodies.position[walls[w].body] - centre_at_update_[w]).squaredNorm() > travel_ * travel_)
      return true;
  }
  return false;
}

}  // namespace vf::dem
