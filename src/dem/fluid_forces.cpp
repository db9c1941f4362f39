// Buoyancy and drag of the process fluid (dem.yaml `fluid:`) on the free bodies below its level.
#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/simulation.hpp"

namespace vf::dem {

void Simulation::add_fluid_forces() {
  const ProcessFluid& fluid = settings_.fluid;
  if (!fluid.present()) return;
  const int nb = bodies_.size();
  const Vec3 g = settings_.gravity;
  const double dt = dt_;
#pragma omp parallel for schedule(static) if (nb >= kMinParallelItems)
  for (int b = 0; b < nb; ++b) {
    const double density = materials_.material(bodies_.material[b]).density;
    if (bodies_.is_fixed(b) || !(density > 0.0)) continue;
    // The true solid's volume: the mass properties come from it, not from the clump's spheres.
    const double volume = bodies_.mass[b] / density;
    bodies_.force[b] += fluid.force(volume, bodies_.mass[b], bodies_.position[b].z(), bodies_.velocity[b], g, dt);
  }
}

}  // namespace vf::dem
