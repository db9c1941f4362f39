#include "virtual_finishing/dem/mesh_body.hpp"

#include <Eigen/QR>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

namespace {

// Centres of spheres of radius rho that touch, from inside, all faces meeting at each corner
// vertex (vertices where faces of at least two directions meet); corners closer than 2 rho
// to an already placed one are skipped.
std::vector<Vec3> corner_sphere_centres(const TriangleMesh& mesh, double rho) {
  std::vector<std::vector<Vec3>> normals_at(mesh.vertices.size());
  for (int t = 0; t < mesh.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      auto& list = normals_at[mesh.triangles[t][k]];
      const Vec3& n = mesh.normals[t];
      bool known = false;
      for (const Vec3& m : list) known = known || n.dot(m) > 0.999;
      if (!known) list.push_back(n);
    }
  std::vector<Vec3> centres;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const auto& list = normals_at[v];
    if (list.size() < 2) continue;  // a vertex inside a flat face is no corner
    Eigen::MatrixXd n(list.size(), 3);
    for (std::size_t i = 0; i < list.size(); ++i) n.row(i) = list[i].transpose();
    // Inset d with n_i . d = rho for every face normal (least squares, minimum norm).
    const Vec3 d = n.completeOrthogonalDecomposition().solve(Eigen::VectorXd::Constant(list.size(), rho));
    const Vec3 c = mesh.vertices[v] - d;
    bool near = false;
    for (const Vec3& o : centres) near = near || (o - c).norm() < 2.0 * rho;
    if (!near) centres.push_back(c);
  }
  return centres;
}

}  // namespace

MeshBody make_mesh_body(const TriangleMesh& mesh, int material, double density, double collision_radius,
                        const Vec3& position, const Quat& orientation) {
  if (!(collision_radius > 0.0)) throw ConfigError("mesh body " + mesh.name + ": collision radius must be > 0");
  MeshBody b;
  b.mass = mesh_mass_properties(mesh, density);
  const Eigen::Matrix3d to_principal = b.mass.principal_to_shape.toRotationMatrix().transpose();
  b.surface = mesh;
  for (Vec3& v : b.surface.vertices) v = to_principal * (v - b.mass.center);
  for (Vec3& n : b.surface.normals) n = to_principal * n;

  b.spec.material = material;
  b.spec.mass = b.mass.mass;
  b.spec.inertia = b.mass.principal_moments;
  b.spec.stiffness_length = std::cbrt(6.0 * b.mass.volume / kPi);  // equivalent sphere diameter
  for (const Vec3& c : corner_sphere_centres(mesh, collision_radius))
    b.spec.spheres.push_back({to_principal * (c - b.mass.center), collision_radius, true});
  if (b.spec.spheres.empty()) throw ConfigError("mesh body " + mesh.name + ": has no corners for collision spheres");
  b.spec.orientation = (orientation * b.mass.principal_to_shape).normalized();
  b.spec.position = position + orientation * b.mass.center;
  return b;
}

int add_mesh_body(Simulation& sim, const MeshBody& body) {
  const int b = sim.add_body(body.spec);
  sim.add_body_surface(b, body.surface, body.spec.material);
  return b;
}

}  // namespace vf::dem
