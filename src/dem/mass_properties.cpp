#include "virtual_finishing/dem/mass_properties.hpp"

#include <Eigen/Eigenvalues>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

void diagonalize(MassProperties& p) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.inertia);
  p.principal_moments = eig.eigenvalues();
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  p.principal_to_shape = Quat(axes).normalized();
}

MassProperties mesh_mass_properties(const TriangleMesh& mesh, double density) {
  // Signed tetrahedra (0, a, b, c): volume a.(b x c)/6; their second moments integrate exactly.
  double volume = 0.0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T dV
  for (int t = 0; t < mesh.size(); ++t) {
    const Vec3 a = mesh.vertex(t, 0), b = mesh.vertex(t, 1), c = mesh.vertex(t, 2);
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    first += v * (a + b + c) / 4.0;
    const Vec3 s = a + b + c;
    // For a tetrahedron with a vertex at 0: integral x_i x_j = v/20 (sum_k p_k,i p_k,j + s_i s_j).
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(volume > 0.0))
    throw ConfigError("mesh " + mesh.name + ": encloses no volume (is it closed, with outward normals?)");
  MassProperties p;
  p.volume = volume;
  p.mass = density * volume;
  p.center = first / volume;
  const Eigen::Matrix3d about_center = density * second - p.mass * p.center * p.center.transpose();
  p.inertia = about_center.trace() * Eigen::Matrix3d::Identity() - about_center;
  diagonalize(p);
  return p;
}

}  // namespace vf::dem
