#include "virtual_finishing/dem/parallel.hpp"
#include "virtual_finishing/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace vf::dem {

void NeighborList::build(const SphereStore& spheres, const BodyStore& bodies, double skin) {
  const int n = spheres.size();
  skin_ = skin;
  ++rebuilds_;
  built_at_ = spheres.position;

  // Uniform grid over the spheres' bounding box; a cell is as wide as the largest cutoff,
  // so every partner of a sphere lies in the 27 cells around it.
  double r_max = 0.0;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (int i = 0; i < n; ++i) {
    r_max = std::max(r_max, spheres.radius[i]);
    lo = lo.cwiseMin(spheres.position[i]);
    hi = hi.cwiseMax(spheres.position[i]);
  }
  double h = 2.0 * r_max + skin;
  if (n == 0) lo = hi = Vec3::Zero();
  // A few far-flung spheres must not blow up the grid: coarsen until it is at most ~8 cells per sphere.
  while (((hi - lo) / h + Vec3::Ones()).prod() > 8.0 * n + 64.0) h *= 1.5;
  const double inv_h = 1.0 / h;
  const int nx = static_cast<int>((hi.x() - lo.x()) * inv_h) + 1;
  const int ny = static_cast<int>((hi.y() - lo.y()) * inv_h) + 1;
  const int nz = static_cast<int>((hi.z() - lo.z()) * inv_h) + 1;
  auto cell_coords = [&](const Vec3& p) {
    return Eigen::Vector3i(std::min(nx - 1, static_cast<int>((p.x() - lo.x()) * inv_h)),
                           std::min(ny - 1, static_cast<int>((p.y() - lo.y()) * inv_h)),
                           std::min(nz - 1, static_cast<int>((p.z() - lo.z()) * inv_h)));
  };
  const long n_cells = static_cast<long>(nx) * ny * nz;
  cell_of_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3i c = cell_coords(spheres.position[i]);
    cell_of_[i] = static_cast<int>((static_cast<long>(c.z()) * ny + c.y()) * nx + c.x());
    ++cell_start_[cell_of_[i] + 1];
  }
  for (long c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) cell_items_[fill_[cell_of_[i]]++] = i;

  // New rows: partners j > i within the cutoff, sorted by j (the row buffers keep their
  // capacity from build to build).
  std::vector<std::vector<int>>& rows = rows_;
  rows.resize(n);
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (int i = 0; i < n; ++i) {
    const Vec3 pi = spheres.position[i];
    const Eigen::Vector3i c = cell_coords(pi);
    const int bi = spheres.body[i];
    const bool fixed_i = bodies.is_fixed(bi);
    std::vector<int>& row = rows[i];
    row.clear();
    for (int z = std::max(0, c.z() - 1); z <= std::min(nz - 1, c.z() + 1); ++z)
      for (int y = std::max(0, c.y() - 1); y <= std::min(ny - 1, c.y() + 1); ++y)
        for (int x = std::max(0, c.x() - 1); x <= std::min(nx - 1, c.x() + 1); ++x) {
          const long cell = (static_cast<long>(z) * ny + y) * nx + x;
          for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
            const int j = cell_items_[k];
            if (j <= i) continue;
            const int bj = spheres.body[j];
            if (bj == bi || (fixed_i && bodies.is_fixed(bj))) continue;
            if (spheres.walls_only[i] != spheres.walls_only[j]) continue;  // media meet surfaces instead
            const double cut = spheres.radius[i] + spheres.radius[j] + skin;
            if ((spheres.position[j] - pi).squaredNorm() < cut * cut) row.push_back(j);
          }
        }
    std::sort(row.begin(), row.end());
  }

  // Rows in spatial order: row r is sphere cell_items_[r]'s.
  const std::vector<int>& order = cell_items_;
  const bool had_rows = static_cast<int>(row_of_.size()) == n;
  old_row_of_.swap(row_of_);
  row_of_.resize(n);
  std::vector<int>& new_start = row_start_next_;
  new_start.assign(n + 1, 0);
  for (int r = 0; r < n; ++r) {
    row_of_[order[r]] = r;
    new_start[r + 1] = new_start[r] + static_cast<int>(rows[order[r]].size());
  }
  std::vector<int>& new_partner = partner_next_;
  new_partner.resize(new_start[n]);
  partner_row_.resize(new_start[n]);
  std::vector<int>& new_first = first_next_;
  new_first.resize(new_start[n]);
  std::vector<PairHistory>& new_history = history_next_;
  std::vector<PairObservation>& new_observation = observation_next_;
  new_history.assign(new_start[n], PairHistory());
  new_observation.assign(new_start[n], PairObservation());
  std::vector<unsigned char>& new_touching = touching_next_;
  new_touching.assign(new_start[n], 0);

  // Carry the history of each pair still in the list over (both lists are sorted per row).
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (int r = 0; r < n; ++r) {
    const int i = order[r];
    int k_old = had_rows ? row_start_[old_row_of_[i]] : 0;
    const int k_old_end = had_rows ? row_start_[old_row_of_[i] + 1] : 0;
    for (int m = 0; m < static_cast<int>(rows[i].size()); ++m) {
      const int k = new_start[r] + m;
      const int j = rows[i][m];
      new_partner[k] = j;
      partner_row_[k] = row_of_[j];
      new_first[k] = i;
      while (k_old < k_old_end && partner_[k_old] < j) ++k_old;
      if (k_old < k_old_end && partner_[k_old] == j && touching_[k_old]) {
        new_history[k] = history_[k_old];
        new_observation[k] = observation_[k_old];
        new_touching[k] = 1;
      }
    }
  }
  row_start_.swap(new_start);
  partner_.swap(new_partner);
  first_.swap(new_first);
  history_.swap(new_history);
  observation_.swap(new_observation);
  touching_.swap(new_touching);

  // Reverse index: for each row, the pairs in which its sphere is the second member, by first
  // member's index (the gather then sums them in an order that does not depend on the grid).
  reverse_start_.assign(n + 1, 0);
  for (int r : partner_row_) ++reverse_start_[r + 1];
  for (int r = 0; r < n; ++r) reverse_start_[r + 1] += reverse_start_[r];
  reverse_pair_.resize(partner_.size());
  reverse_slot_.resize(partner_.size());
  fill_.assign(reverse_start_.begin(), reverse_start_.end() - 1);
  for (int i = 0; i < n; ++i)
    for (int k = row_start_[row_of_[i]]; k < row_start_[row_of_[i] + 1]; ++k) {
      const int q = fill_[partner_row_[k]]++;
      reverse_pair_[q] = k;
      reverse_slot_[k] = q;
    }
}

bool NeighborList::needs_rebuild(const SphereStore& spheres) const {
  const int n = spheres.size();
  if (static_cast<int>(built_at_.size()) != n) return true;
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(max : moved) if (n >= kMinParallelItems)
  for (int i = 0; i < n; ++i)
    if (moved_too_far(i, spheres.position[i])) moved = 1;
  return moved != 0;
}

}  // namespace vf::dem
