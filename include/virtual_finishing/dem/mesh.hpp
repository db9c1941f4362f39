// Triangle-mesh walls: geometry loaded from STL (ASCII or binary) through assimp.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

struct TriangleMesh {
  std::string name;
  std::vector<Vec3> vertices;              // m
  std::vector<std::array<int, 3>> triangles;
  std::vector<Vec3> normals;               // unit, from the vertex order (right-hand rule)
  std::vector<int> region;                 // per triangle: index into region_names
  std::vector<std::string> region_names;   // named surface regions (an STL file's solids)

  int size() const { return static_cast<int>(triangles.size()); }
  Vec3 vertex(int t, int k) const { return vertices[triangles[t][k]]; }
};

struct MeshTransform {
  double scale = 1.0;                      // file units -> m (0.001 for an STL in mm)
  Vec3 translation = Vec3::Zero();         // m, applied after scaling
  bool flip_normals = false;               // the front side is the other one
};

// Loads an STL; throws ConfigError naming the file for unreadable, empty or broken meshes.
// Degenerate (zero-area) triangles are dropped; `dropped` reports how many. Each solid of an
// ASCII STL becomes a named region; vertices with identical coordinates are joined across
// solids, so shared edges and vertices have one index.
TriangleMesh load_stl(const std::string& path, const MeshTransform& transform, int* dropped = nullptr);

// Builds a mesh from vertex and index arrays (used by tests and generated geometry); without
// regions every triangle is in one region named after the mesh.
TriangleMesh make_mesh(std::string name, std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles,
                       std::vector<int> region = {}, std::vector<std::string> region_names = {});

// The distance of the mesh's farthest vertex from its frame's origin (m; 0 for no vertices): for
// a body's surface, given about its centre of mass, the radius of a ball that holds it.
double farthest_vertex_distance(const TriangleMesh& mesh);

// Prescribed motion of a wall: at rest, or rotating about an axis.
struct MeshMotion {
  enum class Kind { Rest, Rotation } kind = Kind::Rest;
  Vec3 axis_point = Vec3::Zero();          // m, a point on the rotation axis
  Vec3 axis = Vec3::UnitZ();               // unit axis (right-hand rule)
  double speed_rpm = 0.0;                  // n_d, min^-1
  double start_time = 0.0;                 // s, the wall is at rest before

  double angular_speed() const { return speed_rpm * 2.0 * kPi / 60.0; }  // rad/s
  // Rotation angle (rad) at time t.
  double angle(double t) const {
    return kind == Kind::Rotation && t > start_time ? angular_speed() * (t - start_time) : 0.0;
  }
  // Angular velocity vector (rad/s) at time t.
  Vec3 omega(double t) const {
    return kind == Kind::Rotation && t >= start_time ? Vec3(angular_speed() * axis) : Vec3::Zero();
  }
};

}  // namespace vf::dem
