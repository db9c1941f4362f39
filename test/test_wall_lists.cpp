// The wall neighbour lists (wall_proximity.hpp) on the machine's own meshes: every triangle a
// sphere touches while it moves up to half the skin and the disc turns, until the lists say
// they are outdated, is in its list; the lists are short, most of the bed has none, and a
// turning disc outdates them. The marks near a free body's surface hold every sphere that can
// reach it while the sphere and the body move, until the body's move outdates them.
#include <gtest/gtest.h>

#include <numeric>
#include <random>
#include <set>
#include <tuple>
#include <utility>

#include "virtual_finishing/dem/closest_point.hpp"
#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/dem/wall_proximity.hpp"

using namespace vf::dem;

namespace {

constexpr double kRMax = 0.0055;          // m, largest sphere radius
constexpr double kTravel = 0.25 * kRMax;  // m, half the skin of 0.25 d

std::vector<Wall> machine_walls(double disc_rpm) {
  std::vector<Wall> walls(2);
  walls[0].mesh = load_stl(std::string(VF_SOURCE_DIR) + "/meshes/bowl_wall.stl", {});
  walls[1].mesh = load_stl(std::string(VF_SOURCE_DIR) + "/meshes/disc.stl", {});
  walls[1].motion.kind = MeshMotion::Kind::Rotation;
  walls[1].motion.speed_rpm = disc_rpm;
  for (Wall& w : walls) w.build_lookup(kRMax);
  return walls;
}

// Spheres of radius 4-5.5 mm spread over the bowl, half of them close to the disc or the wall.
SphereStore spheres_in_bowl(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SphereStore s;
  for (int i = 0; i < n; ++i) {
    const double radius = 0.004 + 0.0015 * u(rng);
    const double phi = 2.0 * kPi * u(rng);
    const bool near = i % 2 == 0;
    const double rho = near ? 0.12 + 0.085 * u(rng) : 0.2 * std::sqrt(u(rng));
    const double z = near ? 0.002 + 0.05 * u(rng) : 0.3 * u(rng);
    s.body.push_back(i);
    s.radius.push_back(radius);
    s.position.push_back(Vec3(rho * std::cos(phi), rho * std::sin(phi), z));
  }
  return s;
}

// Triangles of `wall` in `pose` that a sphere at p of radius r touches (brute force).
std::set<int> touched(const Wall& wall, const WallPose& pose, const Vec3& p, double r) {
  std::set<int> out;
  const Vec3 q = pose.to_reference(p);
  for (int t = 0; t < wall.mesh.size(); ++t) {
    const ClosestPoint cp = closest_point_on_triangle(q, wall.mesh.vertex(t, 0), wall.mesh.vertex(t, 1), wall.mesh.vertex(t, 2));
    if ((cp.point - q).norm() < r) out.insert(t);
  }
  return out;
}

const BodyStore kNoBodies;

// No sphere pressed behind a wall's face.
std::vector<double> in_front(const SphereStore& s) { return std::vector<double>(s.size(), 0.0); }

}  // namespace

