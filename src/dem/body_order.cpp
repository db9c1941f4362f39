// The bodies' order in memory. A bed that flows loses the order it was added in: in the machine
// (10 kg of RS 11 G at 140 min^-1), bodies next to each other in memory were 2 diameters apart
// when the disc started and 20 after 3 s, and the benchmark case with its spheres in random
// order took 1.27 times as long per step as in the order of the bed. So every `resort_steps`
// steps the interchangeable bodies (one sphere; not watched, constrained, fixed or carrying a
// surface) trade places with others of their kind, in the order of the cells of a grid over
// their positions. Their ids stay (body_index); every other body keeps its place. Clumps keep
// theirs too: re-sorted the same way, in blocks of their spheres, a 3 kg bed of RS 07/15 ZS
// (20,620 sub-spheres, 140 min^-1) ran no faster over 6 s (1.00 times, the last 3 s 1.004).
//
// The new order depends on the positions alone, and the step at which it is made on the step
// count, so results do not depend on the skin or the thread count; they differ from a run
// without re-sorting by round-off from the first re-sort on (each sphere's forces are summed in
// index order), which then grows as round-off does in any DEM run.
#include <algorithm>
#include <map>
#include <numeric>
#include <tuple>

#include "virtual_finishing/dem/cell_grid.hpp"
#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/simulation.hpp"

namespace vf::dem {

namespace {

// v[i] = old v[old_of[i]].
template <class T>
void permute(std::vector<T>& v, const std::vector<int>& old_of) {
  std::vector<T> old(v);
  for (std::size_t i = 0; i < old_of.size(); ++i) v[i] = old[old_of[i]];
}

}  // namespace

bool Simulation::resort_due() const {
  // Small scenes fit in cache, and keeping their bodies in place keeps them simple to follow.
  return settings_.resort_steps > 0 && (steps_ + 1) % settings_.resort_steps == 0 &&
         bodies_.size() >= kMinParallelItems;
}

bool Simulation::movable_in_memory(int b) const {
  return bodies_.sphere_count[b] == 1 && !pinned_[b] && !body_watched_[b] && !bodies_.is_fixed(b);
}

void Simulation::resort_bodies() {
  const int nb = bodies_.size();
  // Bodies of one kind (material, mass, radius) are alike to everything that groups bodies.
  std::map<std::tuple<int, double, double>, std::vector<int>> kinds;
  for (int b = 0; b < nb; ++b)
    if (movable_in_memory(b))
      kinds[{bodies_.material[b], bodies_.mass[b], spheres_.radius[bodies_.first_sphere[b]]}].push_back(b);
  // The neighbour grid's numbering, with its cells as wide as at the default skin: there a
  // re-sorted bed's memory order is the rows' order (from random order the benchmark case, N =
  // 17,000, 2 threads, ran 1.25 times as fast; a Z-order curve of the cells gained only 1.07
  // times: the first half step writes each row's record while it visits the bodies in memory
  // order). The width does not follow the configured skin, so neither do the order and the results.
  const auto [lo, hi] = bounding_box(spheres_.position);
  const CellGrid grid(lo, hi, (1.0 + Settings{}.skin) * max_radius_);
  std::vector<int> old_body(nb);
  std::iota(old_body.begin(), old_body.end(), 0);
  bool changed = false;
  for (const auto& [kind, places] : kinds) {
    std::vector<long> cell(places.size());
    for (std::size_t k = 0; k < places.size(); ++k)
      cell[k] = grid.index(grid.coords(spheres_.position[bodies_.first_sphere[places[k]]]));
    std::vector<int> order(places.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return cell[x] < cell[y]; });
    for (std::size_t k = 0; k < places.size(); ++k) {
      old_body[places[k]] = places[order[k]];
      changed |= order[k] != static_cast<int>(k);
    }
  }
  if (!changed) return;
  // A movable body has one sphere, so its sphere moves to the sphere slot of its new place.
  std::vector<int> old_sphere(spheres_.size());
  std::iota(old_sphere.begin(), old_sphere.end(), 0);
  for (int b = 0; b < nb; ++b) old_sphere[bodies_.first_sphere[b]] = bodies_.first_sphere[old_body[b]];

  for (auto* v : {&bodies_.position, &bodies_.velocity, &bodies_.angular_velocity, &bodies_.force, &bodies_.torque,
                  &bodies_.inertia, &bodies_.inv_inertia})
    permute(*v, old_body);
  permute(bodies_.orientation, old_body);
  permute(bodies_.mass, old_body);
  permute(bodies_.inv_mass, old_body);
  permute(bodies_.material, old_body);
  permute(body_length_, old_body);
  permute(spin_only_, old_body);
  permute(id_of_index_, old_body);
  for (int b = 0; b < nb; ++b) index_of_id_[id_of_index_[b]] = b;

  for (auto* v : {&spheres_.offset, &spheres_.position, &spheres_.force, &spheres_.torque}) permute(*v, old_sphere);
  permute(spheres_.radius, old_sphere);
  permute(spheres_.material, old_sphere);
  permute(spheres_.stiffness_length, old_sphere);
  permute(spheres_.walls_only, old_sphere);
  permute(wall_count_, old_sphere);
  const std::vector<WallContact> old_slots(wall_slots_);
  for (std::size_t s = 0; s < old_sphere.size(); ++s)
    for (int k = 0; k < wall_count_[s]; ++k)
      wall_slots_[s * kMaxWallContacts + k] = old_slots[static_cast<std::size_t>(old_sphere[s]) * kMaxWallContacts + k];

  std::vector<int> new_sphere(old_sphere.size());
  for (std::size_t s = 0; s < old_sphere.size(); ++s) new_sphere[old_sphere[s]] = static_cast<int>(s);
  neighbors_.renumber(new_sphere);
  motion_current_ = false;  // the records name spheres by their old numbers
}

}  // namespace vf::dem
