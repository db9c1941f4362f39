// Bodies that leave the machine. Media thrown over the top of the bowl wall come down behind
// it, where nothing stops them: the walls are one-sided (wall_contacts.cpp) and the machine has
// no housing. Falling on, such a body would stretch the neighbour grid without end (its cells
// coarsen to keep their number, and every search gets slower). So once all of it is
// dem.loss_depth below the lowest point of the machine walls (world z, the walls as added), it
// is frozen there: fixed (it moves no more and costs the integrator nothing), paired with no
// sphere (SphereStore::kLost: neither media nor a workpiece lost after it pile up on it and stay
// in the run), meeting machine walls only (below them, none does) and its surface, if it has
// one, touched by nothing. It is counted, and the log says so. A constrained body (a pendulum)
// is left alone.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "virtual_finishing/dem/simulation.hpp"

namespace vf::dem {

void Simulation::note_machine_wall(const TriangleMesh& mesh) {
  for (const Vec3& v : mesh.vertices) lowest_wall_z_ = std::min(lowest_wall_z_, v.z());
}

bool Simulation::constrained(int b) const {
  for (const DistanceConstraint& c : constraints_)
    if (c.body == b) return true;
  return false;
}

void Simulation::freeze_lost_bodies() {
  if (!(settings_.loss_depth > 0.0) || !std::isfinite(lowest_wall_z_)) return;
  const double level = lowest_wall_z_ - settings_.loss_depth;
  for (int b = 0; b < bodies_.size(); ++b) {
    if (bodies_.is_fixed(b) || !(bodies_.position[b].z() < level)) continue;
    const int s0 = bodies_.first_sphere[b], s1 = s0 + bodies_.sphere_count[b];
    double top = -std::numeric_limits<double>::infinity();
    for (int s = s0; s < s1; ++s) top = std::max(top, spheres_.position[s].z() + spheres_.radius[s]);
    for (const Wall& w : walls_)
      if (w.body == b) top = std::max(top, bodies_.position[b].z() + farthest_vertex_distance(w.mesh));
    if (!(top < level) || constrained(b)) continue;
    if (log_) {
      std::ostringstream s;
      s << "body " << body_id(b) << ' ' << kLeftTheMachine << ": at t = " << time_ << " s, centre at ("
        << bodies_.position[b].transpose() << ") m, it is all more than dem.loss_depth = " << settings_.loss_depth
        << " m below the lowest point of the machine walls; frozen there and counted as lost";
      log_(s.str());
    }
    bodies_.velocity[b].setZero();
    bodies_.angular_velocity[b].setZero();
    bodies_.inv_mass[b] = 0.0;
    bodies_.inv_inertia[b].setZero();
    for (int s = s0; s < s1; ++s) spheres_.walls_only[s] = SphereStore::kLost;
    for (Wall& w : walls_)
      if (w.body == b) w.lost = true;
    lost_ids_.push_back(body_id(b));
  }
}

}  // namespace vf::dem
