#include "virtual_finishing/dem/scene.hpp"

#include <iostream>

namespace vf::dem {

WallConfig parse_wall(const YamlReader& r) {
  r.only_keys({"mesh", "material", "scale", "translation", "flip_normals", "motion"});
  WallConfig w;
  w.mesh_file = resolve_path(r.file(), r.text("mesh"));
  w.material = r.text("material");
  w.transform.scale = r.positive("scale", 1.0);
  w.transform.translation = r.vec3("translation", Vec3::Zero());
  w.transform.flip_normals = r.flag("flip_normals", false);
  if (r.has("motion")) {
    const YamlReader m = r.child("motion");
    m.only_keys({"type", "axis", "axis_point", "speed_rpm", "start_time"});
    const std::string type = m.text("type", "rest");
    if (type == "rotation") {
      w.motion.kind = MeshMotion::Kind::Rotation;
      w.motion.axis = m.vec3("axis", Vec3::UnitZ());
      if (!(w.motion.axis.norm() > 0.0)) m.fail("axis", "must not be the zero vector");
      w.motion.axis.normalize();
      w.motion.axis_point = m.vec3("axis_point", Vec3::Zero());
      w.motion.speed_rpm = m.in_range("speed_rpm", -1000.0, 1000.0, 0.0);
      w.motion.start_time = m.in_range("start_time", 0.0, 1e6, 0.0);
    } else if (type != "rest") {
      m.fail("type", "'" + type + "' is not a motion (rest, rotation)");
    }
  }
  return w;
}

int add_wall(Simulation& sim, const WallConfig& wall) {
  int dropped = 0;
  TriangleMesh mesh = load_stl(wall.mesh_file, wall.transform, &dropped);
  if (dropped > 0)
    std::cerr << "warning: " << wall.mesh_file << ": dropped " << dropped << " degenerate triangles\n";
  return sim.add_wall(std::move(mesh), sim.materials().id(wall.material), wall.motion);
}

TriangleMesh make_plate(const std::string& name, double half_x, double half_y, double z, int nx, int ny) {
  std::vector<Vec3> v;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      v.emplace_back(-half_x + 2.0 * half_x * i / nx, -half_y + 2.0 * half_y * j / ny, z);
  std::vector<std::array<int, 3>> t;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      t.push_back({a, b, d});
      t.push_back({a, d, c});
    }
  return make_mesh(name, std::move(v), std::move(t));
}

}  // namespace vf::dem
