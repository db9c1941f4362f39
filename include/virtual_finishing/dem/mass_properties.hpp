// Mass, centre of mass and inertia of a solid, and its principal frame.
#pragma once

#include "virtual_finishing/dem/mesh.hpp"

namespace vf::dem {

struct MassProperties {
  double volume = 0.0;                                   // m^3
  double mass = 0.0;                                     // kg
  Vec3 center = Vec3::Zero();                            // m, centre of mass in the shape's frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();     // kg m^2, about the centre of mass, shape axes
  Vec3 principal_moments = Vec3::Zero();                 // kg m^2, ascending
  Quat principal_to_shape = Quat::Identity();            // rotation: principal axes -> shape axes (right-handed)
};

// Fills principal_moments and principal_to_shape from inertia.
void diagonalize(MassProperties& p);

// Of a closed, outward-oriented triangle mesh of uniform density (divergence theorem over the
// tetrahedra from the origin to each triangle). Throws ConfigError for a mesh that encloses no volume.
MassProperties mesh_mass_properties(const TriangleMesh& mesh, double density);

}  // namespace vf::dem
