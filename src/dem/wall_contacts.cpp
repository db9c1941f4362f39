#include "virtual_finishing/dem/wall_contacts.hpp"

#include <algorithm>
#include <cmath>

#include "virtual_finishing/dem/closest_point.hpp"

namespace vf::dem {

namespace {

constexpr int kMaxCandidates = 32;

// A sphere touches a triangle when the closest point is nearer than r. Face contacts use the
// signed distance to the triangle's plane so that a sphere pressed deeper than its radius is
// still pushed back to the front side (the walls are one-sided and must not be tunnelled): such
// a hit has an overlap of r or more, and find_wall_hits decides whether it stands. Its centre
// may be up to `depth` (>= r) behind the plane. Edge and vertex contacts count only for a centre
// in front of the plane.
// Behind the plane, an open wall's face (a machine wall's, `open`) pushes back also where the
// centre's foot lies off the triangle by no more than the centre's depth (within 45 degrees of
// the normal): in a valley between two faces of a curved wall (the disc's rim), a centre pressed
// behind both has its foot off each of them. On a body's closed surface only a foot on the
// triangle's boundary (an edge or corner where coplanar triangles meet) counts.
bool touch(const Vec3& c, double r, double depth, bool open, const PackedTriangle& t, WallHit& hit) {
  const Vec3& a = t.a;
  const Vec3& n = t.normal;
  const double height = (c - a).dot(n);
  if (height >= r || height <= -depth) return false;
  // Every point of the triangle out of reach (the margin keeps rounding from rejecting a
  // triangle that is touched; off the triangle by at most the depth, behind).
  const double reach2 = height < 0.0 ? 2.0 * depth * depth : r * r;
  if (t.distance2_lower_bound(c, height) >= reach2 * (1.0 + 1e-6)) return false;
  const ClosestPoint cp = closest_point_on_triangle(c, a, t.b, t.c);
  bool on_face = cp.feature == TriangleFeature::Face;
  if (!on_face && height <= 0.0)
    on_face = (c - height * n - cp.point).squaredNorm() <= (open ? height * height : 1e-18 * r * r);
  if (on_face) {
    hit.point = cp.point;
    hit.normal = n;
    hit.overlap = r - height;
    return true;
  }
  if (height <= 0.0) return false;
  const Vec3 d = c - cp.point;
  const double dist2 = d.squaredNorm();
  if (dist2 >= r * r) return false;
  const double dist = std::sqrt(dist2);
  hit.point = cp.point;
  hit.normal = d / dist;
  hit.overlap = r - dist;
  return true;
}

}  // namespace

void Wall::build_lookup(double r_max) {
  grid = is_body_surface() ? MeshGrid(mesh, 2.0 * r_max, r_max) : MeshGrid();
  packed.resize(mesh.size());
  for (int t = 0; t < mesh.size(); ++t) {
    PackedTriangle& p = packed[t];
    p.a = mesh.vertex(t, 0);
    p.b = mesh.vertex(t, 1);
    p.c = mesh.vertex(t, 2);
    p.normal = mesh.normals[t];
    const Vec3 plane = (p.b - p.a).cross(p.c - p.a).normalized();
    auto inward = [&](const Vec3& from, const Vec3& to, const Vec3& opposite) {
      Vec3 m = plane.cross(to - from).normalized();
      return Vec3(m.dot(opposite - from) < 0.0 ? Vec3(-m) : m);
    };
    p.in_ab = inward(p.a, p.b, p.c);
    p.in_bc = inward(p.b, p.c, p.a);
    p.in_ca = inward(p.c, p.a, p.b);
  }
}

WallPose WallPose::of_motion(const MeshMotion& motion, double t) {
  WallPose pose;
  pose.center = motion.axis_point;
  pose.omega = motion.omega(t);
  const double angle = motion.angle(t);
  pose.moved = angle != 0.0;
  if (pose.moved) {
    pose.rotation = Eigen::AngleAxisd(angle, motion.axis).toRotationMatrix();
    pose.translation = motion.axis_point - pose.rotation * motion.axis_point;
  }
  return pose;
}

WallPose WallPose::of_body(const Vec3& position, const Quat& orientation, const Vec3& velocity, const Vec3& omega) {
  WallPose pose;
  pose.rotation = orientation.toRotationMatrix();
  pose.translation = position;
  pose.center = position;
  pose.velocity = velocity;
  pose.omega = omega;
  pose.moved = true;
  return pose;
}

bool HeldContacts::pressed_here(const Vec3& point, const Vec3& normal, double reach) const {
  // Within 45 degrees: wider than the merge angle, so that a sphere pressed over a coarse facet's
  // edge still counts; narrower than a sphere grazing the wall's top edge on its way over it,
  // whose edge contact points up while the face's normal is horizontal.
  constexpr double kCosPressed = 0.7071;
  for (int k = 0; k < count; ++k) {
    const WallContact& c = contacts[k];
    if (c.mesh == mesh && c.normal.dot(normal) > kCosPressed && (c.point - point).squaredNorm() < reach * reach)
      return true;
  }
  return false;
}

int find_wall_hits(const Wall& wall, const WallPose& pose, const Vec3& c, double r, double cos_merge,
                   MeshGrid::Range candidates, const HeldContacts& held, WallHit* hits, int max_hits) {
  const Vec3 c_ref = pose.to_reference(c);

  // A body's surface is closed: behind a face is inside it, and deeper than r the nearest face
  // may be another one.
  const double depth = wall.is_body_surface() ? r : std::max(r, held.depth);
  WallHit found[kMaxCandidates];
  int n_found = 0;
  for (const int* it = candidates.begin; it != candidates.end && n_found < kMaxCandidates; ++it) {
    const int tri = *it;
    WallHit h;
    if (touch(c_ref, r, depth, !wall.is_body_surface(), wall.packed[tri], h)) {
      // A centre behind a machine wall's face that no contact of the last step pressed there (a
      // contact's point is the middle of its overlap, less than (r + depth) / 2 from the face's
      // foot, and the closest point is at most the centre's depth off the foot): the sphere came
      // from the far side (over the top of the bowl wall), which an open, one-sided wall does not
      // stop.
      if (h.overlap >= r && !wall.is_body_surface() &&
          !held.pressed_here(pose.to_world(h.point), pose.moved ? Vec3(pose.rotation * h.normal) : h.normal,
                             depth + 0.5 * (r + depth)))
        continue;
      h.triangle = tri;
      found[n_found++] = h;
    }
  }
  if (n_found == 0) return 0;

  // Deepest first; ties by triangle index so the choice does not depend on the grid order.
  std::sort(found, found + n_found, [](const WallHit& x, const WallHit& y) {
    return x.overlap != y.overlap ? x.overlap > y.overlap : x.triangle < y.triangle;
  });
  const double plane_tol = 1e-6 * r;
  int n_hits = 0;
  for (int i = 0; i < n_found && n_hits < max_hits; ++i) {
    const WallHit& h = found[i];
    bool same_patch = false;
    for (int k = 0; k < n_hits && !same_patch; ++k) {
      const WallHit& a = hits[k];
      same_patch = h.normal.dot(a.normal) > cos_merge || (h.point - a.point).dot(a.normal) <= plane_tol;
    }
    if (!same_patch) hits[n_hits++] = h;
  }
  if (pose.moved) {
    for (int k = 0; k < n_hits; ++k) {
      hits[k].point = pose.to_world(hits[k].point);
      hits[k].normal = pose.rotation * hits[k].normal;
    }
  }
  return n_hits;
}

}  // namespace vf::dem