TEST(WallLists, EveryTouchedTriangleIsListedUntilOutdated) {
  std::mt19937 rng(7);
  const std::vector<Wall> walls = machine_walls(160.0);
  const SphereStore spheres = spheres_in_bowl(600, rng);
  WallProximity lists;
  lists.prepare(walls, kRMax, kTravel);
  const double t0 = 0.3;
  lists.update(walls, t0, spheres, spheres.position, in_front(spheres), kNoBodies);
  ASSERT_TRUE(lists.listed(0));
  ASSERT_TRUE(lists.listed(1));

  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked_touches = 0, with_list = 0, listed = 0;
  double t = t0;
  const double dt = 4e-6;
  while (!lists.outdated(walls, t, kNoBodies)) {
    for (int s = 0; s < spheres.size(); ++s) {
      // Anywhere within half the skin of where the lists were built.
      Vec3 d(g(rng), g(rng), g(rng));
      const Vec3 p = spheres.position[s] + d.normalized() * (kTravel * std::cbrt(u(rng)));
      for (int w = 0; w < 2; ++w) {
        const MeshGrid::Range r = lists.triangles(s, w);
        const std::set<int> in_list(r.begin, r.end);
        for (int tri : touched(walls[w], WallPose::of_motion(walls[w].motion, t), p, spheres.radius[s])) {
          ++checked_touches;
          EXPECT_TRUE(in_list.count(tri)) << "sphere " << s << " touches triangle " << tri << " of wall " << w
                                          << " at t = " << t << " but it is not listed";
        }
      }
    }
    t += 10 * dt;
    ASSERT_LT(t - t0, 0.1) << "a disc at 160 min^-1 must outdate the lists within a few milliseconds";
  }
  for (int s = 0; s < spheres.size(); ++s)
    for (int w = 0; w < 2; ++w) {
      const MeshGrid::Range r = lists.triangles(s, w);
      if (r.begin != r.end) ++with_list;
      listed += static_cast<int>(r.end - r.begin);
    }
  EXPECT_GT(checked_touches, 200) << "the samples must touch the walls often enough to test anything";
  // Outdated once a point a sphere can reach has turned by more than the travel: at 160 min^-1
  // and r <= 0.2 m that is after about 4e-4 s.
  EXPECT_GT(t - t0, 1e-4);
  EXPECT_LT(t - t0, 1e-3);
  // Short lists: a sphere near the disc or the wall lists a few triangles, not a grid cell's worth.
  EXPECT_GT(with_list, 100);
  EXPECT_LT(static_cast<double>(listed) / with_list, 12.0);
}

