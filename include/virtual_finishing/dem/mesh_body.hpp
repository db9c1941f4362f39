// Free rigid bodies whose surface is a closed triangle mesh: the workpieces and the force
// sensor. Mass properties come from the mesh; media touch the mesh's triangles; small
// walls-only spheres in the corners carry the body's own contact with the machine walls.
#pragma once

#include "virtual_finishing/dem/mass_properties.hpp"
#include "virtual_finishing/dem/simulation.hpp"

namespace vf::dem {

struct MeshBody {
  BodySpec spec;                 // mass, principal inertia, collision spheres (principal frame)
  TriangleMesh surface;          // in the principal frame about the centre of mass
  MassProperties mass;           // in the mesh file's own frame
};

// `mesh` in its own frame (e.g. the cube centre, +z the measured face); the body is placed so
// that this frame sits at `position` with `orientation` (mesh frame -> world). Collision
// spheres of `collision_radius` sit in every corner of the mesh, touching its faces from inside.
MeshBody make_mesh_body(const TriangleMesh& mesh, int material, double density, double collision_radius,
                        const Vec3& position, const Quat& orientation = Quat::Identity());

// Adds the body and its surface; returns the body id (the surface is the last wall).
int add_mesh_body(Simulation& sim, const MeshBody& body);

}  // namespace vf::dem