// Spheres pressed through the disc's face, their centres 1.05 r to 1.9 r behind it (a sphere the
// force sensor presses in at f_k = 1e-3): the lists hold every triangle within that depth of the
// centre, wherever it moves within half the skin while the disc turns.
TEST(WallLists, ASpherePressedBehindTheDiscsFaceListsTheFacesItIsHeldBy) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<Wall> walls = machine_walls(160.0);
  const TriangleMesh& disc = walls[1].mesh;
  SphereStore spheres;
  std::vector<double> depth;
  for (int i = 0; i < 300; ++i) {
    const int t = static_cast<int>(u(rng) * disc.size()) % disc.size();
    double a = u(rng), b = u(rng);
    if (a + b > 1.0) std::tie(a, b) = std::make_pair(1.0 - a, 1.0 - b);
    const Vec3 on_face = disc.vertex(t, 0) + a * (disc.vertex(t, 1) - disc.vertex(t, 0)) +
                         b * (disc.vertex(t, 2) - disc.vertex(t, 0));
    const double r = 0.004 + 0.0015 * u(rng);
    depth.push_back((1.05 + 0.85 * u(rng)) * r);
    spheres.body.push_back(i);
    spheres.radius.push_back(r);
    spheres.position.push_back(on_face - depth.back() * disc.normals[t]);
  }
  WallProximity lists;
  lists.prepare(walls, kRMax, kTravel);
  const double t0 = 0.2;
  lists.update(walls, t0, spheres, spheres.position, depth, kNoBodies);
  std::normal_distribution<double> g(0.0, 1.0);
  int checked = 0;
  for (double t = t0; !lists.outdated(walls, t, kNoBodies); t += 4e-5) {
    for (int s = 0; s < spheres.size(); ++s) {
      const Vec3 d(g(rng), g(rng), g(rng));
      const Vec3 p = spheres.position[s] + d.normalized() * (kTravel * std::cbrt(u(rng)));
      const MeshGrid::Range r = lists.triangles(s, 1);
      const std::set<int> in_list(r.begin, r.end);
      for (int tri : touched(walls[1], WallPose::of_motion(walls[1].motion, t), p, depth[s])) {
        ++checked;
        EXPECT_TRUE(in_list.count(tri)) << "sphere " << s << " " << depth[s] / spheres.radius[s]
                                        << " r behind the disc is within that of triangle " << tri
                                        << " at t = " << t << " but it is not listed";
      }
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(WallLists, SpheresFarFromEveryWallHaveNoList) {
  const std::vector<Wall> walls = machine_walls(140.0);
  SphereStore s;
  for (double z : {0.05, 0.1, 0.2}) {
    s.body.push_back(0);
    s.radius.push_back(kRMax);
    s.position.push_back(Vec3(0.05, 0.02, z));
  }
  WallProximity lists;
  lists.prepare(walls, kRMax, kTravel);
  lists.update(walls, 0.0, s, s.position, in_front(s), kNoBodies);
  for (int i = 0; i < s.size(); ++i) EXPECT_FALSE(lists.near_listed_wall(i)) << "sphere at z = " << s.position[i].z();
  // A disc at rest never outdates its lists.
  std::vector<Wall> resting = walls;
  resting[1].motion = MeshMotion{};
  WallProximity still;
  still.prepare(resting, kRMax, kTravel);
  still.update(resting, 0.0, s, s.position, in_front(s), kNoBodies);
  EXPECT_FALSE(still.outdated(resting, 100.0, kNoBodies));
}

// The force sensor's surface as a free body's (body 0) beside the machine walls: the force loop
// looks a sphere up on it when its centre is within R + r of the body's centre (R: the
// surface's radius about it). Each sphere moves up to half the skin and the body drifts until
// the marks say they are outdated; every sphere the force loop would look up is marked
// meanwhile, the far ones are not, and the body's drift outdates the marks once it exceeds the
// travel.
TEST(WallLists, SpheresThatCanReachABodySurfaceAreMarkedUntilOutdated) {
  std::mt19937 rng(11);
  std::vector<Wall> walls = machine_walls(0.0);
  Wall sensor;
  sensor.mesh = load_stl(std::string(VF_SOURCE_DIR) + "/meshes/force_sensor.stl", {});
  const Vec3 centroid = std::accumulate(sensor.mesh.vertices.begin(), sensor.mesh.vertices.end(), Vec3(Vec3::Zero())) /
                        static_cast<double>(sensor.mesh.vertices.size());
  for (Vec3& v : sensor.mesh.vertices) v -= centroid;  // about the body's centre, as add_body_surface gives it
  sensor.body = 0;
  sensor.build_lookup(kRMax);
  walls.push_back(sensor);
  double radius = 0.0;
  for (const Vec3& v : sensor.mesh.vertices) radius = std::max(radius, v.norm());

  BodyStore bodies;
  bodies.position = {Vec3(0.08, 0.0, 0.12)};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SphereStore spheres;
  for (int i = 0; i < 3000; ++i) {  // a 90 mm cube of spheres about the sensor
    spheres.body.push_back(i + 1);
    spheres.radius.push_back(0.004 + 0.0015 * 0.5 * (1.0 + u(rng)));
    spheres.position.push_back(bodies.position[0] + 0.09 * Vec3(u(rng), u(rng), u(rng)));
  }
  WallProximity lists;
  lists.prepare(walls, kRMax, kTravel);
  lists.update(walls, 0.0, spheres, spheres.position, in_front(spheres), bodies);
  int marked = 0;
  for (int s = 0; s < spheres.size(); ++s) marked += lists.near_body_surface(s);
  EXPECT_EQ(static_cast<int>(lists.body_surface_spheres().size()), marked);
  EXPECT_GT(marked, 100);
  EXPECT_LT(marked, spheres.size() - 100) << "the spheres far from the sensor must not be marked";

  const Vec3 drift = Vec3(1.0, 0.6, -0.3).normalized();
  int reachable = 0, steps = 0;
  while (!lists.outdated(walls, 0.0, bodies)) {
    for (int s = 0; s < spheres.size(); ++s) {
      const Vec3 p = spheres.position[s] + Vec3(u(rng), u(rng), u(rng)).normalized() * kTravel * std::abs(u(rng));
      const double reach = radius + spheres.radius[s];
      if ((p - bodies.position[0]).squaredNorm() < reach * reach) {
        ++reachable;
        EXPECT_TRUE(lists.near_body_surface(s)) << "sphere " << s << " can reach the sensor but is not marked";
        EXPECT_TRUE(lists.near_wall(s));
      }
    }
    bodies.position[0] += 0.05 * kTravel * drift;
    ASSERT_LT(++steps, 100) << "a body that drifted past the travel must outdate the marks";
  }
  EXPECT_GT(reachable, 1000);
  EXPECT_GE(steps, 20);  // not before its drift exceeds the travel (20 steps of 0.05 of it)
}
